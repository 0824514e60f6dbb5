#include "fleet_simulation.h"

#include <algorithm>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <queue>
#include <random>
#include <set>
#include <sstream>

namespace graspga::sim {
namespace {

using dds::DeliveryAction;
using dds::DeliveryEnd;
using dds::FleetAction;
using dds::GoalDecision;
using dds::Uuid;

constexpr double kLease = 3.0;
constexpr double kAnnouncePeriod = 1.0;  // lease / 3, as graspga's participants announce
constexpr double kStatePeriod = 1.0;
constexpr double kNever = 1e18;
constexpr double kDeadline = 120.0;  // a goal's overall result timeout, from its submission

enum class Kind { kAnnounce, kGoal, kCancel, kEvent, kResult, kState };

const char* kind_name(Kind kind) {
  switch (kind) {
    case Kind::kAnnounce:
      return "announce";
    case Kind::kGoal:
      return "goal";
    case Kind::kCancel:
      return "cancel";
    case Kind::kEvent:
      return "event";
    case Kind::kResult:
      return "result";
    case Kind::kState:
      return "state";
  }
  return "?";
}

enum Status { kSucceeded = 1, kCanceled = 2 };

struct Msg {
  Kind kind = Kind::kAnnounce;
  int src = 0, dst = 0;
  std::uint64_t src_gen = 0, dst_gen = 0;
  Uuid goal{}, named{}, client{};
  std::uint32_t epoch = 1;
  std::uint64_t fingerprint = 0;
  double written = 0.0;
  double duration = 0.0;
  bool accepted = false;
  int status = 0;
  dds::ServerView view;
};

/// One direction of discovery: what node `a` knows of node `b`.
struct Link {
  bool known = false;
  double last_heard = -kNever;
  std::uint64_t gen = 0;  ///< Raised each time `a` gives `b` up.
  double matched_at = kNever;
  double last_delivery[6] = {};  ///< Per topic: DDS keeps a writer's samples in order.
};

struct Work {
  Uuid client{};
  int client_node = -1;
  std::uint64_t fingerprint = 0;
  double remaining = 0.0;
  std::uint32_t epoch = 1;
  bool running = false;
  bool done = false;
  bool canceled = false;
  bool held = false;
  int status = 0;
};

struct ServerPart {
  std::unique_ptr<dds::FleetMachine> fleet;
  int workers = 1;
  std::size_t max_queued = 16;
  std::map<Uuid, Work> book;
  std::deque<Uuid> queue;
  std::map<Uuid, Msg> shadows;
  std::vector<Msg> deferred;
  std::map<Uuid, Msg> events;   ///< Transient-local history, latest per goal.
  std::map<Uuid, Msg> results;  ///< Likewise.
  double last_work = 0.0;
  double last_state = -kNever;
  bool state_dirty = true;
};

struct ClientGoal {
  std::uint64_t fingerprint = 0;
  double duration = 0.0;
  double submit_at = 0.0;
  double deadline = kNever;
  double cancel_at = kNever;
  bool submitted = false;
  bool cancel = false;
  int ends = 0;
  DeliveryEnd how = DeliveryEnd::kResult;
};

struct ClientPart {
  std::unique_ptr<dds::DeliveryMachine> machine;
  bool named = true;
  std::map<Uuid, ClientGoal> goals;
  std::set<Uuid> matched;
};

struct Node {
  bool server = false;
  Uuid id{};
  bool alive = false;
  bool frozen = false;
  double resume_at = 0.0;
  double skew = 0.0;
  std::uint64_t token = 0;  ///< Ticks and announcements of an earlier run of the node are stale.
  ServerPart s;
  ClientPart c;
};

class Simulation {
 public:
  explicit Simulation(const SimOptions& options) : options_(options), rng_(options.seed) {
    report_.seed = options.seed;
  }

  SimReport run() {
    plan();
    while (!events_.empty()) {
      Event event = events_.top();
      events_.pop();
      now_ = event.at;
      if (now_ > horizon_) break;
      event.run();
      if (now_ >= calm_after_ && all_ended()) break;
    }
    finish();
    report_.simulated_s = now_;
    return report_;
  }

 private:
  struct Event {
    double at;
    std::uint64_t seq;
    std::function<void()> run;
    bool operator<(const Event& other) const {
      return at != other.at ? at > other.at : seq > other.seq;
    }
  };

