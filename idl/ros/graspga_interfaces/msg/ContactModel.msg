# Hard point contacts with Coulomb friction, as pyramid cones (docs/run-schema.md).
float64 friction_half_angle_deg
int32 cone_edges
# "L1" or "Linf"
string metric
