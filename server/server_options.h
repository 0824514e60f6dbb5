#pragma once
/// @file
/// Command line of graspga-server.

#include <string>
#include <vector>

#include "cli/command_line.h"
#include "server/grasp_server.h"

namespace graspga::dds {

/// ServerOptions from `--name value` / `--name=value` arguments (argv[0] excluded); `help` is
/// set by --help / -h. Defaults: ROS_DOMAIN_ID (else 0), one worker per core.
/// @throws UsageError naming the argument.
ServerOptions parse_server_options(const std::vector<std::string>& arguments, bool& help);

/// The --help text.
std::string server_usage();

}  // namespace graspga::dds