  // --- randomness and bookkeeping ---------------------------------------------------------

  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  Uuid random_id() {
    Uuid id{};
    for (auto& byte : id) byte = static_cast<std::uint8_t>(pick(256));
    return id;
  }
  double wall(int node) const { return now_ + nodes_[node].skew; }

  void at(double when, std::function<void()> run) {
    events_.push(Event{when, seq_++, std::move(run)});
  }

  void trace(int node, const std::string& line) {
    if (!options_.trace) return;
    std::ostringstream text;
    text.setf(std::ios::fixed);
    text.precision(3);
    text << now_ << " " << (nodes_[node].server ? "S" : "C") << node << " " << line << "\n";
    report_.trace += text.str();
  }

  void violation(const std::string& what) {
    std::ostringstream text;
    text.setf(std::ios::fixed);
    text.precision(3);
    text << "t=" << now_ << ": " << what;
    report_.violations.push_back(text.str());
  }

  int node_of(const Uuid& id) const {
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].id == id) return static_cast<int>(i);
    return -1;
  }

  Link& link(int a, int b) { return links_[a][b]; }

  // --- the scenario ---------------------------------------------------------------------

  void plan() {
    std::ostringstream scenario;
    drop_rate_ = chance(0.5) ? uniform(0.0, 0.05) : 0.0;
    long_tail_ = chance(0.3);  // a few samples take longer than the claim time, discovery too
    server_faults_ = long_tail_;
    const int servers = 1 + pick(4);
    const int clients = 1 + pick(3);
    scenario << servers << " servers, " << clients << " clients, drop " << drop_rate_
             << (long_tail_ ? ", long delays" : "");
    for (int i = 0; i < servers; ++i) start_server(uniform(0.0, 1.0), 1 + pick(2));
    for (int i = 0; i < clients; ++i) {
      const int node = add_node(false);
      ClientPart& client = nodes_[node].c;
      client.named = pick(4) != 0;
      const int goals = 1 + pick(6);
      for (int g = 0; g < goals; ++g) {
        ClientGoal goal;
        goal.fingerprint = std::uniform_int_distribution<std::uint64_t>()(rng_);
        goal.duration = chance(0.7) ? uniform(0.05, 1.0) : uniform(1.0, 8.0);
        goal.submit_at = uniform(0.3, 12.0);
        goal.deadline = goal.submit_at + kDeadline;
        if (chance(0.1)) goal.cancel_at = goal.submit_at + uniform(0.0, 3.0);
        client.goals[random_id()] = goal;
        ++report_.goals;
      }
      scenario << "; client " << node << (client.named ? " naming" : " unnamed") << " x" << goals;
      start(node, uniform(0.0, 2.0));
    }
    const int faults = pick(5);
    double last_fault_end = 12.0;
    for (int f = 0; f < faults; ++f) {
      const double when = uniform(1.0, 18.0);
      const int kind = pick(100);
      if (kind < 35 || kind >= 45) server_faults_ = true;
      if (kind < 35) {
        const double length =
            chance(0.5) ? uniform(kLease + 0.5, 12.0) : uniform(0.3, kLease + 0.5);
        at(when, [this, length] { freeze(pick_live(true), length); });
        scenario << "; freeze a server " << length << " s at " << when;
        last_fault_end = std::max(last_fault_end, when + length);
      } else if (kind < 45) {
        const double length = uniform(0.3, 10.0);
        at(when, [this, length] { freeze(pick_live(false), length); });
        scenario << "; freeze a client " << length << " s at " << when;
        last_fault_end = std::max(last_fault_end, when + length);
      } else if (kind < 65) {
        at(when, [this] { kill(pick_live(true), false); });
        scenario << "; kill a server at " << when;
      } else if (kind < 85) {
        const double after = uniform(0.2, 5.0);
        at(when, [this, after] { restart(pick_live(true), after); });
        scenario << "; restart a server (" << after << " s) at " << when;
        last_fault_end = std::max(last_fault_end, when + after);
      } else {
        const double length = uniform(0.5, 2.0);
        at(when, [this, length] { lag_until_ = now_ + length; });
        scenario << "; lag " << length << " s at " << when;
        last_fault_end = std::max(last_fault_end, when + length);
      }
    }
    // Late work and results of resumed servers must show before the run ends.
    calm_after_ = last_fault_end + 12.0;
    horizon_ = 12.0 + kDeadline + 5.0;
    report_.scenario = scenario.str();
  }

