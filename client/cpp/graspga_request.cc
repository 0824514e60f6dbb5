// graspga-request: submits one planning goal to a running graspga-server over DDS, prints its
// progress and best grasps, and writes the graspga.run/1 record. Takes the request fields of
// the table (core/request/plan_parameters.h) plus its own object and DDS options.

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fastdds/dds/log/Log.hpp>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "cli/grasp_table.h"
#include "graspga_client.h"
#include "io/object_source.h"
#include "io/run_json.h"
#include "protocol/action_topics.h"
#include "protocol/status.h"

namespace {

using namespace std::chrono_literals;
using graspga::client::Acceptance;

struct RequestOptions {
  int domain = 0;
  std::string action_name = graspga::dds::kDefaultActionName;
  std::string profile;
  std::string security_dir;
  double server_timeout_s = 10.0;
  std::optional<double> result_timeout_s;  ///< None: the goal's default; 0: no limit.
  bool send_normals = true;
  std::string object = "duck";
  graspga::PlanParameters parameters;  ///< Every request field planning on a server takes.
  std::string json_path;
  bool quiet = false;
  bool help = false;
};

std::atomic<bool> interrupted{false};
void on_sigint(int) { interrupted = true; }

graspga::CommandLine request_command_line(RequestOptions* o) {
  graspga::CommandLine line(graspga::kUseService);
  line.option("--object", "NAME|PATH",
              "duck, ellipsoid42, torus, a mesh file or a point file (default duck)",
              [o](const std::string& v) { o->object = v; })
      .flag("--no-normals", "", "send positions only: the server estimates normals",
            [o] { o->send_normals = false; })
      .option("--json", "FILE", "write the graspga.run/1 record (\"-\": standard output)",
              [o](const std::string& v) { o->json_path = v; })
      .option("--domain", "N", "DDS domain id (default: ROS_DOMAIN_ID, else 0)",
              [o](const std::string& v) { o->domain = graspga::dds::parse_domain_id(v); })
      .option("--action-name", "NAME",
              std::string("action name (default ") + graspga::dds::kDefaultActionName + ")",
              [o](const std::string& v) {
                graspga::dds::action_topics(v);  // rejects a name ROS 2 would not take
                o->action_name = v;
              })
      .option("--profile", "FILE", "Fast DDS XML profile for transports",
              [o](const std::string& v) { o->profile = v; })
      .option("--security", "DIR",
              "DDS-Security: this identity's certificates, governance and permissions "
              "(docs/security.md)",
              [o](const std::string& v) { o->security_dir = v; })
      .option("--server-timeout", "S",
              "seconds to wait for a server, at the start and when every server is lost "
              "(default 10)",
              [o](const std::string& v) {
                o->server_timeout_s = graspga::parse_real_in("--server-timeout", v, 0.0, 86400.0);
              })
      .option("--result-timeout", "S",
              "seconds to wait for the result in all, then cancel the goal and exit 7 (default: "
              "the goal's time limit + 60, or 3600 without one; 0: no limit)",
              [o](const std::string& v) {
                o->result_timeout_s =
                    graspga::parse_real_in("--result-timeout", v, 0.0, 31.0 * 86400.0);
              })
      .flag("--quiet", "-q", "no per-generation progress", [o] { o->quiet = true; })
      .flag("--help", "-h", "this text", [o] { o->help = true; });
  return line;
}

RequestOptions parse(const std::vector<std::string>& args) {
  RequestOptions o;
  o.domain = graspga::dds::default_domain_id();
  request_command_line(&o).parse(args, o.parameters);
  return o;
}

std::string usage() {
  const graspga::CommandLine line = request_command_line(nullptr);
  return "Usage: graspga-request [options]\n\n"
         "Submits a goal to graspga-server (DDS action graspga/plan_grasps), prints one line per "
         "generation\nof feedback and the best grasps, and writes the graspga.run/1 record with "
         "--json.\nCtrl-C cancels the goal and waits for its canceled result.\n\n"
         "Exit status: 0 succeeded, 1 bad input or failure, 2 bad command line, 3 no server,\n"
         "4 goal rejected, 5 canceled, 6 aborted, 7 no result within --result-timeout.\n\n"
         "Options\n" +
         line.own_options_help() + "Request fields (docs/run-schema.md)\n" +
         line.request_fields_help();
}

int run(const RequestOptions& options) {
  const graspga::PlanParameters& parameters = options.parameters;
  graspga::Random sampling(graspga::derive_seed(parameters.search.seed, graspga::kSamplingStream));
  graspga::LoadedObject object = graspga::load_object(options.object, parameters.points, sampling);
  const double scale =
      graspga::size_factor(object.points.positions, parameters.scale, parameters.fit_size);
  if (scale != 1.0) {
    object.points.positions *= scale;
    std::fprintf(stderr, "object scaled by %.6g\n", scale);
  }
  std::fprintf(stderr, "object %s (%s): %lld points, normals from %s\n", object.name.c_str(),
               object.source.c_str(), static_cast<long long>(object.points.size()),
               options.send_normals ? object.normals_origin.c_str() : "the server (not sent)");
  for (const std::string& warning : object.warnings)
    std::fprintf(stderr, "warning: %s\n", warning.c_str());

  graspga::client::Client client(options.domain, options.action_name, options.profile,
                                 options.security_dir);
  const auto timeout =
      std::chrono::milliseconds(static_cast<long>(options.server_timeout_s * 1000));
  client.set_server_grace(timeout);  // a lost server (or another) may come back within it
  const auto looking = std::chrono::steady_clock::now();
  if (!client.wait_for_server(timeout)) {
    std::fprintf(stderr,
                 "graspga-request: no graspga server for action '%s' on domain %d within %.1f s "
                 "(is graspga-server running with the same --domain and --action-name?): %s\n",
                 options.action_name.c_str(), options.domain, options.server_timeout_s,
                 client.discovery_state().c_str());
    return 3;
  }
  const Eigen::Matrix3Xd no_normals(3, 0);
  auto goal = graspga::dds::make_goal(object.name, object.source, object.points.positions,
                                      options.send_normals ? object.points.normals : no_normals,
                                      parameters);
  const auto handle = client.submit(goal, std::nullopt, true, options.result_timeout_s);
  std::fprintf(stderr, "goal %s submitted (%zu servers found in %.0f ms)\n",
               graspga::dds::to_string(handle->id()).c_str(), client.servers().size(),
               std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - looking)
                   .count());
  std::signal(SIGINT, on_sigint);
  // The client sends the goal again until a server answers; the result timeout bounds it all.
  Acceptance acceptance = Acceptance::kPending;
  while (acceptance == Acceptance::kPending && !interrupted)
    acceptance = handle->wait_accepted(100ms);
  if (acceptance == Acceptance::kRejected) {
    std::fprintf(stderr, "graspga-request: goal rejected: %s\n",
                 handle->rejection_reason().c_str());
    return 4;
  }

