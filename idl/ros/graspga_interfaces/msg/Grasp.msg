# A grasp of D = 3, 4 or 5 fingers with its contacts copied from the object, and its pose
# (docs/contact-model.md, "Grasp pose") in the object's frame and unit.
int32[<=5] indices
# D x (x y z)
float64[<=15] contacts
# D x (x y z), unit, inward
float64[<=15] normals
float64 epsilon
geometry_msgs/Pose pose
# Wrench-space volume, when search.volume_quality is "on" (else 0).
float64 volume
# Robust epsilon's mean, when search.robust_samples > 0 (else 0).
float64 robust_mean
# Robust epsilon's 10th percentile, likewise.
float64 robust_p10
# With hand.hand_model.
HandConfiguration hand
