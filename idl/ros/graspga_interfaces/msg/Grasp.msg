# A grasp with its contacts copied from the object.
int32[4] indices
# 4 x (x y z)
float64[12] contacts
# 4 x (x y z), unit, inward
float64[12] normals
float64 epsilon
