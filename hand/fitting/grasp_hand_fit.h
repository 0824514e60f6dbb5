#pragma once
/// @file
/// The hand fitting a planning request asks for (parameters.hand_name), as the HandFit that
/// make_run_record() calls on each candidate grasp.

#include "core/geometry/point_set.h"
#include "core/request/plan_parameters.h"
#include "core/request/run_record.h"
#include "hand/model/hand_model.h"

namespace graspga::hand {

/// @throws FieldError "hand: allegro4 has 4 fingers, the request 3 (set fingers to 4)" when the
///         hand's fingers are not the request's.
void check_hand_fingers(const HandModel& model, const PlanParameters& parameters);

/// Fits `model` to grasps on `points` under the request's scene (its excluded half-spaces and
/// boxes) and length unit. `model` and `points` must outlive the function.
/// @throws FieldError "hand: ..." when the hand's fingers are not the request's.
HandFit grasp_hand_fit(const HandModel& model, const PointSet& points,
                       const PlanParameters& parameters);

}  // namespace graspga::hand
