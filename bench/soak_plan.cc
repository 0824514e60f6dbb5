#include "soak_plan.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace graspga::soak {

/// The seeded mix: exactly round(share x goals) canceled and invalid goals, spread at random;
/// methods and objects drawn per goal.
std::vector<PlannedGoal> plan_goals(const SoakOptions& o) {
  const int canceled = static_cast<int>(std::lround(o.canceled_share * o.goals));
  const int invalid = static_cast<int>(std::lround(o.invalid_share * o.goals));
  std::vector<PlannedGoal> goals(static_cast<std::size_t>(o.goals));
  for (int i = 0; i < o.goals; ++i) {
    PlannedGoal& g = goals[static_cast<std::size_t>(i)];
    if (i < canceled) {
      g.plan = i % 2 == 0 ? Plan::kCancelAccepted : Plan::kCancelRunning;
    } else if (i < canceled + invalid) {
      g.plan = Plan::kInvalid;
      g.invalid = (i - canceled) % kInvalidKindCount;
    }
  }
  std::mt19937_64 rng(o.seed);
  std::shuffle(goals.begin(), goals.end(), rng);
  for (int i = 0; i < o.goals; ++i) {
    PlannedGoal& g = goals[static_cast<std::size_t>(i)];
    g.index = i;
    g.method = static_cast<int>(rng() % 3);
    g.object = static_cast<int>(rng() % 3);
  }
  return goals;
}

const char* plan_name(Plan plan) {
  switch (plan) {
    case Plan::kSucceed:
      return "succeed";
    case Plan::kCancelAccepted:
      return "cancel once accepted";
    case Plan::kCancelRunning:
      return "cancel once running";
    case Plan::kInvalid:
      return "invalid";
  }
  return "?";
}

/// The wire goal of a planned goal. Canceled goals get generations they cannot finish before
/// the cancel arrives, and a time limit so that a cancel that is lost ends them (aborted, so
/// counted lost) instead of occupying a worker for good.
graspga::client::Goal make_soak_goal(const PlannedGoal& planned,
                                     const std::vector<graspga::LoadedObject>& objects,
                                     const SoakOptions& o) {
  const graspga::LoadedObject& object = objects[static_cast<std::size_t>(planned.object)];
  graspga::PlanParameters parameters;
  parameters.search.method = static_cast<graspga::SearchMethod>(planned.method);
  parameters.search.seed = o.seed + static_cast<std::uint64_t>(planned.index);
  parameters.search.population = o.population;
  parameters.search.generations = o.generations;
  parameters.top_k = 10;
  parameters.feedback_every = 10;
  if (planned.plan == Plan::kCancelAccepted || planned.plan == Plan::kCancelRunning) {
    parameters.search.generations = 1000000;
    parameters.feedback_every = 1;
    parameters.time_limit_s = 60.0;
  }
  Eigen::Matrix3Xd positions = object.points.positions;
  Eigen::Matrix3Xd normals = object.points.normals;
  if (planned.plan == Plan::kInvalid) {
    const std::string kind = kInvalidKinds[planned.invalid].name;
    if (kind == "population 0") {
      parameters.search.population = 0;
    } else if (kind == "NaN coordinate") {
      positions(1, 7) = std::nan("");
    } else if (kind == "3 points") {
      positions = positions.leftCols(3).eval();
      normals = normals.leftCols(3).eval();
    } else if (kind == "zero normal") {
      normals.col(5).setZero();
    }
  }
  auto goal = graspga::dds::make_goal(object.name, object.source, positions, normals, parameters);
  if (planned.plan == Plan::kInvalid) {
    const std::string kind = kInvalidKinds[planned.invalid].name;
    if (kind == "positions not x y z") {
      goal.target().positions().pop_back();
    } else if (kind == "normals for fewer points") {
      goal.target().normals().resize(goal.target().normals().size() - 3);
    } else if (kind == "unknown method") {
      goal.search().method("annealing");
    }
  }
  return goal;
}

std::string usage() {
  return "usage: graspga-soak [--goals N] [--clients K] [--domain D] [--server PATH]\n"
         "                    [--workers W] [--max-results R] [--server-arg ARG]...\n"
         "                    [--profile FILE]\n"
         "                    [--seed S] [--points P]\n"
         "                    [--population N] [--generations N] [--baseline-goals N]\n"
         "                    [--max-rss-growth F] [--json]\n"
         "Starts graspga-server (PATH, default the build's) on domain D (default 170) as a child\n"
         "process and sends it N goals (default 2000) from K clients (default 8), each its own\n"
         "participant on its own thread: GA, random search and explore on the built-in objects,\n"
         "10 % canceled once accepted or once running, 5 % invalid. Exit status 1 if a goal is\n"
         "lost or the server's final RSS exceeds (1 + F) x its RSS after the baseline goals\n"
         "(default F 0.10, baseline 100 goals). The server keeps R finished goals (its\n"
         "--max-results, default 50): its retention is full before the baseline, so growth\n"
         "after it is a leak.\n";
}

SoakOptions parse_options(int argc, char** argv) {
  SoakOptions o;
  auto integer = [](const std::string& name, const char* text, long low, long high) {
    char* end = nullptr;
    const long value = std::strtol(text, &end, 10);
    if (*text == '\0' || *end != '\0' || value < low || value > high)
      throw std::invalid_argument(name + ": expected an integer in [" + std::to_string(low) + ", " +
                                  std::to_string(high) + "], got '" + text + "'");
    return value;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--json") {
      o.json = true;
      continue;
    }
    if (arg == "--help" || arg == "-h") throw std::invalid_argument("");
    if (i + 1 >= argc) throw std::invalid_argument(arg + ": needs a value");
    const char* value = argv[++i];
    if (arg == "--goals") {
      o.goals = static_cast<int>(integer(arg, value, 1, 10000000));
    } else if (arg == "--clients") {
      o.clients = static_cast<int>(integer(arg, value, 1, 256));
    } else if (arg == "--domain") {
      o.domain = static_cast<int>(integer(arg, value, 0, 232));
    } else if (arg == "--server") {
      o.server_binary = value;
    } else if (arg == "--workers") {
      o.workers = static_cast<int>(integer(arg, value, 1, 1024));
    } else if (arg == "--max-results") {
      o.max_results = static_cast<int>(integer(arg, value, 1, 100000000));
    } else if (arg == "--profile") {
      o.profile = value;
    } else if (arg == "--server-arg") {
      o.server_arguments.push_back(value);
    } else if (arg == "--seed") {
      o.seed = static_cast<std::uint64_t>(integer(arg, value, 0, 1L << 62));
    } else if (arg == "--points") {
      o.points = static_cast<int>(integer(arg, value, 20, 1000000));
    } else if (arg == "--population") {
      o.population = static_cast<int>(integer(arg, value, 2, 100000));
    } else if (arg == "--generations") {
      o.generations = static_cast<int>(integer(arg, value, 1, 100000));
    } else if (arg == "--baseline-goals") {
      o.baseline_goals = static_cast<int>(integer(arg, value, 1, 10000000));
    } else if (arg == "--max-rss-growth") {
      char* end = nullptr;
      o.max_rss_growth = std::strtod(value, &end);
      if (*end != '\0' || !(o.max_rss_growth >= 0))
        throw std::invalid_argument(arg + ": expected a fraction >= 0, got '" + value + "'");
    } else {
      throw std::invalid_argument("unknown option " + arg);
    }
  }
  return o;
}

}  // namespace graspga::soak
