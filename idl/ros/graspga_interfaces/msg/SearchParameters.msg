# The search (docs/run-schema.md, "Request fields"); an empty string takes the field's default.
# "ga", "random" or "explore"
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
