#include "server/grasp_server_impl.h"

namespace graspga::dds {

void GraspServer::Impl::serve_ros_protocol() {
  RosEndpoints::Callbacks callbacks;
  callbacks.send_goal = [this](RosGoalRequest&& goal, const fdds::SampleInfo& info) {
    enqueue(IncomingGoal{std::move(goal), written_of(info), sender_of(info), ros_request_id(info)});
  };
  callbacks.cancel_goal = [this](RosCancelRequest&& cancel, const fdds::SampleInfo& info) {
    enqueue(IncomingRosCancel{std::move(cancel), ros_request_id(info), sender_of(info)});
  };
  callbacks.get_result = [this](RosResultRequest&& request, const fdds::SampleInfo& info) {
    enqueue(IncomingRosResult{request.goal_id().uuid(), ros_request_id(info)});
  };
  callbacks.reply_deliverable = [this] { wake_control_loop(); };
  std::vector<fdds::DataWriter*> topic_writers{endpoints_->feedback_writer(),
                                               endpoints_->status_writer()};
  if (viz_) {
    for (fdds::DataWriter* writer : viz_->writers()) topic_writers.push_back(writer);
  }
  try {
    ros_ = std::make_unique<RosEndpoints>(*participant_, options_.action_name, options_.ros_graph,
                                          options_.ros_node_namespace, options_.ros_node_name,
                                          topic_writers, std::move(callbacks));
  } catch (const SecurityError& error) {
    log(std::string("ROS 2 action protocol off: ") + error.what());
  }
}

void GraspServer::Impl::flush_ros_replies_locked() {
  if (!ros_) return;
  if (const int dropped = ros_->flush(); dropped > 0) {
    log(std::to_string(dropped) +
        " ROS 2 service replies dropped: their client's reply reader never matched in 5 s");
  }
  // get_result requests for goals that no server here or elsewhere holds any more.
  for (auto it = result_waiters_.begin(); it != result_waiters_.end();) {
    const bool held = book_.find(it->first) || known_elsewhere_locked(it->first);
    it = held ? std::next(it) : result_waiters_.erase(it);
  }
}

void GraspServer::Impl::handle_ros_result_locked(const Uuid& goal_id, const RosRequestId& to) {
  if (!ros_) return;
  if (const GoalPtr goal = book_.find(goal_id)) {
    if (goal->terminal && !goal->result_held) {
      reply_result_locked(*goal, to);
    } else {
      result_waiters_[goal_id].push_back(to);
    }
    return;
  }
  if (known_elsewhere_locked(goal_id)) {
    result_waiters_[goal_id].push_back(to);  // its server answers; kept for a take-over
    return;
  }
  if (!fleet_.default_replier()) return;
  RosResultResponse reply;
  reply.status(kStatusUnknown);
  ros_->reply_result(to, reply);
}

void GraspServer::Impl::reply_result_locked(const BookGoal& goal, const RosRequestId& to) {
  RosResultResponse reply;
  reply.status(goal.status);
  if (goal.result) {
    reply.result(goal.result->result());
  } else {
    reply.result().message("the result is on " + topics_.result +
                           " (graspga's keyed contract): the goal came from a graspga client");
  }
  ros_->reply_result(to, reply);
}

void GraspServer::Impl::handle_ros_cancel_locked(const IncomingRosCancel& incoming) {
  const auto& info = incoming.request.goal_info();
  const Uuid goal_id = info.goal_id().uuid();
  const bool by_id = !is_zero(goal_id);
  const bool by_stamp = info.stamp().sec() != 0 || info.stamp().nanosec() != 0;
  const auto cancelable = [&](const BookGoal& goal) {
    return !goal.terminal && goal.status != kStatusCanceling &&
           may_cancel_locked(goal, incoming.sender);
  };
  RosCancelResponse reply;
  reply.return_code(kCancelErrorNone);
  std::vector<GoalPtr> targets;
  if (by_id && !by_stamp) {
    const GoalPtr goal = book_.find(goal_id);
    if (!goal) {
      if (!known_elsewhere_locked(goal_id) && fleet_.default_replier())
        unknown_cancels_.push_back({Clock::now() + unknown_cancel_wait(), {}, incoming, goal_id});
      return;
    }
    if (!may_cancel_locked(*goal, incoming.sender)) {
      reply.return_code(kCancelErrorUnknownGoal);
    } else if (!cancelable(*goal)) {
      reply.return_code(kCancelErrorGoalTerminated);
    } else {
      targets.push_back(goal);
    }
  } else {
    for (auto& [id, goal] : book_.goals()) {
      const bool in_time = !by_stamp || stamp_before_or_at(goal->stamp, info.stamp());
      if (cancelable(*goal) && (in_time || (by_id && id == goal_id))) targets.push_back(goal);
    }
    if (targets.empty() && !fleet_.default_replier()) return;
  }
  for (const auto& goal : targets) {
    GoalInfo_ canceling;
    canceling.goal_id().uuid(goal->id);
    canceling.stamp(goal->stamp);
    reply.goals_canceling().push_back(canceling);
    cancel_goal_locked(goal, "canceled on request");
  }
  ros_->reply_cancel(incoming.reply_to, reply);
  log("ROS 2 cancel_goal: " + std::to_string(targets.size()) + " goals canceling, code " +
      std::to_string(reply.return_code()));
}

}  // namespace graspga::dds
