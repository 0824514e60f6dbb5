// Convex hulls with CGAL: convex_hull_3 into a surface mesh, then its triangles.
#include "io/convex_hull.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <stdexcept>
#include <vector>

namespace graspga {

hand::ConvexHull convex_hull(const Eigen::Matrix3Xd& points, const std::string& what) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_3;
  using Mesh = CGAL::Surface_mesh<Point>;
  const auto flat = [&] {
    return std::invalid_argument(what + ": its points are flat (no convex hull of volume)");
  };
  if (points.cols() < 4) throw flat();
  std::vector<Point> input;
  input.reserve(static_cast<std::size_t>(points.cols()));
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    input.emplace_back(points(0, i), points(1, i), points(2, i));
  }
  Mesh mesh;
  CGAL::convex_hull_3(input.begin(), input.end(), mesh);
  hand::ConvexHull hull;
  hull.vertices.resize(3, static_cast<Eigen::Index>(mesh.number_of_vertices()));
  std::vector<Eigen::Index> index(mesh.num_vertices());
  Eigen::Index next = 0;
  for (const auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    hull.vertices.col(next) = Eigen::Vector3d(p.x(), p.y(), p.z());
    index[static_cast<std::size_t>(v)] = next++;
  }
  hull.faces.resize(3, static_cast<Eigen::Index>(mesh.number_of_faces()));
  Eigen::Index face = 0;
  for (const auto f : mesh.faces()) {
    int corner = 0;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (corner < 3)
        hull.faces(corner, face) = static_cast<int>(index[static_cast<std::size_t>(v)]);
      ++corner;
    }
    if (corner != 3) throw flat();  // points on a plane hull to one polygon
    ++face;
  }
  // The volume (sum of the tetrahedra from the origin to each outward face): none if flat.
  double volume = 0.0;
  for (Eigen::Index f = 0; f < hull.faces.cols(); ++f) {
    volume +=
        hull.vertices.col(hull.faces(0, f))
            .dot(hull.vertices.col(hull.faces(1, f)).cross(hull.vertices.col(hull.faces(2, f))));
  }
  const double extent = (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).norm();
  if (hull.faces.cols() < 4 || !(volume / 6.0 > 1e-12 * extent * extent * extent)) throw flat();
  return hull;
}

}  // namespace graspga
