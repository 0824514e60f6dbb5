// graspga-hand-bench: what the bundled hands can make (docs/hands.md, "Figures"). Prints
// markdown tables; asserts nothing.
//
// For each bundled object scaled to a stated size and each bundled hand: a climb search (seed
// 1, the default budget of 10,100 evaluations, m = 8, L1) at the hand's finger count, then the
// hand is fitted to each of the best N distinct force-closure grasps (N = --candidates, 300 by
// default). Printed: the share of those grasps the hand can make, and the time of each fit on
// one core (median, p95, max; accepted and rejected fits alike). Then the same with the
// hand-aware constraints that exist: a span limit (--max-span) and an approach cone
// (--approach), to show how much each raises the share.
//
//   graspga-hand-bench [--candidates N] [--quick]
//     --quick: 40 candidates, the duck only (CI's smoke).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/request/plan_parameters.h"
#include "core/request/run_record.h"
#include "core/search/planner.h"
#include "hand/fitting/hand_fitting.h"
#include "hand/model/bundled_hands.h"
#include "io/object_source.h"

namespace {

using Clock = std::chrono::steady_clock;

struct ObjectSize {
  const char* name;
  double size;  // bounding-box diagonal, metres
};

struct Constraint {
  const char* label;
  double max_span;           // 0: none
  bool approach_from_above;  // inward normals within 90 deg of -z
};

struct Figures {
  std::size_t candidates = 0, fitted = 0;
  std::vector<double> fit_ms;
  double iterations = 0.0;  // Levenberg-Marquardt iterations, all fits
};

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto at = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5);
  return values[at];
}

Figures measure(const graspga::PointSet& points, const graspga::hand::HandModel& hand,
                const Constraint& constraint, std::size_t candidates) {
  graspga::PlanParameters parameters;
  parameters.search.method = graspga::SearchMethod::kClimb;
  parameters.search.fingers = static_cast<int>(hand.fingers().size());
  parameters.search.threads = 1;
  parameters.hand.max_span = constraint.max_span;
  if (constraint.approach_from_above) {
    parameters.hand.approach = graspga::ApproachCone{-Eigen::Vector3d::UnitZ(), 90.0};
  }
  const graspga::GraspProblem problem(points, parameters.contact_model);
  graspga::Random rng(parameters.search.seed);
  const graspga::SearchResult result =
      graspga::plan_search(problem, parameters.search, parameters.hand, parameters.evaluator, rng);
  graspga::hand::HandFitter fitter(hand, points.positions, graspga::hand::FitSettings{});
  Figures figures;
  for (const graspga::GraspRecord& grasp :
       graspga::best_grasp_records(result.archive, problem.points(), candidates)) {
    const auto start = Clock::now();
    graspga::hand::FitOutcome outcome;
    const bool fitted = fitter.fit(grasp.contacts, grasp.normals, &outcome).has_value();
    figures.fit_ms.push_back(
        std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    figures.iterations += outcome.iterations;
    ++figures.candidates;
    figures.fitted += fitted ? 1 : 0;
  }
  return figures;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t candidates = 300;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--candidates") == 0 && i + 1 < argc) {
      candidates = static_cast<std::size_t>(std::stoul(argv[++i]));
    } else if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
      candidates = 40;
    } else {
      std::fprintf(stderr, "usage: graspga-hand-bench [--candidates N] [--quick]\n");
      return 2;
    }
  }
  std::vector<ObjectSize> objects = {{"duck", 0.08}, {"ellipsoid42", 0.08}, {"torus", 0.10}};
  if (quick) objects.resize(1);
  const std::vector<Constraint> constraints = {
      {"none", 0.0, false}, {"max_span 0.1 m", 0.1, false}, {"approach 0,0,-1,90", 0.0, true}};
  std::printf(
      "| object | size (m) | hand | constraint | candidates | fitted | share | fit median (ms) | "
      "p95 (ms) | max (ms) | iterations a fit |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const ObjectSize& object : objects) {
    graspga::Random sampling(graspga::derive_seed(1, graspga::kSamplingStream));
    graspga::LoadedObject loaded = graspga::load_object(object.name, 1200, sampling);
    loaded.points.positions *= graspga::size_factor(loaded.points.positions, 1.0, object.size);
    for (const std::string& name : graspga::hand::bundled_hand_names()) {
      const graspga::hand::HandModel& hand = graspga::hand::bundled_hand(name);
      for (const Constraint& constraint : constraints) {
        const Figures f = measure(loaded.points, hand, constraint, candidates);
        std::printf(
            "| %s | %.2f | %s | %s | %zu | %zu | %.1f %% | %.2f | %.2f | %.2f | %.0f |\n",
            object.name, object.size, name.c_str(), constraint.label, f.candidates, f.fitted,
            f.candidates ? 100.0 * static_cast<double>(f.fitted) / static_cast<double>(f.candidates)
                         : 0.0,
            percentile(f.fit_ms, 0.5), percentile(f.fit_ms, 0.95), percentile(f.fit_ms, 1.0),
            f.candidates ? f.iterations / static_cast<double>(f.candidates) : 0.0);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
