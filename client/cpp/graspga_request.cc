// graspga-request: submits one planning goal to a running graspga-server over DDS, prints its
// progress and best grasps, and writes the graspga.run/1 record. Takes graspga-offline's
// options plus the DDS ones.

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fastdds/dds/log/Log.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "app/offline_options.h"
#include "dds/action_topics.h"
#include "graspga_client.h"
#include "io/object_source.h"
#include "io/run_json.h"

namespace {

using namespace std::chrono_literals;
using graspga::client::Acceptance;

struct RequestOptions {
  int domain = 0;
  std::string action_name = graspga::dds::kDefaultActionName;
  std::string profile;
  double server_timeout_s = 10.0;
  int feedback_every = 1;
  double time_limit_s = 0.0;
  bool send_normals = true;
  graspga::OfflineOptions offline;
};

const char* const kUsage = R"(Usage: graspga-request [graspga-offline options] [DDS options]

Submits a goal to graspga-server (DDS action graspga/plan_grasps), prints one line per generation
of feedback and the best grasps, and writes the graspga.run/1 record with --json.
Ctrl-C cancels the goal and waits for its canceled result.

DDS options
  --domain N            DDS domain id (default: ROS_DOMAIN_ID, else 0)
  --action-name NAME    action name (default graspga/plan_grasps)
  --profile FILE        Fast DDS XML profile for transports
  --server-timeout S    seconds to wait for a server (default 10)
  --feedback-every N    feedback every N generations (default 1)
  --time-limit S        the server stops the search after S seconds (default: none)
  --no-normals          send positions only: the server estimates normals

Exit status: 0 succeeded, 1 bad input or failure, 2 bad command line, 3 no server,
4 goal rejected, 5 canceled, 6 aborted.

)";

std::atomic<bool> interrupted{false};
void on_sigint(int) { interrupted = true; }

RequestOptions parse(const std::vector<std::string>& args) {
  RequestOptions o;
  o.domain = graspga::dds::default_domain_id();
  std::vector<std::string> rest;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& name = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw graspga::UsageError(name + ": missing value");
      return args[++i];
    };
    auto number = [&](const std::string& text) {
      char* end = nullptr;
      const double parsed = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !(parsed >= 0.0)) {
        throw graspga::UsageError(name + ": expected a non-negative number, got '" + text + "'");
      }
      return parsed;
    };
    if (name == "--domain") {
      try {
        o.domain = graspga::dds::parse_domain_id(value());
      } catch (const std::invalid_argument& e) {
        if (dynamic_cast<const graspga::UsageError*>(&e)) throw;
        throw graspga::UsageError("--domain: " + std::string(e.what()));
      }
    } else if (name == "--action-name") {
      o.action_name = value();
    } else if (name == "--profile") {
      o.profile = value();
    } else if (name == "--server-timeout") {
      o.server_timeout_s = number(value());
    } else if (name == "--feedback-every") {
      const double n = number(value());
      if (n < 1 || n != static_cast<int>(n))
        throw graspga::UsageError("--feedback-every: expected an integer >= 1");
      o.feedback_every = static_cast<int>(n);
    } else if (name == "--time-limit") {
      o.time_limit_s = number(value());
    } else if (name == "--no-normals") {
      o.send_normals = false;
    } else {
      rest.push_back(name);
    }
  }
  o.offline = graspga::parse_offline_options(rest);
  return o;
}

std::string grasp_text(const std::array<std::int32_t, 4>& g) {
  char text[64];
  std::snprintf(text, sizeof text, "[%d %d %d %d]", g[0], g[1], g[2], g[3]);
  return text;
}

