// graspga-service-bench: figures of the DDS service on loopback, against a real graspga-server
// process: submit-to-accepted time by object size, feedback latency, goals per second for small
// goals, the server's peak memory for a 10^6-point goal, and, for several servers on one domain,
// goals per second with 1, 2 and 3 servers and the failover time; with --security-only, a small
// goal's submit-to-result time with and without DDS-Security (a test PKI made by
// scripts/security/make-test-pki.sh in a scratch directory). Prints a table; asserts nothing.
//
//   build/bin/graspga-service-bench [--domain N] [--no-fleet | --fleet-only | --security-only |
//                                    --big-only]
//
// --big-only: the 10^6-point goal alone, on each transport profile (docs/performance.md,
// "Big objects").

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "graspga_client.h"
#include "io/object_source.h"
#include "observer.h"
#include "server_process.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using graspga::client::Client;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Stats {
  double median = 0, p95 = 0, max = 0;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Stats s;
  s.median = v[v.size() / 2];
  s.p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(v.size())))];
  s.max = v.back();
  return s;
}

// A /proc/PID/status figure in kB ("VmHWM:" the peak resident set, "VmRSS:" the current one).
long status_kb(pid_t pid, const std::string& field) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  long value = 0;
  while (status >> key) {
    if (key == field) {
      status >> value;
      return value;
    }
  }
  return -1;
}

long peak_rss_kb(pid_t pid) { return status_kb(pid, "VmHWM:"); }

graspga::client::Goal goal_for(const graspga::LoadedObject& o, int population, int generations,
                               int feedback_every = 1) {
  graspga::PlanParameters parameters;
  parameters.search.population = population;
  parameters.search.generations = generations;
  parameters.feedback_every = feedback_every;
  parameters.top_k = 10;
  return graspga::dds::make_goal(o.name, o.source, o.points.positions, o.points.normals,
                                 parameters);
}

graspga::LoadedObject ellipsoid(Eigen::Index points) {
  graspga::Random rng(1);
  return graspga::load_object("ellipsoid42", points, rng);
}

void submit_to_accepted(int domain, Eigen::Index points, const std::string& profile, int repeats) {
  std::vector<std::string> args{"--workers", "1"};
  if (!profile.empty()) args.insert(args.end(), {"--profile", profile});
  graspga::testing::ServerProcess server(domain, args, GRASPGA_SERVER_BIN);
  Client client(domain, "graspga/plan_grasps", profile);
  if (!client.wait_for_server(10s)) throw std::runtime_error("no server");
  const long idle_kb = status_kb(server.pid(), "VmRSS:");
  const auto object = ellipsoid(points);
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    if (i == 0) {  // warm-up: the first sample of a connection pays for its setup
      client.submit(goal_for(object, 2, 1))->wait_result(60s);
    }
    auto goal = goal_for(object, 2, 1);
    const auto start = Clock::now();
    const auto handle = client.submit(std::move(goal));
    if (handle->wait_accepted(60s) != graspga::client::Acceptance::kAccepted) {
      throw std::runtime_error("goal not accepted");
    }
    times.push_back(ms_since(start));
    handle->wait_result(60s);
  }
  const Stats s = stats(times);
  const long rss = peak_rss_kb(server.pid());
  // What the goal's object costs on the wire: positions and normals, 6 doubles a point (the
  // sample's CDR has a few hundred bytes more: ids, names, parameters).
  const double payload_mb = 48.0 * static_cast<double>(points) / 1e6;
  const double above_idle_mb = static_cast<double>(rss - idle_kb) / 1024.0;
  std::printf(
      "| submit-to-accepted, %8lld points, %-14s | %8.2f ms | %8.2f ms | %8.2f ms | server peak "
      "RSS %6.0f MB, %6.0f MB above idle: %.1f x the %.1f MB payload |\n",
      static_cast<long long>(points),
      profile.empty() ? "default" : profile.substr(profile.rfind('/') + 1).c_str(), s.median, s.p95,
      s.max, static_cast<double>(rss) / 1024.0, above_idle_mb, above_idle_mb / payload_mb,
      payload_mb);
}

