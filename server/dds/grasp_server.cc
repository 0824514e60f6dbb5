#include "dds/grasp_server.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "action_msgsPubSubTypes.h"
#include "core/grasp_evaluator.h"
#include "core/search.h"
#include "graspgaPubSubTypes.h"
#include "io/normal_estimation.h"
#include "protocol/action_topics.h"
#include "protocol/participant.h"
#include "protocol/status.h"
#include "protocol/take_listener.h"

namespace graspga::dds {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using action_msgs::msg::dds_::GoalInfo_;
using action_msgs::msg::dds_::GoalStatus_;
using action_msgs::msg::dds_::GoalStatusArray_;

namespace {

/// A goal the server knows of, from acceptance until its result expires.
struct Goal {
  Uuid id{};
  Uuid client_id{};
  builtin_interfaces::msg::dds_::Time_ stamp;
  PlanRequest request;
  std::atomic<bool> cancel_requested{false};
  std::string cancel_reason;  ///< Why it was canceled (set under the server mutex before the flag).
  std::int8_t status = kStatusAccepted;
  bool terminal = false;
  Clock::time_point finished;
};

std::string describe(const PlanRequest& request) {
  return request.object_name + ", " + std::to_string(request.points.size()) + " points" +
         (request.normals_given ? "" : " (normals to estimate)") + ", " +
         to_string(request.parameters.search.method) + " " +
         std::to_string(request.parameters.search.population) + " x " +
         std::to_string(request.parameters.search.generations);
}

/// Remembers the participants whose feedback readers the feedback writer has matched, so a goal
/// starts only once its client will hear its feedback (discovery is not symmetric in time: the
/// client may see the server's writer before the server sees the client's reader).
class FeedbackReaders final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  using Prefix = std::array<std::uint8_t, 12>;

  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    if (status.current_count_change <= 0) return;
    Prefix prefix{};
    for (std::size_t i = 0; i < prefix.size(); ++i)
      prefix[i] = status.last_subscription_handle.value[i];
    {
      std::lock_guard<std::mutex> lock(mutex_);
      seen_.insert(prefix);
    }
    changed_.notify_all();
  }

  /// Waits until a reader of the participant `prefix` has matched, or the timeout passes.
  bool wait_for(const Prefix& prefix, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return seen_.count(prefix) != 0; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::set<Prefix> seen_;
};

}  // namespace

class GraspServer::Impl {
 public:
  explicit Impl(ServerOptions options)
      : options_(std::move(options)),
        topics_(action_topics(options_.action_name)),
        participant_(std::make_unique<Participant>(options_.domain, "graspga_server",
                                                   options_.profile_file, options_.lease_s)),
        goal_listener_([this](wire_action::PlanGrasps_SendGoal_Request_&& goal) {
          enqueue_incoming(Incoming{std::move(goal), {}, true});
        }),
        cancel_listener_([this](wire::CancelRequest_&& cancel) {
          enqueue_incoming(Incoming{{}, std::move(cancel), false});
        }) {
    using namespace graspga::action::dds_;
    using namespace graspga::msg::dds_;
    goal_event_writer_ =
        participant_->writer(participant_->topic<GoalEvent_PubSubType>(topics_.goal_event),
                             writer_qos(TopicKind::kEvent));
    cancel_reply_writer_ =
        participant_->writer(participant_->topic<CancelReply_PubSubType>(topics_.cancel_reply),
                             writer_qos(TopicKind::kEvent));
    feedback_writer_ = participant_->writer(
        participant_->topic<PlanGrasps_FeedbackMessage_PubSubType>(topics_.feedback),
        writer_qos(TopicKind::kFeedback), &feedback_readers_);
    status_writer_ = participant_->writer(
        participant_->topic<action_msgs::msg::dds_::GoalStatusArray_PubSubType>(topics_.status),
        writer_qos(TopicKind::kStatus));
    result_writer_ = participant_->writer(
        participant_->topic<PlanGrasps_ResultMessage_PubSubType>(topics_.result),
        writer_qos(TopicKind::kResult));
    participant_->reader(participant_->topic<PlanGrasps_SendGoal_Request_PubSubType>(topics_.goal),
                         reader_qos(TopicKind::kRequest), &goal_listener_);
    participant_->reader(participant_->topic<CancelRequest_PubSubType>(topics_.cancel),
                         reader_qos(TopicKind::kRequest), &cancel_listener_);
    publish_status_locked();
  }

