// graspga-soak: many goals from many concurrent clients against one real graspga-server
// process, to find what a long-running server loses or keeps. A program, not a timed test: it
// runs a seeded mix of goals (GA, random search and explore; some canceled once accepted, some
// invalid), checks that every goal ends exactly as planned, and reports goals lost, rejections
// by reason, the server's memory and open file descriptors after the first goals and at the
// end, and goals per second.
//
//   build/bin/graspga-soak [--goals N] [--clients K] [--domain D] [--json] ...  (--help)
//
// Exit status: 0 if no goal was lost and the server's final RSS is within the allowed growth of
// its RSS after the baseline goals; 1 otherwise; 2 for a bad command line.

#include <dirent.h>
#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "graspga_client.h"
#include "io/object_source.h"
#include "server_process.h"
#include "soak_plan.h"

namespace {

using namespace graspga::soak;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using graspga::client::Acceptance;
using graspga::client::Client;
using graspga::client::GoalHandle;

/// A process's memory and descriptors, read from /proc.
struct ProcessSample {
  long rss_kb = -1;   ///< VmRSS.
  long hwm_kb = -1;   ///< VmHWM (peak RSS).
  int open_fds = -1;  ///< Entries of /proc/PID/fd.
  int goals_ended = 0;
  double at_s = 0.0;  ///< Seconds since the first goal was sent.
};

ProcessSample sample_process(pid_t pid) {
  ProcessSample sample;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") status >> sample.rss_kb;
    if (key == "VmHWM:") status >> sample.hwm_kb;
  }
  if (DIR* dir = ::opendir(("/proc/" + std::to_string(pid) + "/fd").c_str())) {
    sample.open_fds = 0;
    while (const dirent* entry = ::readdir(dir))
      if (entry->d_name[0] != '.') ++sample.open_fds;
    ::closedir(dir);
  }
  return sample;
}

/// What happened to one goal, and whether that is what its plan expected.
struct Outcome {
  bool as_expected = false;
  std::string detail;  ///< What went wrong, for a lost goal.
  std::string rejection_reason;
  bool canceled_before_start = false;
};

/// Everything the clients report, under one lock; takes the server's samples as goals end.
class Tally {
 public:
  Tally(const SoakOptions& o, pid_t server, pid_t self)
      : options_(o), server_(server), self_(self), start_(Clock::now()) {
    for (int step = 1; step <= 10; ++step) {
      const int at = static_cast<int>(std::lround(o.goals * step / 10.0));
      if (at > 0 && (checkpoints_.empty() || checkpoints_.back() != at)) checkpoints_.push_back(at);
    }
  }

