#include "apps/offline_options.h"

namespace graspga {
namespace {

/// graspga-offline's own options, writing into `o` (nullptr: for the help text only).
CommandLine offline_command_line(OfflineOptions* o) {
  CommandLine line(kUseOffline);
  line.option("--object", "NAME|PATH",
              "duck, ellipsoid42, torus, a mesh file (OBJ, STL, PLY, DAE, glTF, ...) or a point "
              "file (PLY or text \"x y z [nx ny nz]\"); default duck",
              [o](const std::string& v) { o->object = v; })
      .option("--points-out", "FILE", "write the sampled points and inward normals as PLY",
              [o](const std::string& v) { o->points_out_path = v; })
      .option("--json", "FILE", "write the graspga.run/1 record (\"-\": standard output)",
              [o](const std::string& v) { o->json_path = v; })
      .flag("--quiet", "-q", "no per-generation progress", [o] { o->quiet = true; })
      .flag("--help", "-h", "this text", [o] { o->help = true; });
  return line;
}

}  // namespace

OfflineOptions parse_offline_options(const std::vector<std::string>& arguments) {
  OfflineOptions o;
  offline_command_line(&o).parse(arguments, o.parameters);
  return o;
}

std::string offline_usage() {
  const CommandLine line = offline_command_line(nullptr);
  return "Usage: graspga-offline [options]\n\n"
         "Plans 4-finger frictional force-closure grasps on an object's surface points with the "
         "genetic\nalgorithm of Sangkhavijit, Niparnan and Chongstitvatana (or random search), "
         "ranked by the\nFerrari-Canny epsilon. Progress goes to stderr, one line per "
         "generation.\n\nOptions\n" +
         line.own_options_help() + "Request fields (docs/run-schema.md)\n" +
         line.request_fields_help();
}

}  // namespace graspga
