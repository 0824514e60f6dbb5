// The offline evaluator and search: epsilon of given grasps, and a whole planning run.

#include <pybind11/functional.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>

#include "bindings.h"
#include "core/geometry/grasp_pose.h"
#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp_evaluator.h"
#include "core/request/plan_parameters.h"
#include "core/search/planner.h"
#include "hand/fitting/grasp_hand_fit.h"
#include "io/hand_file.h"
#include "io/run_json.h"
#include "numpy_eigen.h"

namespace graspga::python {

namespace {

/// The contact model checked as a request's (the table's ranges).
ContactModel contact_model(double half_angle, int cone_edges, const std::string& metric) {
  PlanParameters parameters;
  set_field(parameters, *find_request_field("friction_half_angle_deg"), half_angle);
  set_field(parameters, *find_request_field("cone_edges"), std::int64_t{cone_edges});
  set_field(parameters, *find_request_field("metric"), metric);
  return parameters.contact_model;
}

}  // namespace

void bind_core(py::module_& m) {
  m.def(
      "epsilon",
      [](const py::object& positions, const py::object& normals,
         const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& grasps,
         double half_angle, int cone_edges, const std::string& metric, const std::string& kind) {
        PointSet set{to_matrix(positions, "positions"), to_matrix(normals, "normals")};
        set.normals = normalized_normals(set.normals, "normals");
        if (grasps.ndim() != 2 || grasps.shape(1) < kMinFingers || grasps.shape(1) > kMaxFingers) {
          throw std::invalid_argument("grasps must have shape (K, D) with D fingers, 3 <= D <= 5");
        }
        const auto fingers = static_cast<int>(grasps.shape(1));
        const GraspProblem problem(std::move(set), contact_model(half_angle, cone_edges, metric));
        py::array_t<double> out(grasps.shape(0));
        auto result = out.mutable_unchecked<1>();
        const auto g = grasps.unchecked<2>();
        {
          py::gil_scoped_release release;
          const auto evaluator = make_evaluator(problem, parse_evaluator_kind(kind));
          Grasp grasp = Grasp::zeros(fingers);
          for (py::ssize_t k = 0; k < grasps.shape(0); ++k) {
            for (int f = 0; f < fingers; ++f) {
              const std::int64_t index = g(k, f);
              // Out of int32: outside every point set; the evaluator names it.
              grasp[static_cast<std::size_t>(f)] =
                  index < 0 || index > INT32_MAX ? -1 : static_cast<std::int32_t>(index);
            }
            result(k) = evaluator->epsilon(grasp);
          }
        }
        return out;
      },
      py::arg("positions"), py::arg("normals"), py::arg("grasps"),
      py::arg("friction_half_angle_deg") = 10.0, py::arg("cone_edges") = 8,
      py::arg("metric") = "L1", py::arg("evaluator") = "fast",
      R"(Ferrari-Canny epsilon of each grasp (K, D) of indices into the points (D = 3, 4 or 5
fingers); 0 where a grasp is
not force closure (docs/contact-model.md). Raises ValueError for bad inputs, IndexError for an
index outside the points.)");

  m.def(
      "grasp_pose",
      [](const py::object& contacts, const py::object& normals) {
        const Eigen::Matrix3Xd c = to_matrix(contacts, "contacts");
        const Eigen::Matrix3Xd n = to_matrix(normals, "normals");
        std::vector<Eigen::Vector3d> cs, ns;
        for (Eigen::Index i = 0; i < c.cols(); ++i) cs.push_back(c.col(i));
        for (Eigen::Index i = 0; i < n.cols(); ++i) ns.push_back(n.col(i));
        const GraspPose pose = grasp_pose(cs, ns);
        const Eigen::Quaterniond& q = pose.orientation;
        return py::make_tuple(
            py::make_tuple(pose.position.x(), pose.position.y(), pose.position.z()),
            py::make_tuple(q.x(), q.y(), q.z(), q.w()));
      },
      py::arg("contacts"), py::arg("normals"),
      R"(The pose of a grasp's contacts (D, 3) with their inward normals (D, 3), listed in ascending
point index: ((x, y, z), (qx, qy, qz, qw)), the rule of docs/contact-model.md, "Grasp pose".)");

  m.def(
      "plan_offline",
      [](const py::object& positions, const py::object& normals, const std::string& name,
         const std::string& source, const py::dict& options, const py::object& on_generation) {
        PointSet set{to_matrix(positions, "positions"), to_matrix(normals, "normals")};
        set.normals = normalized_normals(set.normals, "normals");
        const PlanParameters parameters = parameters_from_options(options, kUseOffline, "plan");
        // The hand is loaded before the search, so that a wrong name or file fails at once.
        std::shared_ptr<const hand::HandModel> hand;
        if (parameters.hand_name != "none") hand = load_hand(parameters.hand_name);
        const GraspProblem problem(std::move(set), parameters.contact_model);
        const HandFit fit_hand =
            hand ? hand::grasp_hand_fit(*hand, problem.points(), parameters) : HandFit{};
        Random rng(parameters.search.seed);
        const auto start = std::chrono::steady_clock::now();
        SearchResult result;
        {
          py::gil_scoped_release release;
          result = plan_search(problem, parameters.search, parameters.hand, parameters.evaluator,
                               rng, [&](const GenerationReport& g) {
                                 if (on_generation.is_none()) return true;
                                 py::gil_scoped_acquire acquire;
                                 py::dict report;
                                 report["generation"] = g.generation;
                                 report["evaluations"] = g.evaluations;
                                 report["best_epsilon"] = g.best_epsilon;
                                 report["mean_fitness"] = g.mean_fitness;
                                 report["unique_force_closure"] = g.unique_force_closure;
                                 py::tuple best(g.best_grasp.size());
                                 for (std::size_t i = 0; i < g.best_grasp.size(); ++i)
                                   best[i] = g.best_grasp[i];
                                 report["best_grasp"] = best;
                                 const py::object go_on = on_generation(report);
                                 return go_on.is_none() || go_on.cast<bool>();
                               });
        }
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        RunRecord record;
        {
          py::gil_scoped_release release;
          record = make_run_record(name, source, problem, parameters, result, elapsed, {}, fit_hand,
                                   hand ? hand->name() : "");
        }
        return run_to_json(record).dump();
      },
      py::arg("positions"), py::arg("normals"), py::arg("name") = "object",
      py::arg("source") = "python", py::arg("options") = py::dict(),
      py::arg("on_generation") = py::none(),
      R"(Runs the search in this process (no server) and returns the graspga.run/1 record as JSON
text. `options` holds request fields by name or alias (graspga.schema(), those with offline
use). `on_generation(report)` is called after every generation; returning False stops the
search. The GIL is released while the search runs.)");
}

}  // namespace graspga::python
