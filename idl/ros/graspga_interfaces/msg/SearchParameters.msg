# The search (docs/run-schema.md, "Request fields"); an empty string takes the field's default.
# "ga", "random", "explore" or "climb"
string method
uint64 seed
int32 population
int32 generations
float64 crossover_probability
float64 mutation_probability
# "paper", "rank" or "tournament"
string selection
int32 top_k
# Feedback every N generations (the last always).
int32 feedback_every
# 0: none; else the search stops after this long (status aborted).
float64 time_limit_s
# "galib" or "gene"
string mutation_scheme
# "off" or "on": each reported grasp's wrench-space volume
string volume_quality
# Robust epsilon: samples per reported grasp; 0: none.
int32 robust_samples
# Robust epsilon: how far a contact moves, in the object's unit.
float64 robust_radius
# "epsilon", "volume", "robust_mean" or "robust_p10"
string sort_by