  void record(const PlannedGoal& goal, const Outcome& outcome) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++ended_;
    if (!outcome.as_expected) {
      lost_.push_back("goal " + std::to_string(goal.index) + " (" + plan_name(goal.plan) + ", " +
                      kMethods[goal.method] + "): " + outcome.detail);
    } else if (goal.plan == Plan::kInvalid) {
      Rejections& kind = rejections_[kInvalidKinds[goal.invalid].name];
      ++kind.count;
      if (kind.reasons.insert(outcome.rejection_reason).second && kind.example.empty())
        kind.example = outcome.rejection_reason;
    } else if (goal.plan == Plan::kSucceed) {
      ++succeeded_;
    } else {
      ++(outcome.canceled_before_start ? canceled_queued_ : canceled_running_);
    }
    if (ended_ == std::min(options_.baseline_goals, options_.goals)) baseline_ = take_locked();
    if (std::find(checkpoints_.begin(), checkpoints_.end(), ended_) != checkpoints_.end())
      trajectory_.push_back(take_locked());
  }

  int ended() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return ended_;
  }

  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    wall_s_ = seconds_since_start();
    final_ = take_locked();
    final_self_ = sample_process(self_);
  }

  /// Prints the report (and the JSON line); returns the exit status.
  int report() const {
    std::lock_guard<std::mutex> lock(mutex_);
    const long lost = static_cast<long>(lost_.size()) + (options_.goals - ended_);
    const double growth =
        baseline_.rss_kb > 0 ? static_cast<double>(final_.rss_kb) / baseline_.rss_kb - 1.0 : 0.0;
    const bool rss_ok = growth <= options_.max_rss_growth;
    const double rate = wall_s_ > 0 ? ended_ / wall_s_ : 0.0;
    int rejected = 0;
    for (const auto& [kind, r] : rejections_) rejected += r.count;

    std::printf(
        "graspga-soak: %d goals from %d clients, server %s --workers %d, %d points, "
        "population %d x %d generations, seed %llu\n",
        options_.goals, options_.clients, options_.server_binary.c_str(), options_.workers,
        options_.points, options_.population, options_.generations,
        static_cast<unsigned long long>(options_.seed));
    std::printf("\n| outcome | goals |\n|---|---|\n");
    std::printf("| succeeded with the whole result | %d |\n", succeeded_);
    std::printf("| canceled while queued | %d |\n", canceled_queued_);
    std::printf("| canceled while running | %d |\n", canceled_running_);
    std::printf("| rejected with the expected reason | %d |\n", rejected);
    std::printf("| **lost** (not ended as planned, or not ended) | **%ld** |\n", lost);
    std::printf(
        "\n| invalid goal | rejected | distinct reasons | the server's reason (first seen) |\n"
        "|---|---|---|---|\n");
    for (const auto& [kind, r] : rejections_)
      std::printf("| %s | %d | %zu | %s |\n", kind.c_str(), r.count, r.reasons.size(),
                  r.example.c_str());
    std::printf(
        "\n| server after | goals ended | s | RSS MB | peak RSS MB | open fds |\n"
        "|---|---|---|---|---|---|\n");
    auto row = [](const char* what, const ProcessSample& s) {
      std::printf("| %s | %d | %.1f | %.1f | %.1f | %d |\n", what, s.goals_ended, s.at_s,
                  s.rss_kb / 1024.0, s.hwm_kb / 1024.0, s.open_fds);
    };
    std::vector<std::pair<const char*, ProcessSample>> rows{{"baseline", baseline_}};
    for (const ProcessSample& s : trajectory_) rows.emplace_back("", s);
    std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
      return a.second.goals_ended < b.second.goals_ended;
    });
    for (const auto& [what, s] : rows) row(what, s);
    row("end", final_);
    std::printf("\nfinal RSS %.1f MB is %+.1f %% of the baseline %.1f MB (allowed %+.0f %%): %s\n",
                final_.rss_kb / 1024.0, 100.0 * growth, baseline_.rss_kb / 1024.0,
                100.0 * options_.max_rss_growth, rss_ok ? "ok" : "TOO MUCH GROWTH");
    std::printf("open fds %d after the baseline, %d at the end\n", baseline_.open_fds,
                final_.open_fds);
    std::printf("this soak process (the %d clients): RSS %.1f MB at the end\n", options_.clients,
                final_self_.rss_kb / 1024.0);
    std::printf("%d goals in %.1f s: %.1f goals/s\n", ended_, wall_s_, rate);
    for (std::size_t i = 0; i < lost_.size() && i < 20; ++i)
      std::printf("lost: %s\n", lost_[i].c_str());
    if (lost_.size() > 20) std::printf("lost: ... and %zu more\n", lost_.size() - 20);

    if (options_.json) {
      std::ostringstream reasons;
      bool first = true;
      for (const auto& [kind, r] : rejections_) {
        reasons << (first ? "" : ",") << "\"" << kind << "\":{\"rejected\":" << r.count
                << ",\"reason\":\"" << json_escaped(r.example) << "\"}";
        first = false;
      }
      std::printf(
          "{\"goals\":%d,\"clients\":%d,\"lost\":%ld,\"succeeded\":%d,\"canceled_queued\":%d,"
          "\"canceled_running\":%d,\"rejected\":%d,\"rejected_by_reason\":{%s},"
          "\"baseline_goals\":%d,\"baseline_rss_kb\":%ld,\"baseline_fds\":%d,"
          "\"final_rss_kb\":%ld,\"final_hwm_kb\":%ld,\"final_fds\":%d,\"rss_growth\":%.4f,"
          "\"client_process_rss_kb\":%ld,\"wall_s\":%.2f,\"goals_per_s\":%.2f}\n",
          options_.goals, options_.clients, lost, succeeded_, canceled_queued_, canceled_running_,
          rejected, reasons.str().c_str(), baseline_.goals_ended, baseline_.rss_kb,
          baseline_.open_fds, final_.rss_kb, final_.hwm_kb, final_.open_fds, growth,
          final_self_.rss_kb, wall_s_, rate);
    }
    std::fflush(stdout);
    return lost == 0 && rss_ok ? 0 : 1;
  }

 private:
  double seconds_since_start() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

  ProcessSample take_locked() const {
    ProcessSample s = sample_process(server_);
    s.goals_ended = ended_;
    s.at_s = seconds_since_start();
    return s;
  }

  static std::string json_escaped(const std::string& text) {
    std::string out;
    for (char c : text) {
      if (c == '"' || c == '\\') out += '\\';
      if (static_cast<unsigned char>(c) >= 0x20) out += c;
    }
    return out;
  }

  const SoakOptions& options_;
  pid_t server_;
  pid_t self_;
  Clock::time_point start_;
  mutable std::mutex mutex_;
  int ended_ = 0;
  int succeeded_ = 0;
  /// Rejections of one kind of invalid goal: how many, and the reasons given.
  struct Rejections {
    int count = 0;
    std::set<std::string> reasons;
    std::string example;
  };
  std::map<std::string, Rejections> rejections_;  ///< By kind of invalid goal.
  int canceled_queued_ = 0;
  int canceled_running_ = 0;
  std::vector<std::string> lost_;
  std::vector<int> checkpoints_;
  ProcessSample baseline_;
  std::vector<ProcessSample> trajectory_;
  ProcessSample final_;
  ProcessSample final_self_;
  double wall_s_ = 0.0;
};

