#include "graspga_client.h"

#include "client_impl.h"

namespace graspga::client {

using Clock = std::chrono::steady_clock;

double default_result_timeout_s(const Goal& goal) {
  const double limit = goal.search().time_limit_s();
  return limit > 0.0 ? limit + 60.0 : 3600.0;
}

// --- Client --------------------------------------------------------------------------------

Client::Client(int domain, const std::string& action_name, const std::string& profile_file,
               const std::string& security_dir)
    : impl_(std::make_unique<Impl>(domain, action_name,
                                   dds::ParticipantOptions{profile_file, security_dir})) {
  const auto prefix = impl_->guid_prefix();
  std::copy(prefix.begin(), prefix.end(), client_id_.begin());
}

Client::~Client() = default;

bool Client::wait_for_server(std::chrono::milliseconds timeout) {
  return impl_->wait_for_server(timeout);
}

bool Client::server_available() const { return impl_->server_available(); }

std::string Client::discovery_state() const { return impl_->discovery_state(); }

void Client::set_server_grace(std::chrono::milliseconds grace) { impl_->set_server_grace(grace); }

std::vector<::graspga_interfaces::msg::dds_::ServerState_> Client::servers() const {
  return impl_->servers();
}

std::size_t Client::tracked_goals() const { return impl_->tracked_goals(); }

std::shared_ptr<GoalHandle> Client::submit(Goal goal, std::optional<Uuid> goal_id, bool name_server,
                                           std::optional<double> result_timeout_s) {
  const Uuid id = goal_id.value_or(dds::make_uuid());
  const double timeout = result_timeout_s.value_or(default_result_timeout_s(goal));
  if (!(timeout >= 0.0)) throw std::invalid_argument("result timeout must be >= 0 seconds");
  auto state = impl_->track(id, client_id_);
  SendGoalRequest request;
  request.goal_id().uuid(id);
  goal.client_id().uuid(client_id_);
  if (goal.epoch() == 0) goal.epoch(1);
  request.goal(std::move(goal));
  impl_->submit(state, std::move(request), name_server, timeout);
  return std::shared_ptr<GoalHandle>(new GoalHandle(*this, id, state));
}

std::shared_ptr<GoalHandle> Client::attach(const Uuid& goal_id) {
  auto state = impl_->track(goal_id, std::nullopt);
  impl_->follow_all_goals();
  return std::shared_ptr<GoalHandle>(new GoalHandle(*this, goal_id, state));
}

CancelOutcome Client::cancel_all(std::chrono::milliseconds timeout) {
  return impl_->cancel(Uuid{}, client_id_, Uuid{}, impl_->servers_holding_goals(), timeout);
}

// --- GoalHandle ----------------------------------------------------------------------------

namespace {

/// Waits on a goal's state until `ready`, the timeout, the goal's result timeout, or no server
/// is left (checked every 100 ms so a lost server ends the wait within the DDS lease plus
/// 100 ms).
template <typename Ready>
bool wait_on(Client::Impl& client, GoalHandle::State& state, std::unique_lock<std::mutex>& lock,
             std::chrono::milliseconds timeout, Ready ready) {
  const auto deadline = Clock::now() + timeout;
  while (!ready()) {
    if (state.timed_out) throw ResultTimeout(state.timeout_message);
    client.check_server();
    const auto now = Clock::now();
    if (now >= deadline) return false;
    state.changed.wait_for(
        lock, std::min<Clock::duration>(deadline - now, std::chrono::milliseconds(100)));
  }
  return true;
}

}  // namespace

Acceptance GoalHandle::wait_accepted(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(state_->mutex);
  wait_on(*client_.impl_, *state_, lock, timeout,
          [&] { return state_->acceptance != Acceptance::kPending || state_->result.has_value(); });
  return state_->acceptance;
}

std::string GoalHandle::rejection_reason() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->acceptance == Acceptance::kRejected ? state_->reason : "";
}

std::optional<Feedback> GoalHandle::next_feedback(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(state_->mutex);
  auto ready = [&] {
    return !state_->feedback.empty() || state_->result.has_value() ||
           state_->acceptance == Acceptance::kRejected;
  };
  if (!state_->feedback.empty() || wait_on(*client_.impl_, *state_, lock, timeout, ready)) {
    if (!state_->feedback.empty()) {
      Feedback f = std::move(state_->feedback.front());
      state_->feedback.pop_front();
      return f;
    }
  }
  return std::nullopt;
}

void GoalHandle::on_feedback(std::function<void(const Feedback&)> callback) {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->callback = std::move(callback);
  }
  client_.impl_->queue_callback(state_);
}

std::optional<ResultMessage> GoalHandle::wait_result(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(state_->mutex);
  // The result may already be here even if the server is gone: look before checking.
  if (state_->result) return state_->result;
  wait_on(*client_.impl_, *state_, lock, timeout, [&] {
    return state_->result.has_value() || state_->acceptance == Acceptance::kRejected;
  });
  return state_->result;
}

bool GoalHandle::timed_out() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->timed_out;
}

std::int8_t GoalHandle::status() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->status;
}

Uuid GoalHandle::server_id() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->acceptance == Acceptance::kAccepted ? state_->server : Uuid{};
}

std::vector<Failover> GoalHandle::failovers() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->failovers;
}

std::uint32_t GoalHandle::epoch() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->epoch;
}

CancelOutcome GoalHandle::cancel(std::chrono::milliseconds timeout) {
  // The goal and the cancel travel on different topics and may arrive in either order: a cancel
  // asked for before the acceptance is sent once the server has answered the goal.
  const auto start = Clock::now();
  client_.impl_->note_cancel(state_, id_);
  CancelOutcome outcome;
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    if (state_->result && state_->result->status() == dds::kStatusCanceled &&
        dds::is_zero(state_->result->server_id().uuid())) {
      outcome.return_code = dds::kCancelErrorNone;  // no server had it: it ends here
      outcome.goals_canceling.push_back(id_);
      return outcome;
    }
  }
  Acceptance acceptance = Acceptance::kPending;
  try {
    acceptance = wait_accepted(timeout / 2);
  } catch (const ResultTimeout&) {
    return outcome;  // its cancel went out when its result timeout passed
  }
  if (acceptance == Acceptance::kRejected) {
    outcome.return_code = dds::kCancelErrorRejected;
    return outcome;
  }
  const auto left =
      std::chrono::duration_cast<std::chrono::milliseconds>(timeout - (Clock::now() - start));
  const Uuid server = server_id();
  std::set<Uuid> repliers;
  if (!dds::is_zero(server)) repliers.insert(server);
  return client_.impl_->cancel(id_, Uuid{}, server, repliers,
                               std::max(left, std::chrono::milliseconds(0)));
}

}  // namespace graspga::client