  int add_node(bool server) {
    Node node;
    node.server = server;
    node.id = random_id();
    node.skew = uniform(-0.02, 0.02);
    nodes_.push_back(std::move(node));
    for (auto& row : links_) row.resize(nodes_.size());
    links_.emplace_back(nodes_.size());
    return static_cast<int>(nodes_.size()) - 1;
  }

  void start_server(double when, int workers) {
    const int node = add_node(true);
    nodes_[node].s.workers = workers;
    start(node, when);
  }

  void start(int node, double when) {
    at(when, [this, node] {
      Node& n = nodes_[node];
      n.alive = true;
      if (n.server) {
        n.s.fleet = std::make_unique<dds::FleetMachine>(n.id, dds::FleetTiming{}, now_, wall(node),
                                                        options_.server_rules);
        n.s.last_work = now_;
      } else {
        n.c.machine =
            std::make_unique<dds::DeliveryMachine>(dds::DeliveryTiming{}, options_.client_rules);
      }
      trace(node, "starts");
      resume_timers(node);
    });
  }

  void resume_timers(int node) {
    const std::uint64_t token = ++nodes_[node].token;
    at(now_ + uniform(0.0, 0.05), [this, node, token] { announce(node, token); });
    at(now_ + uniform(0.0, 0.05), [this, node, token] { tick(node, token); });
  }