/// A succeeded goal's result holds everything: every generation, the best grasps (top-k, or
/// all force-closure grasps found if fewer), and the evaluations.
std::string incomplete_result(const graspga::client::ResultMessage& result,
                              const graspga::client::Goal& goal) {
  const auto& r = result.result();
  const auto generations = static_cast<std::size_t>(goal.search().generations()) + 1;
  if (r.generations().size() != generations)
    return std::to_string(r.generations().size()) + " generations of " +
           std::to_string(generations);
  const auto grasps = std::min<std::size_t>(static_cast<std::size_t>(goal.search().top_k()),
                                            r.unique_force_closure());
  if (r.grasps().size() != grasps)
    return std::to_string(r.grasps().size()) + " grasps, expected " + std::to_string(grasps);
  if (r.evaluations() <= 0) return "no evaluations";
  for (std::size_t i = 1; i < r.grasps().size(); ++i)
    if (r.grasps()[i].epsilon() > r.grasps()[i - 1].epsilon()) return "grasps not best first";
  return "";
}

/// Runs one goal to its end and says whether it ended as planned.
Outcome run_goal(Client& client, const PlannedGoal& planned, graspga::client::Goal goal) {
  constexpr auto kWait = 30s;  // a goal takes milliseconds; a wait this long is a loss
  Outcome outcome;
  const auto handle = client.submit(goal);
  const Acceptance acceptance = handle->wait_accepted(kWait);
  if (acceptance == Acceptance::kPending) {
    outcome.detail = "no answer to the goal";
    return outcome;
  }
  if (planned.plan == Plan::kInvalid) {
    if (acceptance != Acceptance::kRejected) {
      outcome.detail = "accepted, expected a rejection (" +
                       std::string(kInvalidKinds[planned.invalid].name) + ")";
      handle->cancel(10s);
      handle->wait_result(kWait);
      return outcome;
    }
    outcome.rejection_reason = handle->rejection_reason();
    const std::string part = kInvalidKinds[planned.invalid].reason_part;
    outcome.as_expected = outcome.rejection_reason.find(part) != std::string::npos;
    if (!outcome.as_expected)
      outcome.detail = "rejected with '" + outcome.rejection_reason + "', expected '" + part + "'";
    return outcome;
  }
  if (acceptance == Acceptance::kRejected) {
    outcome.detail = "rejected: " + handle->rejection_reason();
    return outcome;
  }
  if (planned.plan == Plan::kCancelRunning && !handle->next_feedback(kWait)) {
    outcome.detail = "no feedback";
    return outcome;
  }
  if (planned.plan != Plan::kSucceed) {
    const auto cancel = handle->cancel(30s);
    if (cancel.return_code != graspga::dds::kCancelErrorNone) {
      outcome.detail = "cancel answered " + std::to_string(cancel.return_code);
      handle->wait_result(kWait);
      return outcome;
    }
  }
  const auto result = handle->wait_result(kWait);
  if (!result) {
    outcome.detail = "no result";
    return outcome;
  }
  const std::int8_t expected = planned.plan == Plan::kSucceed ? graspga::dds::kStatusSucceeded
                                                              : graspga::dds::kStatusCanceled;
  if (result->status() != expected) {
    outcome.detail = "status " + std::to_string(result->status()) + ", expected " +
                     std::to_string(expected) + ": " + result->result().message();
    return outcome;
  }
  if (result->goal_id().uuid() != handle->id() ||
      result->client_id().uuid() != client.client_id()) {
    outcome.detail = "the result of another goal";
    return outcome;
  }
  if (planned.plan == Plan::kSucceed) {
    outcome.detail = incomplete_result(*result, goal);
    outcome.as_expected = outcome.detail.empty();
    return outcome;
  }
  outcome.canceled_before_start =
      result->result().message().find("before it started") != std::string::npos;
  outcome.as_expected = true;
  return outcome;
}

}  // namespace