  auto print_feedback = [&] {
    while (auto feedback = handle->next_feedback(0ms)) {
      if (options.quiet) continue;
      std::fprintf(stderr, "gen %4d/%d  evals %7lld  best eps %.6e  mean %.3e  unique %6u  %s\n",
                   feedback->generation(), parameters.search.generations,
                   static_cast<long long>(feedback->evaluations()), feedback->best_epsilon(),
                   feedback->mean_fitness(), feedback->unique_force_closure(),
                   graspga::format_grasp(feedback->best_grasp().indices()).c_str());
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
  FILE* summary = options.json_path == "-" ? stderr : stdout;
  std::fprintf(summary, "%s\n", r.message().c_str());
  graspga::RunRecord record = graspga::dds::run_record_from_result(
      goal, r, result->status() == graspga::dds::kStatusCanceled);
  record.object_scale = scale;
  graspga::print_hand_fits(summary, record);
  graspga::print_grasp_table(summary, record.grasps);
  if (!options.json_path.empty()) graspga::write_run_json(record, options.json_path);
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
    options = parse(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const graspga::UsageError& error) {
    std::cerr << "graspga-request: " << error.what() << "\n";
    return 2;
  }
  if (options.help) {
    std::cout << usage();
    return 0;
  }
  try {
    return run(options);
  } catch (const graspga::client::ServerLost& error) {
    std::cerr << "graspga-request: " << error.what() << "\n";
    return 3;
  } catch (const graspga::client::ResultTimeout& error) {
    std::cerr << "graspga-request: " << error.what() << "\n";
    return 7;
  } catch (const std::exception& error) {
    eprosima::fastdds::dds::Log::Flush();
    std::cerr << "graspga-request: " << error.what() << "\n";
    return 1;
  }
}