  int pick_live(bool server) {
    std::vector<int> live;
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].alive && !nodes_[i].frozen && nodes_[i].server == server)
        live.push_back(static_cast<int>(i));
    return live.empty() ? -1 : live[pick(static_cast<int>(live.size()))];
  }

  int live_servers() const {
    int count = 0;
    for (const Node& node : nodes_) count += node.server && node.alive;
    return count;
  }

  void freeze(int node, double length) {
    if (node < 0) return;
    ++report_.freezes;
    Node& n = nodes_[node];
    n.frozen = true;
    n.resume_at = now_ + length;
    trace(node, "freezes for " + std::to_string(length) + " s");
    at(n.resume_at, [this, node] {
      Node& m = nodes_[node];
      if (!m.alive) return;
      m.frozen = false;
      trace(node, "resumes");
      if (m.server) m.s.last_work = now_;  // no work was done while stopped
      resume_timers(node);
    });
  }

  void kill(int node, bool restarting) {
    if (node < 0) return;
    if (!restarting && live_servers() <= 1) {
      restart(node, uniform(0.2, 3.0));  // never leave the fleet empty for good
      return;
    }
    ++report_.kills;
    nodes_[node].alive = false;
    trace(node, "is killed");
  }

  void restart(int node, double after) {
    if (node < 0) return;
    ++report_.restarts;
    kill(node, true);
    start_server(now_ + after, nodes_[node].s.workers);
  }

  // --- the network ------------------------------------------------------------------------

  double delay() {
    if (now_ < lag_until_) return uniform(0.5, 2.5);
    if (long_tail_ && chance(0.005)) return uniform(1.0, 2.5);
    if (chance(0.03)) return uniform(0.05, 0.8);
    return uniform(0.0005, 0.005);
  }

  void send(int src, int dst, Msg msg) {
    Link& out = link(src, dst);
    if (!out.known) return;  // a writer sends to the readers it has matched
    msg.src = src;
    msg.dst = dst;
    msg.src_gen = out.gen;
    msg.dst_gen = link(dst, src).gen;
    if ((msg.kind == Kind::kGoal || msg.kind == Kind::kCancel) && chance(drop_rate_)) {
      trace(src, std::string("drops a ") + kind_name(msg.kind) + " to " + std::to_string(dst));
      return;
    }
    double& last = out.last_delivery[static_cast<int>(msg.kind)];
    const double when = std::max(now_ + delay(), last + 1e-6);
    last = when;
    at(when, [this, msg] { arrive(msg); });
  }

  void arrive(const Msg& msg) {
    Node& dst = nodes_[msg.dst];
    if (!dst.alive) return;
    if (dst.frozen) {
      at(dst.resume_at + 1e-6, [this, msg] { arrive(msg); });
      return;
    }
    if (link(msg.src, msg.dst).gen != msg.src_gen) return;  // the writer gave the reader up
    if (link(msg.dst, msg.src).gen != msg.dst_gen) return;  // the reader gave the writer up
    if (!link(msg.dst, msg.src).known) {
      // The reader has not discovered the writer yet: the writer keeps the sample and sends it
      // again, while it lives.
      if (nodes_[msg.src].alive) at(now_ + 0.05, [this, msg] { arrive(msg); });
      return;
    }
    // Fast DDS takes any message from a participant as a sign of its life, not only its
    // announcements.
    link(msg.dst, msg.src).last_heard = now_;
    deliver(msg);
  }

  void announce(int node, std::uint64_t token) {
    Node& n = nodes_[node];
    if (!n.alive || n.frozen || n.token != token) return;
    for (std::size_t other = 0; other < nodes_.size(); ++other) {
      if (static_cast<int>(other) == node) continue;
      const int dst = static_cast<int>(other);
      at(now_ + uniform(0.0005, 0.02), [this, node, dst] { heard(dst, node); });
    }
    at(now_ + kAnnouncePeriod, [this, node, token] { announce(node, token); });
  }

  /// `node` hears `from`'s announcement.
  void heard(int node, int from) {
    Node& n = nodes_[node];
    if (!n.alive || n.frozen || !nodes_[from].alive) return;
    Link& in = link(node, from);
    in.last_heard = now_;
    if (in.known) return;
    in.known = true;
    // Endpoint discovery takes tens of milliseconds, and on a loaded machine (this seed's long
    // delays) sometimes longer than a server's settle time.
    in.matched_at = now_ + (long_tail_ && chance(0.05) ? uniform(0.2, 1.5) : uniform(0.005, 0.2));
    trace(node, "discovers " + std::to_string(from));
    // A participant answers a new one's announcement with its own at once (Fast DDS's PDP).
    at(now_ + uniform(0.0005, 0.02), [this, node, from] { heard(from, node); });
    if (link(from, node).known) {
      const double both = std::max(in.matched_at, link(from, node).matched_at);
      at(both, [this, node, from] {
        replay(node, from);
        replay(from, node);
      });
    }
  }

  /// A writer matched a reader again: its transient-local history goes to it.
  void replay(int from, int to) {
    Node& n = nodes_[from];
    if (!n.alive || !n.server || !link(from, to).known) return;
    if (n.frozen) {
      at(n.resume_at + 1e-6, [this, from, to] { replay(from, to); });
      return;
    }
    if (n.s.fleet) send(from, to, state_message(from));
    if (nodes_[to].server) return;
    for (const auto& [goal, event] : n.s.events)
      if (event.dst == to) send(from, to, event);
    for (const auto& [goal, result] : n.s.results)
      if (result.dst == to) send(from, to, result);
  }

  void check_leases(int node) {
    for (std::size_t other = 0; other < nodes_.size(); ++other) {
      Link& in = link(node, static_cast<int>(other));
      if (!in.known || now_ - in.last_heard <= kLease) continue;
      in.known = false;
      ++in.gen;
      in.matched_at = kNever;
      trace(node, "loses " + std::to_string(other));
      const Node& lost = nodes_[other];
      if (!lost.server) continue;
      if (nodes_[node].server) {
        handle_fleet(node, nodes_[node].s.fleet->on_peer_lost(lost.id, now_));
      } else {
        handle_delivery(node, nodes_[node].c.machine->on_server_lost(lost.id, now_, wall(node)));
      }
    }
  }

  // --- a node's turn ----------------------------------------------------------------------

  void tick(int node, std::uint64_t token) {
    Node& n = nodes_[node];
    if (!n.alive || n.frozen || n.token != token) return;
    if (n.server) {
      server_tick(node);
    } else {
      client_tick(node);
    }
    at(now_ + uniform(0.1, 0.25), [this, node, token] { tick(node, token); });
  }

  void deliver(const Msg& msg) {
    const int node = msg.dst;
    Node& n = nodes_[node];
    if (msg.kind == Kind::kAnnounce) return;
    if (n.server) {
      ServerPart& s = n.s;
      switch (msg.kind) {
        case Kind::kGoal:
          handle_goal(node, msg);
          break;
        case Kind::kCancel:
          handle_cancel(node, msg);
          break;
        case Kind::kState:
          handle_fleet(node, s.fleet->on_peer_state(msg.view, now_));
          break;
        default:
          break;
      }
      return;
    }
    ClientPart& c = n.c;
    const Uuid server = nodes_[msg.src].id;
    switch (msg.kind) {
      case Kind::kEvent:
        handle_delivery(node, c.machine->on_event(msg.goal, server, msg.epoch, msg.accepted, now_));
        break;
      case Kind::kResult:
        if (c.machine->on_result(msg.goal, server, msg.epoch)) {
          trace(node, "takes the result of " + short_id(msg.goal) + " from " +
                          std::to_string(msg.src) + " at epoch " + std::to_string(msg.epoch));
          ended(node, msg.goal, DeliveryEnd::kResult, &msg);
        }
        break;
      case Kind::kState:
        handle_delivery(node, c.machine->on_server_state(msg.view, now_, wall(node)));
        break;
      default:
        break;
    }
  }

  static std::string short_id(const Uuid& id) { return dds::to_string(id).substr(0, 8); }

  ClientGoal& client_goal(int client, const Uuid& goal) { return nodes_[client].c.goals[goal]; }

  // --- servers ------------------------------------------------------------------------------

  Msg state_message(int node) {
    ServerPart& s = nodes_[node].s;
    Msg msg;
    msg.kind = Kind::kState;
    msg.view = s.fleet->own_view();
    msg.view.workers = s.workers;
    msg.view.max_queued = static_cast<int>(s.max_queued);
    std::vector<dds::GoalClaim> running, queued;
    for (const dds::GoalClaim& claim : msg.view.running) {
      const auto work = s.book.find(claim.goal);
      (work != s.book.end() && work->second.running ? running : queued).push_back(claim);
    }
    msg.view.running = running;
    msg.view.queued = queued;
    return msg;
  }

  void publish_state(int node) {
    ServerPart& s = nodes_[node].s;
    const Msg msg = state_message(node);
    for (std::size_t other = 0; other < nodes_.size(); ++other)
      if (static_cast<int>(other) != node) send(node, static_cast<int>(other), msg);
    s.last_state = now_;
    s.state_dirty = false;
  }

  void server_tick(int node) {
    ServerPart& s = nodes_[node].s;
    const double worked = now_ - s.last_work;
    s.last_work = now_;
    // After a stop, the worker or the control loop may run first.
    const bool work_first = chance(0.5);
    if (work_first) progress(node, worked);
    handle_fleet(node, s.fleet->on_tick(now_, wall(node)));
    if (!work_first) progress(node, worked);
    check_leases(node);
    int busy = 0;
    for (const auto& [goal, work] : s.book) busy += work.running && !work.done;
    while (busy < s.workers && !s.queue.empty()) {
      const Uuid goal = s.queue.front();
      s.queue.pop_front();
      auto found = s.book.find(goal);
      if (found == s.book.end() || found->second.done) continue;
      found->second.running = true;
      ++busy;
      ++report_.executions;
      s.state_dirty = true;
      trace(node, "runs " + short_id(goal));
    }
    if (s.state_dirty || now_ - s.last_state >= kStatePeriod) publish_state(node);
  }

  void progress(int node, double worked) {
    ServerPart& s = nodes_[node].s;
    std::vector<Uuid> finished;
    for (auto& [goal, work] : s.book) {
      if (!work.running || work.done) continue;
      work.remaining -= worked;
      if (work.remaining <= 0.0 || work.canceled) finished.push_back(goal);
    }
    for (const Uuid& goal : finished) finish(node, goal);
  }

  void finish(int node, const Uuid& goal) {
    ServerPart& s = nodes_[node].s;
    Work& work = s.book[goal];
    work.done = true;
    work.running = false;
    work.status = work.canceled ? kCanceled : kSucceeded;
    s.state_dirty = true;
    const dds::ResultDecision decision = s.fleet->on_finished(goal, now_);
    if (!decision.publish) {
      work.held = s.fleet->holds(goal);
      trace(node, "holds the result of " + short_id(goal));
      if (!work.held) s.book.erase(goal);
      return;
    }
    publish_result(node, goal, decision.epoch);
  }

  void publish_result(int node, const Uuid& goal, std::uint32_t epoch) {
    ServerPart& s = nodes_[node].s;
    Work& work = s.book[goal];
    work.held = false;
    work.epoch = epoch;
    Msg msg;
    msg.kind = Kind::kResult;
    msg.goal = goal;
    msg.epoch = epoch;
    msg.status = work.status;
    msg.fingerprint = work.fingerprint;
    msg.dst = work.client_node;
    s.results[goal] = msg;
    // A server that ended the goal before may only have done so in vain: it died with the
    // result before the goal's client had it (its history dies with it), so the goal ran again.
    // A goal naming no server is moved by the servers: when one that held it stalls or is lost
    // with its result not yet everywhere, another may take it and finish it too (its client
    // still takes one result). Without server faults, that must not happen either.
    // A second server may finish a goal only in vain for the first: the first became
    // unreachable (died, or stopped past the lease) before its result reached the client, and
    // the client moved the goal after that first result was written.
    auto& finishers = finishers_[goal];
    const bool named = nodes_[work.client_node].c.named;
    for (const auto& [earlier, published] : finishers) {
      if (earlier == node) continue;
      if (!nodes_[earlier].alive && client_goal(work.client_node, goal).ends == 0) continue;
      bool moved_after = false;
      for (const auto& [from, when] : moves_[goal])
        moved_after |= from == earlier && when >= published;
      if (named && moved_after) continue;
      if (named || !server_faults_) {
        violation("two servers published a result of goal " + short_id(goal));
      } else {
        ++report_.unnamed_finished_twice;
      }
    }
    finishers.emplace(node, now_);
    trace(node, "publishes the result of " + short_id(goal) + " at epoch " + std::to_string(epoch));
    send(node, work.client_node, msg);
  }

  void send_event(int node, const Uuid& goal, int client_node, std::uint32_t epoch, bool accepted) {
    Msg msg;
    msg.kind = Kind::kEvent;
    msg.goal = goal;
    msg.epoch = epoch;
    msg.accepted = accepted;
    msg.dst = client_node;
    nodes_[node].s.events[goal] = msg;
    send(node, client_node, msg);
  }

  void accept(int node, const Msg& goal, std::uint32_t epoch) {
    ServerPart& s = nodes_[node].s;
    if (s.queue.size() >= s.max_queued) {
      s.fleet->forget(goal.goal);
      send_event(node, goal.goal, goal.src, epoch, false);
      trace(node, "rejects " + short_id(goal.goal) + ": queue full");
      return;
    }
    Work work;
    work.client = goal.client;
    work.client_node = goal.src;
    work.fingerprint = goal.fingerprint;
    work.remaining = goal.duration;
    work.epoch = epoch;
    s.book[goal.goal] = work;
    s.queue.push_back(goal.goal);
    s.state_dirty = true;
    trace(node, "accepts " + short_id(goal.goal) + " at epoch " + std::to_string(epoch));
    send_event(node, goal.goal, goal.src, epoch, true);
  }

  void handle_goal(int node, const Msg& msg) {
    ServerPart& s = nodes_[node].s;
    dds::GoalArrival arrival;
    arrival.goal = msg.goal;
    arrival.client = msg.client;
    arrival.named = msg.named;
    arrival.epoch = msg.epoch;
    arrival.fingerprint = msg.fingerprint;
    arrival.written = msg.written;
    const GoalDecision decision = s.fleet->on_goal(arrival, now_, wall(node));
    switch (decision.kind) {
      case GoalDecision::kAccept:
        accept(node, msg, decision.epoch);
        break;
      case GoalDecision::kAnswerAgain: {
        auto found = s.book.find(msg.goal);
        if (found == s.book.end()) {
          violation("server " + std::to_string(node) + " answers again a goal it does not hold");
          break;
        }
        Work& work = found->second;
        work.epoch = decision.epoch;
        send_event(node, msg.goal, work.client_node, decision.epoch, true);
        if (decision.release) {
          publish_result(node, msg.goal, decision.epoch);
        } else if (work.done && !work.held) {
          Msg result = s.results[msg.goal];
          result.epoch = decision.epoch;
          s.results[msg.goal] = result;
          send(node, work.client_node, result);
        }
        break;
      }
      case GoalDecision::kRejectReused:
        violation("server " + std::to_string(node) + " refused goal " + short_id(msg.goal) +
                  " as a reused id: " + decision.reason);
        break;
      case GoalDecision::kShadow:
        s.shadows.emplace(msg.goal, msg);
        break;
      case GoalDecision::kDefer:
        s.deferred.push_back(msg);
        break;
      case GoalDecision::kIgnore:
        break;
    }
  }

  void handle_cancel(int node, const Msg& msg) {
    ServerPart& s = nodes_[node].s;
    auto found = s.book.find(msg.goal);
    if (found == s.book.end() || found->second.done) return;
    found->second.canceled = true;
    if (!found->second.running) {
      s.queue.erase(std::remove(s.queue.begin(), s.queue.end(), msg.goal), s.queue.end());
      finish(node, msg.goal);
    }
  }

  void handle_fleet(int node, const std::vector<FleetAction>& actions) {
    ServerPart& s = nodes_[node].s;
    for (const FleetAction& action : actions) {
      switch (action.kind) {
        case FleetAction::kWithdraw:
          trace(node, "withdraws " + short_id(action.goal) + ": " + action.reason);
          s.book.erase(action.goal);
          s.queue.erase(std::remove(s.queue.begin(), s.queue.end(), action.goal), s.queue.end());
          s.state_dirty = true;
          break;
        case FleetAction::kTakeOver: {
          const auto shadow = s.shadows.find(action.goal);
          if (shadow == s.shadows.end()) {
            violation("server " + std::to_string(node) + " takes over a goal it has no sample of");
            s.fleet->forget(action.goal);
            break;
          }
          const Msg goal = shadow->second;
          s.shadows.erase(shadow);
          trace(node, "takes over " + short_id(action.goal) + ": " + action.reason);
          accept(node, goal, action.epoch);
          break;
        }
        case FleetAction::kRelease:
          publish_result(node, action.goal, action.epoch);
          break;
        case FleetAction::kForgetShadow:
          s.shadows.erase(action.goal);
          break;
        case FleetAction::kRetryDeferred: {
          std::vector<Msg> due;
          due.swap(s.deferred);
          for (const Msg& goal : due) handle_goal(node, goal);
          break;
        }
        case FleetAction::kStalled:
          trace(node, "stalled " + std::to_string(action.seconds) + " s");
          s.state_dirty = true;
          break;
      }
    }
  }

  // --- clients ------------------------------------------------------------------------------

  void client_tick(int node) {
    ClientPart& c = nodes_[node].c;
    check_leases(node);
    std::set<Uuid> matched;
    for (std::size_t other = 0; other < nodes_.size(); ++other) {
      const Link& out = link(node, static_cast<int>(other));
      if (nodes_[other].server && out.known && now_ >= out.matched_at)
        matched.insert(nodes_[other].id);
    }
    if (matched != c.matched) {
      c.matched = matched;
      handle_delivery(node, c.machine->on_matched(matched, now_, wall(node)));
    }
    for (auto& [id, goal] : c.goals) {
      if (!goal.submitted && now_ >= goal.submit_at) {
        goal.submitted = true;
        trace(node, "submits " + short_id(id));
        handle_delivery(node, c.machine->submit(id, c.named, goal.deadline, now_, wall(node)));
      }
      if (goal.submitted && !goal.cancel && now_ >= goal.cancel_at) {
        goal.cancel = true;
        const Uuid server = c.machine->server_of(id);
        handle_delivery(node, c.machine->note_cancel(id));
        const int target = node_of(server);
        if (target >= 0) {
          Msg cancel;
          cancel.kind = Kind::kCancel;
          cancel.goal = id;
          send(node, target, cancel);
        }
      }
    }
    handle_delivery(node, c.machine->on_tick(now_, wall(node)));
  }

  void handle_delivery(int node, const std::vector<DeliveryAction>& actions) {
    ClientPart& c = nodes_[node].c;
    for (const DeliveryAction& action : actions) {
      switch (action.kind) {
        case DeliveryAction::kSend: {
          const ClientGoal& goal = c.goals[action.goal];
          Msg msg;
          msg.kind = Kind::kGoal;
          msg.goal = action.goal;
          msg.named = action.server;
          msg.client = nodes_[node].id;
          msg.epoch = action.epoch;
          msg.fingerprint = goal.fingerprint;
          msg.duration = goal.duration;
          msg.written = wall(node);
          if (!dds::is_zero(action.server) && !c.matched.count(action.server))
            violation("client " + std::to_string(node) + " sends to a server it has not matched");
          trace(node, "sends " + short_id(action.goal) + " at epoch " +
                          std::to_string(action.epoch) + " naming " +
                          (dds::is_zero(action.server) ? std::string("none")
                                                       : std::to_string(node_of(action.server))));
          for (const Uuid& server : c.matched) send(node, node_of(server), msg);
          break;
        }
        case DeliveryAction::kCancel: {
          Msg cancel;
          cancel.kind = Kind::kCancel;
          cancel.goal = action.goal;
          const int target = node_of(action.server);
          if (target >= 0) send(node, target, cancel);
          break;
        }
        case DeliveryAction::kEnd:
          ended(node, action.goal, action.end, nullptr);
          break;
        case DeliveryAction::kFailover:
          ++report_.failovers;
          moves_[action.goal].emplace_back(node_of(action.from), now_);
          trace(node,
                "moves " + short_id(action.goal) + " to " + std::to_string(node_of(action.server)));
          break;
      }
    }
  }

  void ended(int node, const Uuid& id, DeliveryEnd how, const Msg* result) {
    ClientGoal& goal = nodes_[node].c.goals[id];
    if (++goal.ends > 1) violation("goal " + short_id(id) + " ended twice for its client");
    goal.how = how;
    if (now_ > goal.deadline + 0.5) violation("goal " + short_id(id) + " ended after its deadline");
    switch (how) {
      case DeliveryEnd::kResult: {
        ++report_.results;
        // The result of a server the client had moved the goal away from, and not back to, is a
        // fenced server's: it lost the goal.
        const auto& moves = moves_[id];
        if (nodes_[node].c.named && !moves.empty() && moves.back().first == result->src &&
            node_of(nodes_[node].c.machine->server_of(id)) != result->src)
          violation("goal " + short_id(id) + " took the result of a server it had moved it from");
        if (result->fingerprint != goal.fingerprint)
          violation("goal " + short_id(id) + " took another goal's result");
        if (result->status == kCanceled && !goal.cancel)
          violation("goal " + short_id(id) + " ended canceled though nobody canceled it");
        break;
      }
      case DeliveryEnd::kRejected:
        ++report_.rejected;
        break;
      case DeliveryEnd::kCanceledLost:
        ++report_.canceled_lost;
        if (!goal.cancel) violation("goal " + short_id(id) + " ended canceled-lost uncanceled");
        break;
      case DeliveryEnd::kTimedOut:
        ++report_.timed_out;
        violation("goal " + short_id(id) + " timed out: lost");
        break;
    }
    trace(node, "ends " + short_id(id));
  }

  bool all_ended() const {
    for (const Node& node : nodes_) {
      if (node.server || !node.alive) continue;
      for (const auto& [id, goal] : node.c.goals)
        if (goal.ends == 0) return false;
    }
    return true;
  }

  void finish() {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const Node& node = nodes_[i];
      if (node.server || !node.alive) continue;
      for (const auto& [id, goal] : node.c.goals)
        if (goal.ends == 0)
          violation("goal " + short_id(id) + " of client " + std::to_string(i) +
                    " never ended: its client waits for ever");
    }
  }

  SimOptions options_;
  std::mt19937_64 rng_;
  SimReport report_;
  std::priority_queue<Event> events_;
  std::uint64_t seq_ = 0;
  double now_ = 0.0;
  double horizon_ = kNever;
  double calm_after_ = 0.0;
  double drop_rate_ = 0.0;
  bool long_tail_ = false;
  bool server_faults_ = false;  ///< A server stalls, dies or lags in this run.
  double lag_until_ = -1.0;
  std::vector<Node> nodes_;
  std::vector<std::vector<Link>> links_;
  std::map<Uuid, std::map<int, double>> finishers_;  ///< Who published a result, and when.
  std::map<Uuid, std::vector<std::pair<int, double>>> moves_;  ///< A client moved it from, when.
};

}  // namespace

SimReport simulate(const SimOptions& options) { return Simulation(options).run(); }

}  // namespace graspga::sim