int run(const RequestOptions& options) {
  const graspga::OfflineOptions& offline = options.offline;
  graspga::Random sampling(graspga::derive_seed(offline.search.seed, graspga::kSamplingStream));
  const graspga::LoadedObject object =
      graspga::load_object(offline.object, offline.points, sampling);
  std::fprintf(stderr, "object %s (%s): %lld points, normals from %s\n", object.name.c_str(),
               object.source.c_str(), static_cast<long long>(object.points.size()),
               options.send_normals ? object.normals_origin.c_str() : "the server (not sent)");

  graspga::client::Client client(options.domain, options.action_name, options.profile);
  const auto timeout =
      std::chrono::milliseconds(static_cast<long>(options.server_timeout_s * 1000));
  if (!client.wait_for_server(timeout)) {
    std::fprintf(stderr,
                 "graspga-request: no graspga server for action '%s' on domain %d within %.1f s "
                 "(is graspga-server running with the same --domain and --action-name?)\n",
                 options.action_name.c_str(), options.domain, options.server_timeout_s);
    return 3;
  }
  const Eigen::Matrix3Xd no_normals(3, 0);
  auto goal = graspga::dds::make_goal(object.name, object.source, object.points.positions,
                                      options.send_normals ? object.points.normals : no_normals,
                                      offline.contact_model, offline.search, offline.top_k,
                                      options.feedback_every, options.time_limit_s);
  const auto handle = client.submit(goal);
  std::fprintf(stderr, "goal %s submitted\n", graspga::dds::to_string(handle->id()).c_str());
  const Acceptance acceptance = handle->wait_accepted(timeout);
  if (acceptance == Acceptance::kRejected) {
    std::fprintf(stderr, "graspga-request: goal rejected: %s\n",
                 handle->rejection_reason().c_str());
    return 4;
  }
  if (acceptance == Acceptance::kPending) {
    std::fprintf(stderr, "graspga-request: the server did not answer the goal within %.1f s\n",
                 options.server_timeout_s);
    return 3;
  }

  std::signal(SIGINT, on_sigint);
  auto print_feedback = [&] {
    while (auto feedback = handle->next_feedback(0ms)) {
      if (offline.quiet) continue;
      std::fprintf(stderr, "gen %4d/%d  evals %7lld  best eps %.6e  mean %.3e  unique %6u  %s\n",
                   feedback->generation(), offline.search.generations,
                   static_cast<long long>(feedback->evaluations()), feedback->best_epsilon(),
                   feedback->mean_fitness(), feedback->unique_force_closure(),
                   grasp_text(feedback->best_grasp().indices()).c_str());
    }
  };
  bool cancel_sent = false;
  std::optional<graspga::client::ResultMessage> result;
  while (!result) {
    if (interrupted && !cancel_sent) {
      std::fprintf(stderr, "interrupted: canceling the goal\n");
      handle->cancel(5s);
      cancel_sent = true;
    }
    print_feedback();
    result = handle->wait_result(100ms);
  }
  print_feedback();

  const auto& r = result->result();
  FILE* summary = offline.json_path == "-" ? stderr : stdout;
  std::fprintf(summary, "%s\n", r.message().c_str());
  if (!r.grasps().empty()) std::fprintf(summary, "rank  epsilon        contacts\n");
  for (std::size_t i = 0; i < r.grasps().size(); ++i) {
    std::fprintf(summary, "%4zu  %.6e  %s\n", i + 1, r.grasps()[i].epsilon(),
                 grasp_text(r.grasps()[i].indices()).c_str());
  }
  if (!offline.json_path.empty()) {
    graspga::RunRecord record = graspga::dds::run_record_from_result(
        goal, r, result->status() == graspga::dds::kStatusCanceled);
    graspga::write_run_json(record, offline.json_path);
  }
  switch (result->status()) {
    case graspga::dds::kStatusSucceeded:
      return 0;
    case graspga::dds::kStatusCanceled:
      return 5;
    default:
      return 6;
  }
}

}  // namespace

int main(int argc, char** argv) {
  RequestOptions options;
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    for (const auto& a : args) {
      if (a == "--help" || a == "-h") {
        std::cout << kUsage << graspga::offline_usage();
        return 0;
      }
    }
    options = parse(args);
  } catch (const std::invalid_argument& error) {
    std::cerr << "graspga-request: " << error.what() << "\n";
    return 2;
  }
  try {
    return run(options);
  } catch (const graspga::client::ServerLost& error) {
    std::cerr << "graspga-request: " << error.what() << "\n";
    return 3;
  } catch (const std::exception& error) {
    eprosima::fastdds::dds::Log::Flush();
    std::cerr << "graspga-request: " << error.what() << "\n";
    return 1;
  }
}
