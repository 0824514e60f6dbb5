// Point-set sources: built-in objects, mesh and point files, normal estimation, PLY export.

#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

#include "bindings.h"
#include "core/geometry/normal_estimation.h"
#include "hand/model/bundled_hands.h"
#include "io/cgal_normal_estimation.h"
#include "io/hand_file.h"
#include "io/object_source.h"
#include "io/point_file.h"
#include "io/run_json.h"
#include "numpy_eigen.h"

namespace graspga::python {

void bind_objects(py::module_& m) {
  m.def("builtin_objects", &builtin_object_names, "Names of the built-in objects.");

  m.def(
      "load_object",
      [](const std::string& name_or_path, long points, std::uint64_t seed, double scale,
         double fit_size) {
        Random rng(derive_seed(seed, kSamplingStream));
        LoadedObject object;
        double factor = 1.0;
        {
          py::gil_scoped_release release;
          object = load_object(name_or_path, points, rng);
          // As graspga-offline sizes it, so that a seed gives the same points everywhere.
          factor = size_factor(object.points.positions, scale, fit_size);
          if (factor != 1.0) object.points.positions *= factor;
        }
        py::dict out;
        out["name"] = object.name;
        out["source"] = object.source;
        out["normals_origin"] = object.normals_origin;
        out["warnings"] = object.warnings;
        out["positions"] = to_array(object.points.positions);
        out["normals"] = to_array(object.points.normals);
        out["scale"] = factor;
        return out;
      },
      py::arg("name_or_path"), py::arg("points") = 1200, py::arg("seed") = 1,
      py::arg("scale") = 1.0, py::arg("fit_size") = 0.0,
      R"(Loads a built-in object (duck, ellipsoid42, torus), a mesh file (sampled with `points`
points, area-weighted, inward normals) or a point file (PLY or text x y z [nx ny nz]; missing
normals are estimated). The sampling is seeded exactly as graspga-offline's --seed; `scale` or
`fit_size` (the bounding-box diagonal) size it as graspga-offline's --scale and --fit-size.
Returns a dict: name, source, normals_origin, positions (N, 3), normals (N, 3), warnings (what
the readers skipped, one sentence each), scale (the factor applied).
Raises ValueError naming the problem.)");

  m.def(
      "hand_model",
      [](const std::string& name_or_path) {
        const std::shared_ptr<const hand::HandModel> hand = load_hand(name_or_path);
        py::dict out;
        out["name"] = hand->name();
        out["palm"] = hand->description().palm;
        out["urdf"] = hand->urdf_text();
        std::vector<std::string> joints, fingers, tips;
        for (const hand::HandJoint& joint : hand->joints()) joints.push_back(joint.name);
        for (const hand::Finger& finger : hand->fingers()) {
          fingers.push_back(finger.description.name);
          tips.push_back(finger.description.tip);
        }
        out["joint_names"] = joints;
        out["fingers"] = fingers;
        out["tips"] = tips;
        return out;
      },
      py::arg("name_or_path"),
      R"(A hand (docs/hands.md): a bundled hand's name (allegro4, barrett3) or a hand description
file. Returns a dict: name, palm (the palm link), urdf (its text), joint_names, fingers and
tips (each finger's tip link).
Raises ValueError naming the problem.)");

  m.def(
      "bundled_hands", [] { return hand::bundled_hand_names(); },
      "The names of the bundled hands (allegro4, barrett3).");

  m.def(
      "object_surface",
      [](const std::string& source) -> py::object {
        std::optional<TriangleMesh> surface;
        {
          py::gil_scoped_release release;
          surface = load_object_surface(source);
        }
        if (!surface) return py::none();
        const auto& faces = surface->faces;
        py::array_t<std::int32_t> face_array(
            {static_cast<py::ssize_t>(faces.cols()), py::ssize_t{3}});
        std::copy(faces.data(), faces.data() + faces.size(), face_array.mutable_data());
        py::dict out;
        out["vertices"] = to_array(surface->vertices);
        out["faces"] = face_array;
        return std::move(out);
      },
      py::arg("source"),
      R"(The surface an object's points were sampled from, by the object's source as load_object
returns it ("builtin:duck", "mesh:/path/file.obj"): a dict with vertices (V, 3) float64 and faces
(F, 3) int32, in the frame and units of the points; None for a point file ("points:...").
Raises ValueError for another source, or a mesh file that is gone or unreadable.)");

  m.def(
      "estimate_normals",
      [](const py::object& positions, int neighbors, const std::string& estimator, int threads) {
        if (estimator != "pca" && estimator != "cgal") {
          throw py::value_error("estimator: '" + estimator + "' is not one of pca, cgal");
        }
        const Eigen::Matrix3Xd p = to_matrix(positions, "positions");
        Eigen::Matrix3Xd normals;
        {
          py::gil_scoped_release release;
          normals = estimator == "pca" ? estimate_inward_normals(p, neighbors, threads)
                                       : estimate_inward_normals_cgal(p, neighbors);
        }
        return to_array(normals);
      },
      py::arg("positions"), py::arg("neighbors") = 18, py::arg("estimator") = "pca",
      py::arg("threads") = 0,
      R"(Unit inward normals (N, 3) of a bare point cloud. estimator "pca" (what every reader and
the server use): PCA of the `neighbors` nearest, oriented over a minimum spanning tree, on
`threads` threads (0: every core); "cgal": CGAL's jet fit and MST orientation, the slower
reference (one thread). Raises ValueError for fewer than 4 distinct points, non-finite ones,
neighbors < 3 or a collinear neighbourhood.)");

  m.def(
      "read_run_json",
      [](const std::string& text, const std::string& what) {
        return run_to_json(run_from_json(text, what)).dump();
      },
      py::arg("text"), py::arg("what") = "run",
      R"(A graspga.run/1 JSON text checked and rewritten as graspga-offline writes it (unknown
members dropped, absent request fields at their defaults). Raises ValueError naming the path of
the first problem, e.g. "run: grasps[2].indices[1]: 300 is outside [0, 299]".)");

  m.def(
      "write_ply",
      [](const std::string& path, const py::object& positions, const py::object& normals) {
        PointSet set{to_matrix(positions, "positions"), to_matrix(normals, "normals")};
        validate_point_set(set);
        write_ply(path, set);
      },
      py::arg("path"), py::arg("positions"), py::arg("normals"),
      "Writes points and inward normals as binary PLY (x y z nx ny nz, float64).");
}

}  // namespace graspga::python