int main(int argc, char** argv) {
  // SIGINT/SIGTERM (a ctest timeout, say) are taken by one thread, which kills the server child
  // before exiting: a soak that is stopped leaves no server behind on its domain.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  SoakOptions options;
  try {
    options = parse_options(argc, argv);
  } catch (const std::invalid_argument& error) {
    if (*error.what() != '\0') std::fprintf(stderr, "graspga-soak: %s\n", error.what());
    std::fputs(usage().c_str(), *error.what() != '\0' ? stderr : stdout);
    return *error.what() != '\0' ? 2 : 0;
  }
  try {
    std::vector<graspga::LoadedObject> objects;
    for (const char* name : kObjects) {
      graspga::Random rng(graspga::derive_seed(options.seed, graspga::kSamplingStream));
      objects.push_back(graspga::load_object(name, options.points, rng));
    }
    const std::vector<PlannedGoal> planned = plan_goals(options);

    std::vector<std::string> server_arguments{
        "--workers",     std::to_string(options.workers),
        "--max-queued",  std::to_string(std::max(16, 2 * options.clients)),
        "--max-results", std::to_string(options.max_results)};
    if (!options.profile.empty())
      server_arguments.insert(server_arguments.end(), {"--profile", options.profile});
    server_arguments.insert(server_arguments.end(), options.server_arguments.begin(),
                            options.server_arguments.end());
    graspga::testing::ServerProcess server(options.domain, server_arguments, options.server_binary);
    std::thread([&stop_signals, pid = server.pid()] {
      int received = 0;
      sigwait(&stop_signals, &received);
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      std::fprintf(stderr, "graspga-soak: stopped by signal %d\n", received);
      std::_Exit(128 + received);
    }).detach();

    std::vector<std::unique_ptr<Client>> clients;
    for (int k = 0; k < options.clients; ++k) {
      clients.push_back(std::make_unique<Client>(options.domain, graspga::dds::kDefaultActionName,
                                                 options.profile));
      if (!clients.back()->wait_for_server(20s))
        throw std::runtime_error("client " + std::to_string(k) + " found no server; its log:\n" +
                                 server.log());
    }

    Tally tally(options, server.pid(), ::getpid());
    std::atomic<int> next{0};
    std::vector<std::thread> threads;
    for (int k = 0; k < options.clients; ++k) {
      threads.emplace_back([&, k] {
        Client& client = *clients[static_cast<std::size_t>(k)];
        for (int i = next++; i < options.goals; i = next++) {
          const PlannedGoal& goal = planned[static_cast<std::size_t>(i)];
          Outcome outcome;
          try {
            outcome = run_goal(client, goal, make_soak_goal(goal, objects, options));
          } catch (const std::exception& error) {
            outcome.detail = error.what();
          }
          tally.record(goal, outcome);
        }
      });
    }
    for (auto& thread : threads) thread.join();
    tally.finish();
    const int status = tally.report();
    clients.clear();
    return status;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "graspga-soak: %s\n", error.what());
    return 1;
  }
}
