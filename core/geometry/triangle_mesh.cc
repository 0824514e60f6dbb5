#include "core/geometry/triangle_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace graspga {
namespace {

// A closed surface encloses |V| of the order of A^(3/2) (a sphere: 0.094 A^(3/2)); a flat one
// only rounding noise. Below this ratio the sign of the volume says nothing about the winding.
constexpr double kFlatVolumeRatio = 1e-6;

[[noreturn]] void fail(const std::string& what, const std::string& problem) {
  throw std::invalid_argument(what + ": " + problem);
}

// Twice the area vector of face f: (b - a) x (c - a), along the face normal of its winding.
Eigen::Vector3d double_area_vector(const TriangleMesh& mesh, Eigen::Index f) {
  const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f));
  const Eigen::Vector3d b = mesh.vertices.col(mesh.faces(1, f));
  const Eigen::Vector3d c = mesh.vertices.col(mesh.faces(2, f));
  return (b - a).cross(c - a);
}

double surface_area_unchecked(const TriangleMesh& mesh) {
  double twice_area = 0.0;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f)
    twice_area += double_area_vector(mesh, f).norm();
  return 0.5 * twice_area;
}

double signed_volume_unchecked(const TriangleMesh& mesh) {
  // Tetrahedra from the vertex centroid rather than the origin: the same value for a closed
  // surface, but without the cancellation of large terms when the mesh is far from the origin.
  const Eigen::Vector3d origin = mesh.vertices.rowwise().mean();
  double six_volume = 0.0;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)) - origin;
    const Eigen::Vector3d b = mesh.vertices.col(mesh.faces(1, f)) - origin;
    const Eigen::Vector3d c = mesh.vertices.col(mesh.faces(2, f)) - origin;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

}  // namespace

void validate_mesh(const TriangleMesh& mesh, const std::string& what) {
  if (mesh.faces.cols() == 0) fail(what, "has no faces");
  const Eigen::Index vertex_count = mesh.vertices.cols();
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    for (Eigen::Index k = 0; k < 3; ++k) {
      const int index = mesh.faces(k, f);
      if (index < 0 || index >= vertex_count) {
        fail(what, "face " + std::to_string(f) + " refers to vertex " + std::to_string(index) +
                       " but there are " + std::to_string(vertex_count) + " vertices");
      }
    }
  }
  for (Eigen::Index v = 0; v < vertex_count; ++v) {
    if (!mesh.vertices.col(v).allFinite()) {
      std::ostringstream out;
      out << "vertex " << v << " is not finite (" << mesh.vertices(0, v) << ", "
          << mesh.vertices(1, v) << ", " << mesh.vertices(2, v) << ")";
      fail(what, out.str());
    }
  }
}

double surface_area(const TriangleMesh& mesh) {
  validate_mesh(mesh);
  return surface_area_unchecked(mesh);
}

double signed_volume(const TriangleMesh& mesh) {
  validate_mesh(mesh);
  return signed_volume_unchecked(mesh);
}

SurfaceSample sample_surface(const TriangleMesh& mesh, Eigen::Index count, Random& rng,
                             const std::string& what) {
  validate_mesh(mesh, what);
  if (count < kMinimumPoints) {
    fail(what, "cannot sample " + std::to_string(count) +
                   " points; a 4-finger grasp needs at least " + std::to_string(kMinimumPoints));
  }

  const Eigen::Index face_count = mesh.faces.cols();
  // cumulative[f] = twice the area of faces 0..f. A zero-area face repeats its predecessor's
  // value, so the upper_bound below never lands on it.
  std::vector<double> cumulative(static_cast<std::size_t>(face_count));
  double running = 0.0;
  Eigen::Index last_nonzero_face = -1;
  for (Eigen::Index f = 0; f < face_count; ++f) {
    const double twice_area = double_area_vector(mesh, f).norm();
    if (twice_area > 0.0) last_nonzero_face = f;
    running += twice_area;
    cumulative[static_cast<std::size_t>(f)] = running;
  }
  if (last_nonzero_face < 0) fail(what, "has zero surface area");
  const double total = running;

  const double area = 0.5 * total;
  const double volume = signed_volume_unchecked(mesh);
  if (std::abs(volume) <= kFlatVolumeRatio * area * std::sqrt(area)) {
    std::ostringstream out;
    out << "encloses no volume (signed volume " << volume << " for surface area " << area
        << "); cannot tell inward from outward";
    fail(what, out.str());
  }
  // Outward winding (positive volume): face normals point out, so inward is their opposite.
  const bool winding_was_inward = volume < 0.0;
  const double sign = winding_was_inward ? 1.0 : -1.0;

  SurfaceSample sample;
  sample.winding_was_inward = winding_was_inward;
  sample.points.positions.resize(3, count);
  sample.points.normals.resize(3, count);
  for (Eigen::Index i = 0; i < count; ++i) {
    const double u = rng.uniform01() * total;
    auto f = static_cast<Eigen::Index>(std::upper_bound(cumulative.begin(), cumulative.end(), u) -
                                       cumulative.begin());
    // u * total may round up to total itself.
    if (f >= face_count) f = last_nonzero_face;

    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f));
    const Eigen::Vector3d b = mesh.vertices.col(mesh.faces(1, f));
    const Eigen::Vector3d c = mesh.vertices.col(mesh.faces(2, f));
    // Uniform in the triangle: sqrt of the first variate undoes the density growing towards
    // the edge bc.
    const double r1 = std::sqrt(rng.uniform01());
    const double r2 = rng.uniform01();
    sample.points.positions.col(i) = (1.0 - r1) * a + r1 * (1.0 - r2) * b + r1 * r2 * c;
    sample.points.normals.col(i) = sign * (b - a).cross(c - a).normalized();
  }
  return sample;
}

}  // namespace graspga
