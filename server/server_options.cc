#include "server/server_options.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <thread>

namespace graspga::dds {
namespace {

/// "/ns/name", "ns/name" or "name": a ROS 2 node name (letters, digits, '_'; not starting
/// with a digit) in a namespace of such tokens.
void set_ros_node(ServerOptions& o, const std::string& text) {
  std::string path = text.empty() || text.front() == '/' ? text : "/" + text;
  const auto slash = path.rfind('/');
  std::string ns = slash == 0 ? "/" : path.substr(0, slash);
  std::string name = path.substr(slash + 1);
  const auto token_ok = [](const std::string& token) {
    if (token.empty() || std::isdigit(static_cast<unsigned char>(token.front()))) return false;
    for (char c : token)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
    return true;
  };
  bool ok = token_ok(name);
  for (std::size_t start = 1; ok && ns != "/" && start <= ns.size();) {
    const auto end = std::min(ns.find('/', start), ns.size());
    ok = token_ok(ns.substr(start, end - start));
    start = end + 1;
  }
  if (!ok) {
    throw UsageError("--ros-node: '" + text +
                     "' is not a ROS 2 node name ([/namespace/]name of letters, digits and '_')");
  }
  o.ros_node_namespace = ns;
  o.ros_node_name = name;
}

CommandLine server_command_line(ServerOptions* o, bool* help) {
  CommandLine line(0);  // no request field: those come with each goal
  line.option("--domain", "N", "DDS domain id (default: ROS_DOMAIN_ID, else 0)",
              [o](const std::string& v) { o->domain = parse_domain_id(v); })
      .option("--action-name", "NAME",
              std::string("action name (default ") + kDefaultActionName + ")",
              [o](const std::string& v) {
                action_topics(v);  // rejects a name ROS 2 would not take
                o->action_name = v;
              })
      .option("--profile", "FILE", "Fast DDS XML profile for transports (see server/profiles/)",
              [o](const std::string& v) { o->profile_file = v; })
      .option("--security", "DIR",
              "DDS-Security: this identity's certificates, governance and permissions "
              "(docs/security.md)",
              [o](const std::string& v) { o->security_dir = v; })
      .option("--workers", "N", "goals run concurrently (default: the number of cores)",
              [o](const std::string& v) { o->workers = parse_int_in("--workers", v, 1, 1024); })
      .option("--max-queued", "N", "accepted goals that may wait for a worker (default 16)",
              [o](const std::string& v) {
                o->max_queued =
                    static_cast<std::size_t>(parse_int_in("--max-queued", v, 0, 1000000));
              })
      .option("--max-points", "N", "largest object accepted (default 2000000)",
              [o](const std::string& v) {
                o->limits.max_points =
                    static_cast<std::size_t>(parse_int_in("--max-points", v, 4, 100000000));
              })
      .option("--result-expiry", "S",
              "seconds a result stays readable after completion (default 600)",
              [o](const std::string& v) {
                o->result_expiry_s = parse_int_in("--result-expiry", v, 0, 86400 * 365);
              })
      .option("--max-results", "N",
              "finished goals kept; beyond, the oldest results expire first (default 10000; keep "
              "it well above the goals in flight, or a slow client may miss its result)",
              [o](const std::string& v) {
                o->max_results =
                    static_cast<std::size_t>(parse_int_in("--max-results", v, 1, 100000000));
              })
      .option("--orphan-grace", "S",
              "seconds a goal runs on after its client's participant is lost, then it is "
              "canceled; 0: run on, as ROS 2 does (default 60)",
              [o](const std::string& v) {
                o->orphan_grace_s = parse_real_in("--orphan-grace", v, 0.0, 86400.0 * 365);
              })
      .option("--evaluator", "KIND",
              "fast (default) or qhull (the reference evaluator, for checks)",
              [o](const std::string& v) { o->evaluator = parse_evaluator_kind(v); })
      .option("--health-file", "FILE",
              "rewritten every 200 ms while serving (for container health checks)",
              [o](const std::string& v) { o->health_file = v; })
      .option("--ros-distro", "D",
              "ROS 2 distribution whose graph message layout to announce the node in: jazzy "
              "(default; also iron, kilted, rolling) or humble",
              [o](const std::string& v) {
                try {
                  o->ros_graph = parse_ros_graph_layout(v);
                } catch (const std::invalid_argument& error) {
                  throw UsageError(std::string("--ros-distro: ") + error.what());
                }
              })
      .option("--ros-node", "NAME",
              "the ROS 2 node the server appears as, [/namespace/]name (default "
              "/graspga_server)",
              [o](const std::string& v) { set_ros_node(*o, v); })
      .option("--viz", "MODE",
              "what the viz topics carry for RViz2 and Foxglove (docs/ros2.md): off, best (the "
              "best grasp) or all (default: the best at each feedback, every top_k grasp at the "
              "result)",
              [o](const std::string& v) {
                try {
                  o->viz = viz::parse_viz_mode(v);
                } catch (const std::invalid_argument& error) {
                  throw UsageError(std::string("--") + error.what());
                }
              })
      .flag("--no-ros", "", "serve graspga's keyed topics only, not ROS 2's action services",
            [o] { o->ros = false; })
      .flag("--help", "-h", "this text", [help] { *help = true; });
  return line;
}

}  // namespace

ServerOptions parse_server_options(const std::vector<std::string>& arguments, bool& help) {
  ServerOptions o;
  o.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.domain = default_domain_id();
  PlanParameters unused;
  server_command_line(&o, &help).parse(arguments, unused);
  return o;
}

std::string server_usage() {
  return "Usage: graspga-server [options]\n\n"
         "Serves grasp planning as the DDS action graspga/plan_grasps until SIGINT/SIGTERM: on "
         "graspga's keyed\ntopics (docs/dds-contract.md) and as the ROS 2 action server "
         "/graspga/plan_grasps\n(graspga_interfaces/action/PlanGrasps, docs/ros2.md).\nSeveral "
         "servers may share a domain and action: each goal runs on one "
         "of them, and a lost\nserver's goals run again on another. SIGINT/SIGTERM stop accepting "
         "goals and hand the queued\nand running ones over to the other servers (or, with none, "
         "cancel them and publish their\nresults), then exit 0.\n\n" +
         server_command_line(nullptr, nullptr).own_options_help();
}

}  // namespace graspga::dds
