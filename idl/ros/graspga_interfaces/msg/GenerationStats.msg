# One generation's progress (the run record's "generations" entry).
int32 generation
int64 evaluations
float64 best_epsilon
float64 mean_fitness
uint32 unique_force_closure
int32[<=5] best_grasp
