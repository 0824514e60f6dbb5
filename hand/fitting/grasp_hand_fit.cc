// A request's hand fitting over HandFitter: one fitter, its scene and unit from the request.
#include "hand/fitting/grasp_hand_fit.h"

#include <memory>

#include "hand/fitting/hand_fitting.h"

namespace graspga::hand {

void check_hand_fingers(const HandModel& model, const PlanParameters& parameters) {
  const auto fingers = static_cast<int>(model.fingers().size());
  if (fingers != parameters.search.fingers) {
    throw FieldError("hand", model.name() + " has " + std::to_string(fingers) +
                                 " fingers, the request " +
                                 std::to_string(parameters.search.fingers) + " (set fingers to " +
                                 std::to_string(fingers) + ")");
  }
}

HandFit grasp_hand_fit(const HandModel& model, const PointSet& points,
                       const PlanParameters& parameters) {
  check_hand_fingers(model, parameters);
  FitSettings settings;
  settings.metres_per_unit = metres_per_unit(parameters.unit);
  settings.scene.excluded_halfspaces = parameters.hand.excluded_halfspaces;
  settings.scene.excluded_boxes = parameters.hand.excluded_boxes;
  auto fitter = std::make_shared<HandFitter>(model, points.positions, settings);
  return [fitter](const GraspRecord& grasp) { return fitter->fit(grasp.contacts, grasp.normals); };
}

}  // namespace graspga::hand