/// The first goal of a new client: from the moment wait_for_server() returns to the acceptance,
/// for `clients` clients, each a new participant, against one server that is already serving.
/// The server makes a client's own writers when it finds the client's participant, so this is
/// the same as for a later goal (docs/dds-contract.md, "Semantics").
void first_goal(int domain, int clients) {
  graspga::testing::ServerProcess server(domain, {"--workers", "1"}, GRASPGA_SERVER_BIN);
  const auto object = ellipsoid(1200);
  std::vector<double> found_to_accepted, created_to_accepted;
  for (int i = 0; i < clients; ++i) {
    const auto created = Clock::now();
    Client client(domain);
    if (!client.wait_for_server(10s)) throw std::runtime_error("no server");
    const auto start = Clock::now();
    const auto handle = client.submit(goal_for(object, 2, 1));
    if (handle->wait_accepted(60s) != graspga::client::Acceptance::kAccepted) {
      throw std::runtime_error("goal not accepted");
    }
    found_to_accepted.push_back(ms_since(start));
    created_to_accepted.push_back(ms_since(created));
    handle->wait_result(60s);
  }
  for (const auto& [what, times] : {std::make_pair("server found", found_to_accepted),
                                    std::make_pair("client made", created_to_accepted)}) {
    const Stats s = stats(times);
    std::printf(
        "| first goal of a new client, 1200 points, %s to accepted (%d clients) | %8.2f ms | "
        "%8.2f ms | %8.2f ms | |\n",
        what, clients, s.median, s.p95, s.max);
  }
}

/// Submit-to-result time of a small goal (1200 points, 4 x 10), with the identities in
/// `pki` (make-test-pki.sh's server and client) or, if empty, unsecured; default transports.
void submit_to_result(int domain, const std::string& pki, int repeats) {
  std::vector<std::string> args{"--workers", "1"};
  if (!pki.empty()) args.insert(args.end(), {"--security", pki + "/server"});
  graspga::testing::ServerProcess server(domain, args, GRASPGA_SERVER_BIN);
  {  // once the server is up: a new client's time to match it (authentication included)
    Client probe(domain, "graspga/plan_grasps", "", pki.empty() ? "" : pki + "/client");
    if (!probe.wait_for_server(20s)) throw std::runtime_error("no server");
  }
  const auto created = Clock::now();
  Client client(domain, "graspga/plan_grasps", "", pki.empty() ? "" : pki + "/client");
  if (!client.wait_for_server(20s)) throw std::runtime_error("no server");
  const double matched_ms = ms_since(created);
  const auto object = ellipsoid(1200);
  client.submit(goal_for(object, 4, 10))->wait_result(60s);  // warm-up: the first match
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    auto goal = goal_for(object, 4, 10);
    const auto start = Clock::now();
    const auto handle = client.submit(std::move(goal));
    if (!handle->wait_result(60s)) throw std::runtime_error("no result");
    times.push_back(ms_since(start));
  }
  const Stats s = stats(times);
  const char* mode = pki.empty() ? "unsecured" : "DDS-Security";
  std::printf(
      "| submit-to-result, 1200 points, 4 x 10, %-12s | %8.2f ms | %8.2f ms | %8.2f ms | |\n", mode,
      s.median, s.p95, s.max);
  std::printf("| new client to server matched, %-12s | %8.1f ms | | | |\n", mode, matched_ms);
}

void feedback_latency(int domain) {
  graspga::testing::ServerProcess server(domain, {}, GRASPGA_SERVER_BIN);
  Client client(domain);
  if (!client.wait_for_server(10s)) throw std::runtime_error("no server");
  const auto handle = client.submit(goal_for(ellipsoid(200), 4, 400));
  std::vector<double> latency;
  while (true) {
    if (auto f = handle->next_feedback(50ms)) {
      const auto now = std::chrono::system_clock::now().time_since_epoch();
      const double sent = f->stamp().sec() * 1e3 + f->stamp().nanosec() * 1e-6;
      latency.push_back(std::chrono::duration<double, std::milli>(now).count() - sent);
    } else if (handle->wait_result(0ms)) {
      break;
    }
  }
  const Stats s = stats(latency);
  std::printf(
      "| feedback latency (%zu generations)                    | %8.3f ms | %8.3f ms | %8.3f ms | "
      "|\n",
      latency.size(), s.median, s.p95, s.max);
}

