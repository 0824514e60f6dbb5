#include "apps/optimum_options.h"

namespace graspga {
namespace {

/// graspga-optimum's own options, writing into `o` (nullptr: for the help text only).
CommandLine optimum_command_line(OptimumOptions* o) {
  CommandLine line(kUseOffline, optimum_fields());
  line.option("--object", "NAME|PATH",
              "duck, ellipsoid42, torus, a mesh file or a point file, as graspga-offline's; "
              "default duck",
              [o](const std::string& v) { o->object = v; })
      .option("--top-k", "N", "best grasps reported (default 100; [1, 100000])",
              [o](const std::string& v) { o->top_k = parse_int_in("--top-k", v, 1, 100000); })
      .flag("--no-distribution", "",
            "no epsilon quantiles: grasps whose epsilon bound keeps them out of the top k are "
            "counted, not evaluated",
            [o] { o->distribution = false; })
      .option("--json", "FILE", "write the graspga.optimum/1 record (\"-\": standard output)",
              [o](const std::string& v) { o->json_path = v; })
      .option("--time-limit", "S",
              "with --certify: stop after S seconds with the best grasp and a proven bound on the "
              "rest (default: none)",
              [o](const std::string& v) {
                o->time_limit_s = parse_real_in("--time-limit", v, 0.0, 1e9);
              })
      .flag("--certify", "",
            "certify the optimum by pruning (docs/optimality.md, \"Certify\"): what no "
            "completion can beat is never evaluated; honours the hand constraints and "
            "--time-limit-s",
            [o] { o->certify = true; })
      .flag("--quiet", "-q", "no progress bar", [o] { o->quiet = true; })
      .flag("--help", "-h", "this text", [o] { o->help = true; });
  return line;
}

}  // namespace

const std::vector<std::string>& optimum_fields() {
  static const std::vector<std::string> names = {"seed",
                                                 "friction_half_angle_deg",
                                                 "cone_edges",
                                                 "metric",
                                                 "fingers",
                                                 "points",
                                                 "threads",
                                                 "evaluator",
                                                 "max_span",
                                                 "min_separation",
                                                 "exclude_halfspace",
                                                 "exclude_box",
                                                 "approach",
                                                 "time_limit_s"};
  return names;
}

OptimumOptions parse_optimum_options(const std::vector<std::string>& arguments) {
  OptimumOptions o;
  optimum_command_line(&o).parse(arguments, o.parameters);
  const HandConstraints& hand = o.parameters.hand;
  if (!o.certify && (hand.limits_pairs() || hand.limits_points())) {
    throw UsageError("hand constraints need --certify: the exhaustive pass evaluates every grasp");
  }
  if (!o.certify && o.time_limit_s > 0.0) {
    throw UsageError("--time-limit needs --certify: the exhaustive pass runs to the end");
  }
  return o;
}

std::string optimum_usage() {
  const CommandLine line = optimum_command_line(nullptr);
  return "Usage: graspga-optimum [options]\n\n"
         "Evaluates every D-finger grasp of an object's points (C(N, D) of them, on every core) "
         "and reports\nthe certified best epsilon and its grasp, the exact number of "
         "force-closure grasps and the\nquantiles of their epsilon: what a search is measured "
         "against (docs/optimality.md). The same\nflags as graspga-offline's sample the same "
         "points. Progress goes to stderr.\n\nOptions\n" +
         line.own_options_help() + "Object and contact model (docs/run-schema.md)\n" +
         line.request_fields_help();
}

}  // namespace graspga
