#pragma once
// graspga-soak's plan: its options, the seeded mix of goals (what each should end as) and the
// wire goal of each; bench/soak.cc runs them.

#include <cstdint>
#include <string>
#include <vector>

#include "graspga_client.h"
#include "io/object_source.h"

namespace graspga::soak {

struct SoakOptions {
  int goals = 2000;
  int clients = 8;
  int domain = 170;
  std::string server_binary = GRASPGA_SERVER_BIN;
  int workers = 2;  ///< The server's --workers.
  /// The server's --max-results: below the baseline, so that what the server keeps has reached
  /// its bound before the baseline is measured and any growth after it is a leak.
  int max_results = 50;
  std::vector<std::string> server_arguments;  ///< More arguments for the server.
  std::string profile;     ///< Fast DDS XML profile of the server and the clients; empty: default.
  std::uint64_t seed = 1;  ///< Plans the mix, samples the objects, seeds the searches.
  int points = 300;        ///< Points sampled on each built-in object.
  int population = 40;
  int generations = 60;
  int baseline_goals = 100;  ///< The server is measured once this many goals have ended.
  double canceled_share = 0.10;
  double invalid_share = 0.05;
  double max_rss_growth = 0.10;  ///< Allowed growth of the final RSS over the baseline RSS.
  bool json = false;
};

/// What a planned goal should end as.
enum class Plan {
  kSucceed,         ///< A valid goal left alone: succeeded, with its whole result.
  kCancelAccepted,  ///< Canceled as soon as it is accepted (mostly still queued).
  kCancelRunning,   ///< Canceled once its first feedback arrived (running).
  kInvalid,         ///< Rejected with the reason of its kind.
};

/// The kinds of invalid goal, each with a part of the reason the server must give.
struct InvalidKind {
  const char* name;
  const char* reason_part;
};

inline constexpr InvalidKind kInvalidKinds[] = {
    {"population 0", "population: 0 is outside"},
    {"NaN coordinate", "position of point 7 is not finite"},
    {"3 points", "has 3 points; a 4-finger grasp needs at least 4"},
    {"positions not x y z", "not a multiple of 3"},
    {"normals for fewer points", "normals for"},
    {"zero normal", "normal of point 5 is zero"},
    {"unknown method", "method: unknown value 'annealing'"},
};

inline constexpr int kInvalidKindCount = sizeof kInvalidKinds / sizeof kInvalidKinds[0];

inline const char* const kMethods[] = {"ga", "random", "explore"};

inline const char* const kObjects[] = {"ellipsoid42", "torus", "duck"};

struct PlannedGoal {
  int index = 0;
  Plan plan = Plan::kSucceed;
  int method = 0;   ///< Into kMethods.
  int object = 0;   ///< Into kObjects.
  int invalid = 0;  ///< Into kInvalidKinds, for Plan::kInvalid.
};

/// The seeded mix: exactly round(share x goals) canceled and invalid goals, spread at random;
/// methods and objects drawn per goal.
std::vector<PlannedGoal> plan_goals(const SoakOptions& o);

const char* plan_name(Plan plan);

/// The wire goal of a planned goal. Canceled goals get generations they cannot finish before
/// the cancel arrives, and a time limit so that a cancel that is lost ends them (aborted, so
/// counted lost) instead of occupying a worker for good.
graspga::client::Goal make_soak_goal(const PlannedGoal& planned,
                                     const std::vector<graspga::LoadedObject>& objects,
                                     const SoakOptions& o);

/// The usage text (--help).
std::string usage();

/// The options of a command line. @throws std::invalid_argument naming the bad option, or with
/// an empty message for --help.
SoakOptions parse_options(int argc, char** argv);

}  // namespace graspga::soak
