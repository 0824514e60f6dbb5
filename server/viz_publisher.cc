#include "server/viz_publisher.h"

#include <chrono>

#include "core/quality/contact_model.h"
#include "geometry_msgsPubSubTypes.h"
#include "graspgaPubSubTypes.h"
#include "hand/model/bundled_hands.h"
#include "protocol/goal_conversion.h"
#include "protocol/status.h"
#include "sensor_msgsPubSubTypes.h"
#include "visualization_msgsPubSubTypes.h"

namespace graspga::dds {

namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

VizPublisher::VizPublisher(Participant& participant, const ActionTopics& topics, viz::VizMode mode)
    : mode_(mode) {
  const auto qos = writer_qos(TopicKind::kViz);
  cloud_ = participant.writer(
      participant.topic<sensor_msgs::msg::dds_::PointCloud2_PubSubType>(topics.viz_cloud), qos);
  markers_ = participant.writer(
      participant.topic<visualization_msgs::msg::dds_::MarkerArray_PubSubType>(topics.viz_markers),
      qos);
  poses_ = participant.writer(
      participant.topic<geometry_msgs::msg::dds_::PoseArray_PubSubType>(topics.viz_poses), qos);
  fitness_ = participant.writer(
      participant.topic<graspga_interfaces::msg::dds_::GenerationStats_PubSubType>(
          topics.viz_fitness),
      qos);
}

std::vector<eprosima::fastdds::dds::DataWriter*> VizPublisher::writers() const {
  return {cloud_, markers_, poses_, fitness_};
}

void VizPublisher::goal_started(const Uuid& goal, const GraspProblem& problem,
                                const PlanParameters& parameters) {
  GoalView view;
  view.frame.frame_id = parameters.frame_id.empty() ? "object" : parameters.frame_id;
  view.frame.metres_per_unit = metres_per_unit(parameters.unit);
  view.frame.object_size = problem.frame().torque_scale;
  view.frame.stamp = now_stamp();
  view.model = parameters.contact_model;
  viz::PointCloud2 cloud = viz::point_cloud(problem.points(), view.frame);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    goals_[goal] = view;
  }
  cloud_->write(&cloud);
}

void VizPublisher::feedback(
    const Uuid& goal, const graspga_interfaces::action::dds_::PlanGrasps_Feedback_& feedback) {
  viz::VizFrame frame;
  ContactModel model;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = goals_.find(goal);
    if (it == goals_.end() || !it->second.limiter.admit(steady_seconds())) return;
    frame = it->second.frame;
    model = it->second.model;
  }
  frame.stamp = now_stamp();
  const auto& best = feedback.best_grasp();
  graspga_interfaces::msg::dds_::GenerationStats_ stats;
  stats.generation(feedback.generation());
  stats.evaluations(feedback.evaluations());
  stats.best_epsilon(feedback.best_epsilon());
  stats.mean_fitness(feedback.mean_fitness());
  stats.unique_force_closure(feedback.unique_force_closure());
  stats.best_grasp(best.indices());
  fitness_->write(&stats);
  if (best.contacts().size() < 9) return;  // no grasp yet
  viz::MarkerArray markers = viz::progress_markers(to_string(goal), from_wire_grasp(best),
                                                   feedback.generation(), model, frame);
  markers_->write(&markers);
}

void VizPublisher::result(const Uuid& goal,
                          const graspga_interfaces::action::dds_::PlanGrasps_Result_& result) {
  viz::VizFrame frame;
  ContactModel model;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = goals_.find(goal);
    if (it == goals_.end()) return;  // it never ran (refused, canceled while queued)
    frame = it->second.frame;
    model = it->second.model;
    goals_.erase(it);
  }
  frame.stamp = now_stamp();
  std::vector<GraspRecord> grasps;
  for (const auto& grasp : result.grasps()) grasps.push_back(from_wire_grasp(grasp));
  const hand::HandModel* hand = nullptr;
  if (!grasps.empty() && grasps[0].hand) {
    try {
      hand = &hand::bundled_hand(grasps[0].hand->hand);
    } catch (const hand::HandModelError&) {
      hand = nullptr;
    }
  }
  viz::MarkerArray markers =
      viz::result_markers(to_string(goal), grasps, mode_, model, hand, frame);
  viz::PoseArray poses = viz::result_poses(grasps, mode_, frame);
  if (!markers.markers().empty()) markers_->write(&markers);
  poses_->write(&poses);
}

void VizPublisher::forget(const Uuid& goal) {
  std::lock_guard<std::mutex> lock(mutex_);
  goals_.erase(goal);
}

}  // namespace graspga::dds
