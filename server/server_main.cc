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

#include "server/grasp_server.h"
#include "server/server_options.h"

int main(int argc, char** argv) {
  bool help = false;
  graspga::dds::ServerOptions options;
  try {
    options =
        graspga::dds::parse_server_options(std::vector<std::string>(argv + 1, argv + argc), help);
  } catch (const graspga::UsageError& error) {
    std::cerr << "graspga-server: " << error.what() << "\n";
    return 2;
  }
  if (help) {
    std::cout << graspga::dds::server_usage();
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
