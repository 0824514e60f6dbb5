# A grasp of D = 3, 4 or 5 fingers with its contacts copied from the object, and its pose
# (docs/contact-model.md, "Grasp pose") in the object's frame and unit.
int32[<=5] indices
# D x (x y z)
float64[<=15] contacts
# D x (x y z), unit, inward
float64[<=15] normals
float64 epsilon
geometry_msgs/Pose pose
