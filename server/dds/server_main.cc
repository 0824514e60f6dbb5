// graspga-server: serves the graspga/plan_grasps action on DDS until SIGINT or SIGTERM.

#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "dds/action_topics.h"
#include "dds/grasp_server.h"

namespace {

const char* const kUsage = R"(Usage: graspga-server [options]

Serves grasp planning as the DDS action graspga/plan_grasps (ROS 2 naming) until SIGINT/SIGTERM,
which stop accepting goals, cancel the running ones, publish their results and exit 0.

  --domain N          DDS domain id (default: ROS_DOMAIN_ID, else 0)
  --action-name NAME  action name (default graspga/plan_grasps)
  --profile FILE      Fast DDS XML profile for transports (see server/dds/profiles/)
  --workers N         goals run concurrently (default: the number of cores)
  --max-queued N      accepted goals that may wait for a worker (default 16)
  --max-points N      largest object accepted (default 2000000)
  --result-expiry S   seconds a result stays readable after completion (default 600)
  --evaluator KIND    fast (default) or qhull (the reference evaluator, for checks)
  --health-file FILE  rewritten every 200 ms while serving (for container health checks)
  --help              this text
)";

struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

long parse_long(const std::string& name, const std::string& value, long lo, long hi) {
  char* end = nullptr;
  const long parsed = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0')
    throw UsageError(name + ": expected an integer, got '" + value + "'");
  if (parsed < lo || parsed > hi) {
    throw UsageError(name + ": " + value + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return parsed;
}

graspga::dds::ServerOptions parse(const std::vector<std::string>& args, bool& help) {
  graspga::dds::ServerOptions o;
  o.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.domain = graspga::dds::default_domain_id();
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& name = args[i];
    if (name == "--help" || name == "-h") {
      help = true;
      continue;
    }
    if (i + 1 >= args.size()) {
      if (name.rfind("--", 0) == 0) throw UsageError(name + ": missing value");
      throw UsageError("unknown argument '" + name + "' (see --help)");
    }
    const std::string value = args[++i];
    if (name == "--domain") {
      try {
        o.domain = graspga::dds::parse_domain_id(value);
      } catch (const std::invalid_argument& e) {
        throw UsageError("--domain: " + std::string(e.what()));
      }
    } else if (name == "--action-name") {
      o.action_name = value;
    } else if (name == "--profile") {
      o.profile_file = value;
    } else if (name == "--workers") {
      o.workers = static_cast<int>(parse_long(name, value, 1, 1024));
    } else if (name == "--max-queued") {
      o.max_queued = static_cast<std::size_t>(parse_long(name, value, 0, 1000000));
    } else if (name == "--max-points") {
      o.limits.max_points = static_cast<std::size_t>(parse_long(name, value, 4, 100000000));
    } else if (name == "--evaluator") {
      try {
        o.evaluator = graspga::parse_evaluator_kind(value);
      } catch (const std::invalid_argument& e) {
        throw UsageError("--evaluator: " + std::string(e.what()));
      }
    } else if (name == "--health-file") {
      o.health_file = value;
    } else if (name == "--result-expiry") {
      o.result_expiry_s = static_cast<double>(parse_long(name, value, 0, 86400 * 365));
    } else {
      throw UsageError("unknown argument '" + name + "' (see --help)");
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  bool help = false;
  graspga::dds::ServerOptions options;
  try {
    options = parse(std::vector<std::string>(argv + 1, argv + argc), help);
  } catch (const std::invalid_argument& error) {
    std::cerr << "graspga-server: " << error.what() << "\n";
    return 2;
  }
  if (help) {
    std::cout << kUsage;
    return 0;
  }
  options.log = [](const std::string& line) {
    const auto now = std::chrono::system_clock::now();
    const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
    const auto millis =
        std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() %
        1000;
    std::tm utc{};
    gmtime_r(&seconds, &utc);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &utc);
    std::fprintf(stderr, "%s.%03lldZ graspga-server: %s\n", stamp, static_cast<long long>(millis),
                 line.c_str());
    std::fflush(stderr);
  };

  // Signals are taken by one thread with sigwait, never by a handler interrupting DDS code.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  try {
    graspga::dds::GraspServer server(options);
    std::thread waiter([&] {
      int received = 0;
      sigwait(&signals, &received);
      options.log(std::string("received ") + (received == SIGINT ? "SIGINT" : "SIGTERM"));
      server.stop();
    });
    server.run();
    // run() also returns if stop() came from elsewhere: wake the waiter so it can be joined.
    pthread_kill(waiter.native_handle(), SIGTERM);
    waiter.join();
  } catch (const std::exception& error) {
    std::cerr << "graspga-server: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
