# The object: N points as flat x y z sequences; normals (unit, inward) optional: an empty
# sequence asks the server to estimate them.
string name
string source
float64[] positions
float64[] normals