  ~Impl() {
    stop();
    for (auto& worker : workers_)
      if (worker.joinable()) worker.join();
    // Entities first: deleting them waits for callbacks in flight, which use the listeners.
    participant_.reset();
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_requested_ = true;
    }
    inbox_changed_.notify_all();
  }

  void run() {
    const int count = std::max(1, options_.workers);
    for (int i = 0; i < count; ++i) workers_.emplace_back([this] { work(); });
    log("serving " + options_.action_name + " on domain " + std::to_string(options_.domain) +
        " with " + std::to_string(count) + " workers");
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_requested_) {
      inbox_changed_.wait_for(lock, std::chrono::milliseconds(200),
                              [this] { return stop_requested_ || !inbox_.empty(); });
      while (!inbox_.empty()) {
        Incoming incoming = std::move(inbox_.front());
        inbox_.pop_front();
        if (incoming.is_goal) {
          handle_goal_locked(incoming.goal);
        } else {
          handle_cancel_locked(incoming.cancel);
        }
      }
      expire_results_locked();
      touch_health_file();
    }
    shutdown_locked(lock);
  }

 private:
  struct Incoming {
    wire_action::PlanGrasps_SendGoal_Request_ goal;
    wire::CancelRequest_ cancel;
    bool is_goal;
  };

  void enqueue_incoming(Incoming&& incoming) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      inbox_.push_back(std::move(incoming));
    }
    inbox_changed_.notify_all();
  }

  /// Rewrites the health file: its modification time says the control loop is alive.
  void touch_health_file() const {
    if (options_.health_file.empty()) return;
    std::ofstream(options_.health_file, std::ios::trunc) << "serving\n";
  }

  void log(const std::string& line) const {
    if (options_.log) options_.log(line);
  }

  // --- goals -------------------------------------------------------------------------------

  void publish_goal_event(const Uuid& id, const Uuid& client_id, bool accepted,
                          const std::string& reason) {
    wire::GoalEvent_ event;
    event.goal_id().uuid(id);
    event.client_id().uuid(client_id);
    event.accepted(accepted);
    event.reason(reason);
    event.stamp(now_stamp());
    goal_event_writer_->write(&event);
  }

  void handle_goal_locked(const wire_action::PlanGrasps_SendGoal_Request_& message) {
    const Uuid id = message.goal_id().uuid();
    const Uuid client_id = message.goal().client_id().uuid();
    const std::string name = to_string(id);
    auto reject = [&](const std::string& reason) {
      publish_goal_event(id, client_id, false, reason);
      log("goal " + name + " rejected: " + reason);
    };
    if (is_zero(id)) return reject("goal id is zero (the client must make a random UUID)");
    if (goals_.count(id) != 0) return reject("duplicate goal id " + name);
    if (shutting_down_) return reject("the server is shutting down");
    auto goal = std::make_shared<Goal>();
    try {
      goal->request = to_plan_request(message.goal(), options_.limits);
    } catch (const std::exception& error) {
      return reject(error.what());
    }
    if (queued_.size() >= options_.max_queued) {
      return reject("the queue is full: " + std::to_string(queued_.size()) +
                    " goals are waiting (--max-queued " + std::to_string(options_.max_queued) +
                    ")");
    }
    goal->id = id;
    goal->client_id = client_id;
    goal->stamp = now_stamp();
    goals_[id] = goal;
    queued_.push_back(goal);
    publish_goal_event(id, client_id, true, "");
    publish_status_locked();
    log("goal " + name + " accepted: " + describe(goal->request));
    work_available_.notify_one();
  }

  void handle_cancel_locked(const wire::CancelRequest_& request) {
    wire::CancelReply_ reply;
    reply.request_id(request.request_id());
    const Uuid goal_id = request.goal_id().uuid();
    const Uuid client_id = request.client_id().uuid();
    std::vector<std::shared_ptr<Goal>> targets;
    reply.return_code(kCancelErrorNone);
    if (!is_zero(goal_id)) {
      const auto found = goals_.find(goal_id);
      if (found == goals_.end()) {
        reply.return_code(kCancelErrorUnknownGoal);
      } else if (found->second->terminal) {
        reply.return_code(kCancelErrorGoalTerminated);
      } else {
        targets.push_back(found->second);
      }
    } else {
      for (auto& [id, goal] : goals_) {
        if (!goal->terminal && (is_zero(client_id) || goal->client_id == client_id)) {
          targets.push_back(goal);
        }
      }
      if (targets.empty()) reply.return_code(kCancelErrorRejected);  // as rclcpp: nothing to cancel
    }
    for (const auto& goal : targets) {
      GoalInfo_ info;
      info.goal_id().uuid(goal->id);
      info.stamp(goal->stamp);
      reply.goals_canceling().push_back(info);
      cancel_goal_locked(goal, "canceled on request");
    }
    cancel_reply_writer_->write(&reply);
    log("cancel request " + to_string(request.request_id().uuid()) + ": " +
        std::to_string(targets.size()) + " goals canceling, code " +
        std::to_string(reply.return_code()));
  }

  /// A queued goal ends at once; a running one is flagged and ends within one generation.
  void cancel_goal_locked(const std::shared_ptr<Goal>& goal, const std::string& why) {
    if (goal->status == kStatusCanceling) return;
    const auto queued = std::find(queued_.begin(), queued_.end(), goal);
    if (queued != queued_.end()) {
      queued_.erase(queued);
      wire_action::PlanGrasps_ResultMessage_ result;
      result.goal_id().uuid(goal->id);
      result.status(kStatusCanceled);
      result.result().message(why + " before it started");
      finish_locked(goal, result);
      return;
    }
    goal->cancel_reason = why;
    goal->cancel_requested = true;
    goal->status = kStatusCanceling;
    publish_status_locked();
  }

  void finish_locked(const std::shared_ptr<Goal>& goal,
                     const wire_action::PlanGrasps_ResultMessage_& result) {
    result_writer_->write(const_cast<wire_action::PlanGrasps_ResultMessage_*>(&result));
    goal->status = result.status();
    goal->terminal = true;
    goal->finished = Clock::now();
    publish_status_locked();
    log("goal " + to_string(goal->id) + " " + status_name(goal->status) + ": " +
        result.result().message());
  }

  void publish_status_locked() {
    GoalStatusArray_ array;
    for (const auto& [id, goal] : goals_) {
      GoalStatus_ status;
      status.goal_info().goal_id().uuid(id);
      status.goal_info().stamp(goal->stamp);
      status.status(goal->status);
      array.status_list().push_back(status);
    }
    status_writer_->write(&array);
  }

  void expire_results_locked() {
    const auto now = Clock::now();
    const auto expiry = std::chrono::duration<double>(options_.result_expiry_s);
    bool changed = false;
    for (auto it = goals_.begin(); it != goals_.end();) {
      const Goal& goal = *it->second;
      if (goal.terminal && now - goal.finished >= expiry) {
        wire_action::PlanGrasps_ResultMessage_ key;
        key.goal_id().uuid(goal.id);
        result_writer_->dispose(&key, fdds::HANDLE_NIL);
        result_writer_->unregister_instance(&key, fdds::HANDLE_NIL);
        wire::GoalEvent_ event_key;
        event_key.goal_id().uuid(goal.id);
        goal_event_writer_->dispose(&event_key, fdds::HANDLE_NIL);
        goal_event_writer_->unregister_instance(&event_key, fdds::HANDLE_NIL);
        log("goal " + to_string(goal.id) + " result expired");
        it = goals_.erase(it);
        changed = true;
      } else {
        ++it;
      }
    }
    if (changed) publish_status_locked();
  }

  void shutdown_locked(std::unique_lock<std::mutex>& lock) {
    shutting_down_ = true;
    log("shutting down: canceling every queued and running goal");
    while (!queued_.empty()) cancel_goal_locked(queued_.front(), "server shut down");
    for (auto& [id, goal] : goals_) {
      if (!goal->terminal) cancel_goal_locked(goal, "server shut down");
    }
    workers_exit_ = true;
    work_available_.notify_all();
    lock.unlock();
    for (auto& worker : workers_) worker.join();
    workers_.clear();
    lock.lock();
    for (auto& incoming : inbox_) {
      if (incoming.is_goal) handle_goal_locked(incoming.goal);  // rejected: shutting down
    }
    inbox_.clear();
    lock.unlock();
    const eprosima::fastrtps::Duration_t bound(2, 0);
    result_writer_->wait_for_acknowledgments(bound);
    status_writer_->wait_for_acknowledgments(bound);
    goal_event_writer_->wait_for_acknowledgments(bound);
    log("stopped");
    lock.lock();
  }

  // --- workers -----------------------------------------------------------------------------

  void work() {
    while (true) {
      std::shared_ptr<Goal> goal;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        work_available_.wait(lock, [this] { return workers_exit_ || !queued_.empty(); });
        if (queued_.empty()) return;
        goal = queued_.front();
        queued_.pop_front();
      }
      // graspga clients send their participant's GUID prefix as client id; others get no wait.
      FeedbackReaders::Prefix prefix{};
      std::copy_n(goal->client_id.begin(), prefix.size(), prefix.begin());
      if (!is_zero(goal->client_id)) feedback_readers_.wait_for(prefix, std::chrono::seconds(2));
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (goal->terminal) continue;  // canceled while waiting
        goal->status = kStatusExecuting;
        publish_status_locked();
        log("goal " + to_string(goal->id) + " executing");
      }
      wire_action::PlanGrasps_ResultMessage_ result = execute(*goal);
      std::lock_guard<std::mutex> lock(mutex_);
      finish_locked(goal, result);
    }
  }

  wire_action::PlanGrasps_ResultMessage_ execute(Goal& goal) {
    const auto start = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    const PlanRequest& request = goal.request;
    const PlanParameters& parameters = request.parameters;
    SearchParameters search = parameters.search;
    search.threads = 1;  // goals run in parallel on the --workers threads, one thread each
    wire_action::PlanGrasps_ResultMessage_ message;
    message.goal_id().uuid(goal.id);
    try {
      PointSet points = request.points;
      if (!request.normals_given) points.normals = estimate_inward_normals(points.positions);
      const GraspProblem problem(std::move(points), parameters.contact_model);
      const auto evaluator = make_evaluator(problem, options_.evaluator);
      Random rng(search.seed);
      bool timed_out = false;
      wire_action::PlanGrasps_FeedbackMessage_ feedback;
      feedback.goal_id().uuid(goal.id);
      auto publish = [&](const GenerationReport& report) {
        feedback.feedback(make_feedback(report, problem.points(), elapsed()));
        feedback.feedback().stamp(now_stamp());
        feedback_writer_->write(&feedback);
      };
      const SearchResult result =
          goal.cancel_requested
              ? SearchResult{}
              : run_search(
                    *evaluator, problem.points(), search, rng, [&](const GenerationReport& report) {
                      bool go_on = true;
                      if (goal.cancel_requested) go_on = false;
                      if (parameters.time_limit_s > 0.0 && elapsed() >= parameters.time_limit_s) {
                        timed_out = true;
                        go_on = false;
                      }
                      if (report.generation % parameters.feedback_every == 0 ||
                          report.generation == search.generations || !go_on) {
                        publish(report);
                      }
                      return go_on;
                    });
      const RunRecord record =
          make_run_record(request.object_name, request.object_source, problem.points(),
                          problem.frame(), parameters, result, elapsed());
      auto& out = message.result();
      for (const GraspRecord& grasp : record.grasps) out.grasps().push_back(to_wire_grasp(grasp));
      for (const GenerationReport& g : record.generations)
        out.generations().push_back(to_wire_stats(g));
      out.evaluations(record.evaluations);
      out.unique_force_closure(static_cast<std::uint32_t>(record.unique_force_closure));
      out.final_population_force_closure(
          static_cast<std::uint32_t>(record.final_population_force_closure));
      out.elapsed_s(record.elapsed_s);
      out.centroid({problem.frame().centroid.x(), problem.frame().centroid.y(),
                    problem.frame().centroid.z()});
      out.torque_scale(problem.frame().torque_scale);
      if (!request.normals_given) {
        const auto& n = problem.points().normals;
        out.estimated_normals(std::vector<double>(n.data(), n.data() + n.size()));
      }
      const std::string summary = std::to_string(record.unique_force_closure) +
                                  " unique force-closure grasps in " +
                                  std::to_string(record.evaluations) + " evaluations";
      if (goal.cancel_requested) {
        std::string reason;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          reason = goal.cancel_reason;
        }
        message.status(kStatusCanceled);
        out.message(reason + " after " + std::to_string(record.generations.size()) +
                    " generations: " + summary);
      } else if (timed_out) {
        message.status(kStatusAborted);
        out.message("time limit of " + std::to_string(parameters.time_limit_s) +
                    " s reached after " + std::to_string(record.generations.size()) +
                    " generations: " + summary);
      } else {
        message.status(kStatusSucceeded);
        out.message(summary);
      }
    } catch (const std::exception& error) {
      message.status(kStatusAborted);
      message.result().message(error.what());
      message.result().elapsed_s(elapsed());
    }
    return message;
  }

  ServerOptions options_;
  ActionTopics topics_;
  std::unique_ptr<Participant> participant_;
  TakeListener<wire_action::PlanGrasps_SendGoal_Request_> goal_listener_;
  TakeListener<wire::CancelRequest_> cancel_listener_;
  FeedbackReaders feedback_readers_;
  fdds::DataWriter* goal_event_writer_ = nullptr;
  fdds::DataWriter* cancel_reply_writer_ = nullptr;
  fdds::DataWriter* feedback_writer_ = nullptr;
  fdds::DataWriter* status_writer_ = nullptr;
  fdds::DataWriter* result_writer_ = nullptr;

  std::mutex mutex_;
  std::condition_variable inbox_changed_;
  std::condition_variable work_available_;
  std::deque<Incoming> inbox_;
  std::map<Uuid, std::shared_ptr<Goal>> goals_;
  std::deque<std::shared_ptr<Goal>> queued_;
  std::vector<std::thread> workers_;
  bool stop_requested_ = false;
  bool shutting_down_ = false;
  bool workers_exit_ = false;
};

GraspServer::GraspServer(ServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}
GraspServer::~GraspServer() = default;
void GraspServer::run() { impl_->run(); }
void GraspServer::stop() { impl_->stop(); }

}  // namespace graspga::dds