void goals_per_second(int domain) {
  graspga::testing::ServerProcess server(domain, {"--max-queued", "1000"}, GRASPGA_SERVER_BIN);
  Client client(domain);
  if (!client.wait_for_server(10s)) throw std::runtime_error("no server");
  const auto object = ellipsoid(100);
  const int count = 200;
  std::vector<std::shared_ptr<graspga::client::GoalHandle>> handles;
  const auto start = Clock::now();
  for (int i = 0; i < count; ++i) handles.push_back(client.submit(goal_for(object, 4, 1)));
  for (auto& h : handles) h->wait_result(60s);
  const double seconds = ms_since(start) / 1000.0;
  std::printf("| small goals (100 points, 4 x 1), %d in a burst        | %8.1f goals/s | | | |\n",
              count, count / seconds);
}

/// Goals per second for CPU-bound goals (400 points, 100 x 2000: about 0.5 s each) on `servers`
/// servers of one worker each, one client naming the server with the most free capacity,
/// feedback every 100 generations.
double fleet_goals_per_second(int domain, int servers) {
  std::vector<std::unique_ptr<graspga::testing::ServerProcess>> fleet;
  for (int i = 0; i < servers; ++i) {
    fleet.push_back(std::make_unique<graspga::testing::ServerProcess>(
        domain, std::vector<std::string>{"--workers", "1", "--max-queued", "1000"},
        GRASPGA_SERVER_BIN));
  }
  Client client(domain);
  const auto deadline = Clock::now() + 20s;
  while (client.servers().size() < static_cast<std::size_t>(servers) && Clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  if (!client.wait_for_server(10s)) throw std::runtime_error("no server");
  graspga::Random rng(3);
  const auto object = graspga::load_object("torus", 400, rng);
  const int count = 6 * servers;
  std::vector<std::shared_ptr<graspga::client::GoalHandle>> handles;
  const auto start = Clock::now();
  for (int i = 0; i < count; ++i) {
    // Feedback every 100 generations: the figure is the search's, not the feedback stream's.
    handles.push_back(client.submit(goal_for(object, 100, 2000, 100)));
    handles.back()->wait_accepted(10s);  // so the next goal counts this one's server as busier
  }
  std::map<graspga::dds::Uuid, int> per_server;
  for (auto& h : handles) {
    h->wait_result(300s);
    ++per_server[h->server_id()];
  }
  const double rate = count / (ms_since(start) / 1000.0);
  std::string spread;
  for (const auto& [id, n] : per_server) spread += (spread.empty() ? "" : "/") + std::to_string(n);
  std::printf(
      "| CPU-bound goals (400 points, 100 x 2000), %d servers x 1 worker, %2d goals, spread %s | "
      "%8.2f goals/s | | | |\n",
      servers, count, spread.c_str(), rate);
  return rate;
}

/// Kill to running again: a server running a goal is SIGKILLed; the time until the goal's first
/// feedback from the server it moved to. Median and p95 over `repeats` kills.
void failover_time(int domain, int repeats) {
  std::vector<std::unique_ptr<graspga::testing::ServerProcess>> fleet;
  auto start_server = [&] {
    fleet.push_back(std::make_unique<graspga::testing::ServerProcess>(
        domain, std::vector<std::string>{"--workers", "1"}, GRASPGA_SERVER_BIN));
  };
  start_server();
  start_server();
  Client client(domain);
  graspga::Random rng(4);
  const auto object = graspga::load_object("torus", 400, rng);
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const auto deadline = Clock::now() + 20s;
    while (client.servers().size() < 2 && Clock::now() < deadline)
      std::this_thread::sleep_for(10ms);
    const auto handle = client.submit(goal_for(object, 100, 100000));
    if (handle->wait_accepted(10s) != graspga::client::Acceptance::kAccepted)
      throw std::runtime_error("goal not accepted");
    if (!handle->next_feedback(10s)) throw std::runtime_error("no feedback");
    const auto server = handle->server_id();
    for (auto& process : fleet) {
      if (process && process->log().find("as server " + graspga::dds::to_string(server)) !=
                         std::string::npos) {
        process->signal(SIGKILL);
        process->wait(5s);
        process.reset();
      }
    }
    const auto killed = Clock::now();
    while (handle->next_feedback(0ms)) {
    }
    while (handle->failovers().empty() && ms_since(killed) < 30000) handle->next_feedback(10ms);
    while (!handle->next_feedback(100ms) && ms_since(killed) < 30000) {
    }
    times.push_back(ms_since(killed));
    handle->cancel(5s);
    handle->wait_result(10s);
    start_server();
  }
  const Stats s = stats(times);
  std::printf(
      "| failover: SIGKILL to the goal running again (%d kills)  | %8.0f ms | %8.0f ms | %8.0f ms "
      "| DDS lease 3 s |\n",
      repeats, s.median, s.p95, s.max);
}

}  // namespace
void isolated(const std::function<void()>& measure);
namespace {

/// Bytes received on the loopback interface so far (every interface's traffic on this host).
long long loopback_rx_bytes() {
  std::ifstream dev("/proc/net/dev");
  std::string line;
  while (std::getline(dev, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    name.erase(0, name.find_first_not_of(' '));
    if (name == "lo") return std::stoll(line.substr(colon + 1));
  }
  return -1;
}

/// Start-up cost of a new client while `others` other clients' results are stored: loopback
/// bytes (UDPv4 only, so that every byte crosses the interface) from creating the participant
/// until 2 s after it sees the server, for a graspga Client (filtered to its own goals) and for
/// an Observer (everything, as a client without the filter gets). An upper bound: it also
/// counts what the new participant sends.
void startup_bytes(int domain, int others) {
  const std::string udp = GRASPGA_PROFILES_DIR "/udp_only.xml";
  graspga::testing::ServerProcess server(domain, {"--profile", udp, "--max-queued", "1000"},
                                         GRASPGA_SERVER_BIN);
  graspga::Random rng(5);
  const auto object = graspga::load_object("ellipsoid42", 2000, rng);
  const Eigen::Matrix3Xd no_normals(3, 0);
  const std::string stored_file = "/tmp/graspga_bench_stored_" + std::to_string(::getpid());
  isolated([&] {
    std::size_t stored = 0;
    for (int i = 0; i < others; ++i) {  // each result carries 2000 estimated normals: 48 kB
      Client other(domain, "graspga/plan_grasps", udp);
      if (!other.wait_for_server(10s)) throw std::runtime_error("no server");
      graspga::PlanParameters parameters;
      parameters.search.population = 4;
      parameters.search.generations = 1;
      const auto handle = other.submit(graspga::dds::make_goal(
          object.name, object.source, object.points.positions, no_normals, parameters));
      const auto result = handle->wait_result(60s);
      if (!result) throw std::runtime_error("no result");
      stored += graspga_interfaces::action::dds_::PlanGrasps_ResultMessage_::getCdrSerializedSize(
          *result);
    }
    std::ofstream(stored_file) << stored;
  });
  std::size_t stored = 0;
  std::ifstream(stored_file) >> stored;
  std::remove(stored_file.c_str());
  if (stored == 0) throw std::runtime_error("the other clients' results were not stored");
  auto measure = [&](const char* who, auto make) {
    isolated([&] {
      const long long before = loopback_rx_bytes();
      auto participant = make();
      const auto deadline = Clock::now() + 10s;
      while (!participant->server_available() && Clock::now() < deadline)
        std::this_thread::sleep_for(10ms);
      std::this_thread::sleep_for(2s);
      const long long bytes = loopback_rx_bytes() - before;
      std::printf(
          "| start-up bytes of a new %-8s, %d other clients' results stored (%.1f MB) | %.3f MB "
          "| %.2f %% of them | | |\n",
          who, others, stored / 1e6, bytes / 1e6, 100.0 * static_cast<double>(bytes) / stored);
    });
  };
  measure("client", [&] { return std::make_unique<Client>(domain, "graspga/plan_grasps", udp); });
  measure("observer", [&] {
    return std::make_unique<graspga::client::Observer>(domain, "graspga/plan_grasps", udp);
  });
}

}  // namespace

/// Runs one measurement in a child process: each gets a fresh DDS factory (profiles loaded into
/// one process cannot be unloaded), and the parent never starts DDS threads before forking.
void isolated(const std::function<void()>& measure) {
  std::fflush(stdout);
  const pid_t child = fork();
  if (child == 0) {
    try {
      measure();
    } catch (const std::exception& error) {
      std::fprintf(stderr, "graspga-service-bench: %s\n", error.what());
      std::_Exit(1);
    }
    std::fflush(stdout);
    std::_Exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
}

int main(int argc, char** argv) {
  int domain = 150;
  bool fleet = true;
  bool single = true;
  bool security = false;
  bool big = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--domain" && i + 1 < argc) {
      domain = std::atoi(argv[++i]);
    } else if (arg == "--no-fleet") {
      fleet = false;
    } else if (arg == "--fleet-only") {
      single = false;
    } else if (arg == "--security-only") {
      single = fleet = false;
      security = true;
    } else if (arg == "--big-only") {
      single = fleet = false;
      big = true;
    } else {
      std::fprintf(stderr,
                   "usage: graspga-service-bench [--domain N] [--no-fleet | --fleet-only | "
                   "--security-only | --big-only]\n");
      return 2;
    }
  }
  const std::string large = GRASPGA_PROFILES_DIR "/large_samples.xml";
  const std::string udp = GRASPGA_PROFILES_DIR "/udp_only.xml";
  std::printf("| measure | median | p95 | max | |\n|---|---|---|---|---|\n");
  if (single) {
    isolated([&] { submit_to_accepted(domain, 1200, "", 20); });
    isolated([&] { first_goal(domain + 12, 20); });
    isolated([&] { submit_to_accepted(domain + 1, 100000, "", 10); });
    isolated([&] { submit_to_accepted(domain + 2, 100000, large, 10); });
    isolated([&] { submit_to_accepted(domain + 3, 100000, udp, 10); });
    isolated([&] { submit_to_accepted(domain + 4, 1000000, large, 3); });
    isolated([&] { feedback_latency(domain + 5); });
    isolated([&] { goals_per_second(domain + 6); });
  }
  if (fleet) {
    isolated([&] {
      const double one = fleet_goals_per_second(domain + 7, 1);
      const double two = fleet_goals_per_second(domain + 8, 2);
      const double three = fleet_goals_per_second(domain + 9, 3);
      std::printf(
          "| fleet speed-up over 1 server: 2 servers %.2fx, 3 servers %.2fx (%u cores) | | | | |\n",
          two / one, three / one, std::thread::hardware_concurrency());
    });
    isolated([&] { failover_time(domain + 10, 8); });
    startup_bytes(domain + 11, 100);  // forks its own measurements
  }
  if (big) {
    isolated([&] { submit_to_accepted(domain, 1000000, large, 3); });
    isolated([&] { submit_to_accepted(domain + 1, 1000000, udp, 3); });
    isolated([&] { submit_to_accepted(domain + 2, 1000000, "", 3); });
  }
  if (security) {
    const std::string pki = "/tmp/graspga_bench_pki_" + std::to_string(::getpid());
    if (std::system((std::string(GRASPGA_SOURCE_DIR) + "/scripts/security/make-test-pki.sh " + pki +
                     " > /dev/null")
                        .c_str()) != 0) {
      std::fprintf(stderr, "graspga-service-bench: make-test-pki.sh failed\n");
      return 1;
    }
    isolated([&] { submit_to_result(domain, "", 50); });
    isolated([&] { submit_to_result(domain + 1, pki, 50); });
    std::system(("rm -rf " + pki).c_str());
  }
  return 0;
}
