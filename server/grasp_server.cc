#include "server/grasp_server_impl.h"

namespace graspga::dds {

GraspServer::Impl::Impl(ServerOptions options)
    : options_(std::move(options)),
      topics_(action_topics(options_.action_name)),
      watch_(
          [this](const Uuid& id, bool left) {
            enqueue(ParticipantLost{id, left});
          },
          [this](const Uuid& id, const std::string& name) {
            enqueue(ParticipantFound{id, name});
          }),
      participant_(std::make_unique<Participant>(
          options_.domain, "graspga_server",
          ParticipantOptions{options_.profile_file, options_.security_dir, options_.lease_s,
                             options_.ros ? "/" : ""},
          &watch_)),
      id_(participant_id(participant_->guid_prefix())),
      fleet_(id_, fleet_timing(options_), steady_now(), wall_now()) {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  host_ = host;
  endpoints_ = std::make_unique<KeyedEndpoints>(
      *participant_, topics_,
      [this](RosGoalRequest&& goal, const fdds::SampleInfo& info) {
        enqueue(IncomingGoal{std::move(goal), written_of(info), sender_of(info), std::nullopt});
      },
      [this](wire::CancelRequest_&& cancel, const fdds::SampleInfo& info) {
        enqueue(IncomingCancel{std::move(cancel), sender_of(info)});
      },
      [this](const ServerDirectory::Change& change) {
        if (change.state.server_id().uuid() != id_) enqueue(change);
      });
  if (options_.viz != viz::VizMode::kOff) {
    try {
      viz_ = std::make_unique<VizPublisher>(*participant_, topics_, options_.viz);
    } catch (const SecurityError& error) {
      log(std::string("viz topics off: ") + error.what());
    }
  }
  if (options_.ros) serve_ros_protocol();
  std::lock_guard<std::mutex> lock(mutex_);
  publish_status_locked();
  write_state_locked();
}

GraspServer::Impl::~Impl() {
  stop();
  for (auto& worker : workers_)
    if (worker.joinable()) worker.join();
  // Entities first: deleting them waits for callbacks in flight, which use the listeners.
  participant_->detach_listeners();
  ros_.reset();
  viz_.reset();
  endpoints_.reset();
  participant_.reset();
}

void GraspServer::Impl::stop() {
  {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    stop_requested_ = true;
  }
  inbox_changed_.notify_all();
}

void GraspServer::Impl::run() {
  const int count = std::max(1, options_.workers);
  for (int i = 0; i < count; ++i) workers_.emplace_back([this] { work(); });
  log("serving " + options_.action_name + " on domain " + std::to_string(options_.domain) +
      " with " + std::to_string(count) + " workers as server " + to_string(id_) + " on " + host_);
  auto next_state = Clock::now();
  auto next_release = Clock::now() + std::chrono::seconds(1);
  std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
  while (true) {
    std::deque<Incoming> arrived;
    {
      std::unique_lock<std::mutex> inbox_lock(inbox_mutex_);
      inbox_changed_.wait_for(inbox_lock, std::chrono::milliseconds(200),
                              [this] { return stop_requested_ || !inbox_.empty() || wake_; });
      if (stop_requested_) break;
      arrived.swap(inbox_);
      wake_ = false;
    }
    lock.lock();
    // Time first: after a stall, the losses it caused are told next and must be seen as such.
    handle_fleet_locked(fleet_.on_tick(steady_now(), wall_now()));
    for (Incoming& incoming : arrived) handle_locked(incoming);
    expire_results_locked();
    cancel_orphans_locked();
    retire_gone_clients_locked();
    answer_unknown_cancels_locked();
    flush_ros_replies_locked();
    if (state_dirty_ || Clock::now() >= next_state) {
      write_state_locked();  // every change, and a heartbeat for monitors every second
      next_state = Clock::now() + std::chrono::seconds(1);
    }
    lock.unlock();
    if (Clock::now() >= next_release) {
      release_free_memory();
      next_release = Clock::now() + std::chrono::seconds(1);
    }
    touch_health_file();
  }
  lock.lock();
  shutdown_locked(lock);
}

void GraspServer::Impl::enqueue(Incoming&& incoming) {
  {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    inbox_.push_back(std::move(incoming));
  }
  inbox_changed_.notify_all();
}

void GraspServer::Impl::wake_control_loop() {
  {
    std::lock_guard<std::mutex> inbox_lock(inbox_mutex_);
    wake_ = true;
  }
  inbox_changed_.notify_all();
}

void GraspServer::Impl::handle_locked(Incoming& incoming) {
  if (auto* goal = std::get_if<IncomingGoal>(&incoming)) {
    handle_goal_locked(*goal);
  } else if (auto* cancel = std::get_if<IncomingCancel>(&incoming)) {
    handle_cancel_locked(cancel->request, cancel->sender);
  } else if (auto* change = std::get_if<ServerDirectory::Change>(&incoming)) {
    handle_peer_locked(*change);
  } else if (auto* lost = std::get_if<ParticipantLost>(&incoming)) {
    handle_participant_lost_locked(lost->id, lost->left);
  } else if (auto* found = std::get_if<ParticipantFound>(&incoming)) {
    handle_participant_found_locked(found->id, found->name);
  } else if (auto* ros_cancel = std::get_if<IncomingRosCancel>(&incoming)) {
    handle_ros_cancel_locked(*ros_cancel);
  } else if (auto* ros_result = std::get_if<IncomingRosResult>(&incoming)) {
    handle_ros_result_locked(ros_result->goal_id, ros_result->reply_to);
  }
}

void GraspServer::Impl::release_free_memory() {
#if defined(__GLIBC__)
  ::malloc_trim(0);
#endif
}

void GraspServer::Impl::touch_health_file() const {
  if (options_.health_file.empty()) return;
  std::ofstream(options_.health_file, std::ios::trunc) << "serving\n";
}

void GraspServer::Impl::log(const std::string& line) const {
  if (options_.log) options_.log(line);
}

void GraspServer::Impl::work() {
  while (true) {
    GoalPtr goal;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_available_.wait(lock, [this] { return workers_exit_ || book_.queue_length() > 0; });
      goal = book_.next_queued();
      if (!goal) return;
    }
    // graspga clients send their participant's GUID prefix as client id; others get no wait.
    if (!is_zero(goal->client_id))
      endpoints_->wait_for_feedback_reader(guid_prefix_of(goal->client_id),
                                           std::chrono::seconds(2));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (goal->terminal || goal->withdrawn) continue;  // canceled or withdrawn while waiting
      goal->status = kStatusExecuting;
      publish_status_locked();
      publish_state_locked();
      log("goal " + to_string(goal->id) + " executing");
    }
    GoalObserver observer;
    observer.feedback = [this, &goal](const wire_action::PlanGrasps_FeedbackMessage_& feedback) {
      endpoints_->publish_feedback(const_cast<wire_action::PlanGrasps_FeedbackMessage_&>(feedback));
      if (viz_) viz_->feedback(goal->id, feedback.feedback());
    };
    if (viz_) {
      const PlanParameters parameters = goal->request.parameters;
      observer.started = [this, &goal, parameters](const GraspProblem& problem) {
        viz_->goal_started(goal->id, problem, parameters);
      };
    }
    observer.cancel_reason = [this, &goal] {
      std::lock_guard<std::mutex> lock(mutex_);
      return goal->cancel_reason;
    };
    wire_action::PlanGrasps_ResultMessage_ result = run_goal(*goal, options_.evaluator, observer);
    std::lock_guard<std::mutex> lock(mutex_);
    if (goal->withdrawn) {  // another server runs it
      if (viz_) viz_->forget(goal->id);
      continue;
    }
    finish_locked(goal, std::move(result));
  }
}

GraspServer::GraspServer(ServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}
GraspServer::~GraspServer() = default;
void GraspServer::run() { impl_->run(); }
void GraspServer::stop() { impl_->stop(); }

}  // namespace graspga::dds
