#pragma once
/// @file
/// graspga-optimum --certify: a quick climb for a good grasp, then the certifying pass
/// (core/search/certify_search.h) from its epsilon, with progress (best, proven bound, share
/// closed) on stderr and the outcome on stdout or as a graspga.certify/1 record.

#include "apps/optimum_options.h"
#include "core/quality/grasp_evaluator.h"
#include "io/object_source.h"

namespace graspga {

/// Runs the certifying pass on the object's points; returns the exit status (0).
int run_certify(const OptimumOptions& options, const LoadedObject& object,
                const GraspProblem& problem);

}  // namespace graspga
