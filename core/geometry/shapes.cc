#include "core/geometry/shapes.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace graspga {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require_positive(double value, const char* name, const char* shape) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream out;
    out << shape << ": " << name << " must be positive and finite, got " << value;
    throw std::invalid_argument(out.str());
  }
}

}  // namespace

TriangleMesh make_ellipsoid42(double a, double b, double c) {
  require_positive(a, "semi-axis a", "ellipsoid42");
  require_positive(b, "semi-axis b", "ellipsoid42");
  require_positive(c, "semi-axis c", "ellipsoid42");
  constexpr int kSlices = 7;
  constexpr int kStacks = 4;
  constexpr int kRings = kStacks - 1;
  constexpr int kNorth = 0;
  constexpr int kSouth = 1 + kRings * kSlices;

  TriangleMesh mesh;
  mesh.vertices.resize(3, kSouth + 1);
  mesh.vertices.col(kNorth) << 0.0, 0.0, c;
  mesh.vertices.col(kSouth) << 0.0, 0.0, -c;
  // Vertex j of ring i (i = 0 nearest the north pole) at polar angle pi (i + 1) / kStacks.
  const auto ring_vertex = [](int i, int j) { return 1 + i * kSlices + (j % kSlices); };
  for (int i = 0; i < kRings; ++i) {
    const double polar = kPi * (i + 1) / kStacks;
    for (int j = 0; j < kSlices; ++j) {
      const double azimuth = 2.0 * kPi * j / kSlices;
      mesh.vertices.col(ring_vertex(i, j)) << a * std::sin(polar) * std::cos(azimuth),
          b * std::sin(polar) * std::sin(azimuth), c * std::cos(polar);
    }
  }

  // Azimuth grows counter-clockwise seen from +z, so (north, ring j, ring j + 1) faces out.
  mesh.faces.resize(3, 2 * kSlices + 2 * kSlices * (kRings - 1));
  int f = 0;
  for (int j = 0; j < kSlices; ++j) {
    mesh.faces.col(f++) << kNorth, ring_vertex(0, j), ring_vertex(0, j + 1);
  }
  for (int i = 0; i + 1 < kRings; ++i) {
    for (int j = 0; j < kSlices; ++j) {
      const int upper = ring_vertex(i, j);
      const int upper_next = ring_vertex(i, j + 1);
      const int lower = ring_vertex(i + 1, j);
      const int lower_next = ring_vertex(i + 1, j + 1);
      mesh.faces.col(f++) << upper, lower, lower_next;
      mesh.faces.col(f++) << upper, lower_next, upper_next;
    }
  }
  for (int j = 0; j < kSlices; ++j) {
    mesh.faces.col(f++) << kSouth, ring_vertex(kRings - 1, j + 1), ring_vertex(kRings - 1, j);
  }
  return mesh;
}

TriangleMesh make_torus(double major_radius, double minor_radius, int major_segments,
                        int minor_segments) {
  require_positive(major_radius, "major radius", "torus");
  require_positive(minor_radius, "minor radius", "torus");
  if (minor_radius >= major_radius) {
    std::ostringstream out;
    out << "torus: minor radius " << minor_radius << " must be smaller than major radius "
        << major_radius;
    throw std::invalid_argument(out.str());
  }
  if (major_segments < 3 || minor_segments < 3) {
    throw std::invalid_argument("torus: needs at least 3 segments each way, got " +
                                std::to_string(major_segments) + " x " +
                                std::to_string(minor_segments));
  }
  // Keeps the vertex and face indices well inside int.
  constexpr long long kMaxVertices = 10'000'000;
  if (static_cast<long long>(major_segments) * minor_segments > kMaxVertices) {
    throw std::invalid_argument("torus: " + std::to_string(major_segments) + " x " +
                                std::to_string(minor_segments) + " segments exceed " +
                                std::to_string(kMaxVertices) + " vertices");
  }

  const int m = major_segments;
  const int n = minor_segments;
  const auto vertex = [m, n](int i, int j) { return (i % m) * n + (j % n); };
  TriangleMesh mesh;
  mesh.vertices.resize(3, m * n);
  for (int i = 0; i < m; ++i) {
    const double u = 2.0 * kPi * i / m;
    for (int j = 0; j < n; ++j) {
      const double v = 2.0 * kPi * j / n;
      const double ring = major_radius + minor_radius * std::cos(v);
      mesh.vertices.col(vertex(i, j)) << ring * std::cos(u), ring * std::sin(u),
          minor_radius * std::sin(v);
    }
  }
  // d/du x d/dv of the parametrisation points away from the core circle, so a quad walked
  // (i, j) -> (i + 1, j) -> (i + 1, j + 1) -> (i, j + 1) is wound outward.
  mesh.faces.resize(3, 2 * m * n);
  int f = 0;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      mesh.faces.col(f++) << vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1);
      mesh.faces.col(f++) << vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1);
    }
  }
  return mesh;
}

}  // namespace graspga
