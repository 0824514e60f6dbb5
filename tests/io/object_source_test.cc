#include "io/object_source.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "io/builtin_meshes.h"
#include "io/mesh_file.h"
#include "io/point_file.h"
#include "temp_dir_test.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const char* const kDuck = "/usr/share/assimp/models/Collada/duck.dae";

class ObjectSourceTest : public testing::TempDirTest {};

// Generalized winding number of `mesh` around `q` (sum of the faces' signed solid angles over
// 4 pi, van Oosterom & Strackee): +-1 inside a closed mesh, 0 outside, whatever the winding's
// sign; it needs neither the signed volume nor a ray.
double winding_number(const TriangleMesh& mesh, const Eigen::Vector3d& q) {
  double solid_angle = 0.0;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)) - q;
    const Eigen::Vector3d b = mesh.vertices.col(mesh.faces(1, f)) - q;
    const Eigen::Vector3d c = mesh.vertices.col(mesh.faces(2, f)) - q;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    solid_angle += 2.0 * std::atan2(a.dot(b.cross(c)),
                                    la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return solid_angle / (4.0 * M_PI);
}

void expect_unit_normals(const PointSet& points) {
  for (Eigen::Index i = 0; i < points.size(); ++i) {
    EXPECT_NEAR(points.normals.col(i).norm(), 1.0, 1e-9) << i;
  }
}

TEST_F(ObjectSourceTest, BuiltinNames) {
  EXPECT_THAT(builtin_object_names(), ElementsAre("duck", "ellipsoid42", "torus"));
}

// A sample moved a little along its normal must be inside the duck, moved against it outside.
TEST_F(ObjectSourceTest, DuckNormalsPointIntoTheDuck) {
  Random rng(1);
  const LoadedObject duck = load_object("duck", 400, rng);
  EXPECT_EQ(duck.name, "duck");
  EXPECT_EQ(duck.source, "builtin:duck");
  EXPECT_EQ(duck.normals_origin, "mesh faces");
  ASSERT_EQ(duck.points.size(), 400);
  expect_unit_normals(duck.points);

  const TriangleMesh mesh = load_mesh(kDuck);
  const double step =
      1e-3 * (mesh.vertices.rowwise().maxCoeff() - mesh.vertices.rowwise().minCoeff()).norm();
  int inward = 0;
  for (Eigen::Index i = 0; i < duck.points.size(); ++i) {
    const Eigen::Vector3d p = duck.points.positions.col(i);
    const Eigen::Vector3d n = duck.points.normals.col(i);
    inward += std::abs(winding_number(mesh, p + step * n)) > 0.5 &&
              std::abs(winding_number(mesh, p - step * n)) < 0.5;
  }
  // Thin parts thinner than `step` could fail, hence "most"; the duck has none.
  EXPECT_GE(inward, 396) << inward << " of 400";
}

TEST_F(ObjectSourceTest, AnalyticBuiltinsAreSampled) {
  Random rng(2);
  const LoadedObject ellipsoid = load_object("ellipsoid42", 50, rng);
  EXPECT_EQ(ellipsoid.source, "builtin:ellipsoid42");
  EXPECT_EQ(ellipsoid.points.size(), 50);
  const LoadedObject torus = load_object("torus", 60, rng);
  EXPECT_EQ(torus.name, "torus");
  EXPECT_EQ(torus.points.size(), 60);
  EXPECT_EQ(torus.normals_origin, "mesh faces");
  expect_unit_normals(torus.points);
}

TEST_F(ObjectSourceTest, SameSeedSameObject) {
  Random a(77);
  Random b(77);
  EXPECT_EQ(load_object("torus", 100, a).points.positions,
            load_object("torus", 100, b).points.positions);
}

TEST_F(ObjectSourceTest, MeshFileIsSampled) {
  // The unit cube wound inward: normals still point in, and the flip is reported.
  const std::string path =
      write("box.obj",
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
            "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n");
  Random rng(3);
  const LoadedObject box = load_object(path, 200, rng);
  EXPECT_EQ(box.name, "box");
  EXPECT_EQ(box.source, "mesh:" + path);
  EXPECT_EQ(box.normals_origin, "mesh faces (winding flipped)");
  ASSERT_EQ(box.points.size(), 200);
  for (Eigen::Index i = 0; i < box.points.size(); ++i) {
    EXPECT_GT(
        box.points.normals.col(i).dot(Eigen::Vector3d::Constant(0.5) - box.points.positions.col(i)),
        0.0);
  }
}

TEST_F(ObjectSourceTest, PlyWithFacesIsAMesh) {
  const std::string path = write("tet.ply",
                                 "ply\nformat ascii 1.0\nelement vertex 4\n"
                                 "property float x\nproperty float y\nproperty float z\n"
                                 "element face 4\nproperty list uchar int vertex_indices\n"
                                 "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                 "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  Random rng(4);
  const LoadedObject tet = load_object(path, 30, rng);
  EXPECT_EQ(tet.source, "mesh:" + path);
  EXPECT_EQ(tet.points.size(), 30);
}

TEST_F(ObjectSourceTest, PlyPointCloudIsUsedAsItIs) {
  PointSet cloud = testing::sphere_points(40, 5);
  const std::string path = (dir_ / "cloud.ply").string();
  write_ply(path, cloud);
  Random rng(5);
  const LoadedObject object = load_object(path, 1000, rng);  // count ignored
  EXPECT_EQ(object.name, "cloud");
  EXPECT_EQ(object.source, "points:" + path);
  EXPECT_EQ(object.normals_origin, "file");
  EXPECT_EQ(object.points.positions, cloud.positions);
  EXPECT_TRUE(object.points.normals.isApprox(cloud.normals, 1e-15));
}

TEST_F(ObjectSourceTest, OutwardFileNormalsAreFlippedInward) {
  PointSet cloud = testing::sphere_points(40, 9);
  PointSet outward = cloud;
  outward.normals = -cloud.normals;
  outward.normals.col(3) = cloud.normals.col(3);  // one stray normal does not change the verdict
  const std::string path = (dir_ / "outward.ply").string();
  write_ply(path, outward);
  Random rng(9);
  const LoadedObject object = load_object(path, 10, rng);
  EXPECT_EQ(object.normals_origin, "file (outward; flipped inward)");
  EXPECT_TRUE(object.points.normals.col(0).isApprox(cloud.normals.col(0), 1e-15));
  EXPECT_TRUE(object.points.normals.col(3).isApprox(-cloud.normals.col(3), 1e-15));
}

TEST_F(ObjectSourceTest, MissingNormalsAreEstimatedInward) {
  const PointSet sphere = testing::sphere_points(600, 6);
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 600\n"
      "property double x\nproperty double y\nproperty double z\nend_header\n";
  std::string xyz = "# x y z\n";
  for (Eigen::Index i = 0; i < sphere.size(); ++i) {
    char line[128];
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", sphere.positions(0, i),
                  sphere.positions(1, i), sphere.positions(2, i));
    ply += line;
    xyz += line;
  }
  for (const std::string& path : {write("sphere.ply", ply), write("sphere.xyz", xyz)}) {
    Random rng(6);
    const LoadedObject object = load_object(path, 10, rng);
    EXPECT_EQ(object.source, "points:" + path);
    EXPECT_EQ(object.normals_origin, "estimated (PCA + MST orientation, inward)");
    ASSERT_EQ(object.points.size(), 600);
    Eigen::Index inward = 0;
    for (Eigen::Index i = 0; i < 600; ++i)
      inward += object.points.normals.col(i).dot(sphere.normals.col(i)) > 0.9;
    EXPECT_GE(inward, 594) << path;
  }
}

TEST_F(ObjectSourceTest, TextNormalsAreNormalized) {
  const std::string path =
      write("pts.txt", "1 0 0 -2 0 0\n0 1 0 0 -3 0\n0 0 1 0 0 -0.5\n-1 0 0 4 0 0\n");
  Random rng(7);
  const LoadedObject object = load_object(path, 10, rng);
  EXPECT_EQ(object.normals_origin, "file");
  EXPECT_EQ(object.points.normals.col(1), Eigen::Vector3d(0, -1, 0));
  EXPECT_EQ(object.points.normals.col(3), Eigen::Vector3d(1, 0, 0));
}

TEST_F(ObjectSourceTest, SurfaceOfABuiltinIsTheMeshItsPointsLieOn) {
  for (const std::string& name : builtin_object_names()) {
    const std::optional<TriangleMesh> surface = load_object_surface("builtin:" + name);
    ASSERT_TRUE(surface.has_value()) << name;
    EXPECT_GE(surface->faces.cols(), 42) << name;  // ellipsoid42 has 42
    // Every sampled point lies on one of the surface's triangles: the same frame and units.
    Random rng(6);
    const LoadedObject object = load_object(name, 50, rng);
    for (Eigen::Index i = 0; i < object.points.size(); ++i) {
      const Eigen::Vector3d p = object.points.positions.col(i);
      double nearest = INFINITY;
      for (Eigen::Index f = 0; f < surface->faces.cols(); ++f) {
        const Eigen::Vector3d a = surface->vertices.col(surface->faces(0, f));
        const Eigen::Vector3d b = surface->vertices.col(surface->faces(1, f));
        const Eigen::Vector3d c = surface->vertices.col(surface->faces(2, f));
        const Eigen::Vector3d n = (b - a).cross(c - a);
        if (n.norm() == 0.0) continue;
        // Inside the triangle's prism: the barycentric signs agree.
        const bool inside = (b - a).cross(p - a).dot(n) >= -1e-12 &&
                            (c - b).cross(p - b).dot(n) >= -1e-12 &&
                            (a - c).cross(p - c).dot(n) >= -1e-12;
        if (inside) nearest = std::min(nearest, std::abs(n.normalized().dot(p - a)));
      }
      EXPECT_LT(nearest, 1e-9) << name << " point " << i;
    }
  }
}

TEST_F(ObjectSourceTest, SurfaceOfAMeshFileAndNoneOfAPointFile) {
  const std::string mesh = write("tet.obj",
                                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                 "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  Random rng(7);
  const LoadedObject tet = load_object(mesh, 20, rng);
  const std::optional<TriangleMesh> surface = load_object_surface(tet.source);
  ASSERT_TRUE(surface.has_value());
  EXPECT_EQ(surface->faces.cols(), 4);
  EXPECT_EQ(surface->vertices.cols(), 4);

  const std::string cloud = (dir_ / "cloud.ply").string();
  write_ply(cloud, testing::sphere_points(40, 5));
  EXPECT_FALSE(load_object_surface(load_object(cloud, 0, rng).source).has_value());
}

TEST_F(ObjectSourceTest, SurfaceRejectsAnUnknownSource) {
  EXPECT_THAT([] { load_object_surface("builtin:teapot"); },
              ThrowsMessage<std::invalid_argument>(
                  "object source 'builtin:teapot': no built-in object 'teapot' "
                  "(duck, ellipsoid42, torus)"));
  EXPECT_THAT([] { load_object_surface("/tmp/x.obj"); },
              ThrowsMessage<std::invalid_argument>(
                  "object source '/tmp/x.obj': expected builtin:NAME, mesh:PATH or points:PATH"));
  EXPECT_THAT([this] { load_object_surface("mesh:" + (dir_ / "gone.obj").string()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("gone.obj")));
}

TEST_F(ObjectSourceTest, RejectsUnknownName) {
  Random rng(8);
  EXPECT_THAT(
      [&] { load_object("teapot", 10, rng); },
      ThrowsMessage<std::invalid_argument>(HasSubstr(
          "unknown object 'teapot': not a built-in (duck, ellipsoid42, torus) and no such file")));
}

// How many times `path` is opened, by this process or any child, while `load` runs: the
// kernel's own count (inotify), whatever opens the file.
int opens_during(const std::string& path, const std::function<void()>& load) {
  const int watch = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (watch < 0 || ::inotify_add_watch(watch, path.c_str(), IN_OPEN) < 0) {
    ADD_FAILURE() << "inotify on " << path;
    return -1;
  }
  load();
  int opens = 0;
  alignas(inotify_event) char buffer[4096];
  for (ssize_t length; (length = ::read(watch, buffer, sizeof buffer)) > 0;) {
    for (char* at = buffer; at < buffer + length;) {
      const auto* event = reinterpret_cast<const inotify_event*>(at);
      opens += (event->mask & IN_OPEN) != 0;
      at += sizeof(inotify_event) + event->len;
    }
  }
  ::close(watch);
  return opens;
}

// A load reads its file once: every check (the PLY header's sizes, glTF's JSON), the choice
// between points and mesh, and assimp's reader (which opens a file to see that it exists, to
// let each importer peek, then to read it) work on the same bytes. Copies are watched, so that
// other tests reading the same models at the same time do not count.
TEST_F(ObjectSourceTest, OpensTheFileOncePerLoad) {
  const std::string models = "/usr/share/assimp/models/";
  const std::string text = write("points.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n");
  struct Case {
    std::string source;  // a model to copy, or empty for `text`
    std::string name;
  };
  const std::vector<Case> cases = {
      {models + "Collada/duck.dae", "duck.dae"},
      {models + "OBJ/spider.obj", "spider.obj"},
      {models + "STL/Wuson.stl", "Wuson.stl"},
      {models + "PLY/Wuson.ply", "Wuson.ply"},
      {models + "PLY/cube_binary.ply", "cube_binary.ply"},
      {models + "PLY/points.ply", "points.ply"},
      {models + "OFF/Wuson.off", "Wuson.off"},
      {models + "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", "BoxTextured.glb"},
      {"", "points.xyz"},
  };
  for (const Case& c : cases) {
    const std::string path = (dir_ / c.name).string();
    if (!c.source.empty()) std::filesystem::copy_file(c.source, path);
    Random rng(3);
    std::optional<LoadedObject> object;
    EXPECT_EQ(opens_during(path, [&] { object = load_object(path, 300, rng); }), 1) << c.name;
    ASSERT_TRUE(object.has_value()) << c.name;
    EXPECT_GE(object->points.size(), 4) << c.name;
  }
  EXPECT_EQ(opens_during(text, [&] { read_mesh_file((dir_ / "duck.dae").string()); }), 0);
  EXPECT_EQ(opens_during((dir_ / "duck.dae").string(),
                         [&] { read_mesh_file((dir_ / "duck.dae").string()); }),
            1);
}

// Blender 2.4's PLY exporter writes a header line "Created by Blender3D 247 ...": the mesh
// loads, with the line named in a warning.
TEST_F(ObjectSourceTest, LoadsBlendersWusonPlyWithAWarning) {
  const std::string path = "/usr/share/assimp/models/PLY/Wuson.ply";
  Random rng(5);
  const LoadedObject object = load_object(path, 500, rng);
  EXPECT_EQ(object.points.size(), 500);
  EXPECT_EQ(object.source, "mesh:" + path);
  EXPECT_THAT(object.warnings,
              ElementsAre("PLY file '" + path +
                          "': line 3: skipped the header line 'Created by Blender3D 247 - "
                          "www.blender.org, source file: ' (unknown keyword 'Created')"));
}

// The built-in duck's mesh is embedded when graspga is built: the same bits as the file read
// now, so its samples (and every grasp planned on them) are those of the file.
TEST_F(ObjectSourceTest, TheEmbeddedDuckIsTheFilesMeshToTheBit) {
  const TriangleMesh file = load_mesh(kDuck);
  const TriangleMesh embedded = builtin_duck_mesh();
  ASSERT_EQ(embedded.vertices.cols(), file.vertices.cols());
  ASSERT_EQ(embedded.faces.cols(), file.faces.cols());
  EXPECT_TRUE((embedded.vertices.array() == file.vertices.array()).all());
  EXPECT_TRUE((embedded.faces.array() == file.faces.array()).all());
  const auto surface = load_object_surface("builtin:duck");
  ASSERT_TRUE(surface.has_value());
  EXPECT_TRUE((surface->vertices.array() == file.vertices.array()).all());
}

TEST_F(ObjectSourceTest, RejectsMissingFile) {
  Random rng(8);
  const std::string path = (dir_ / "missing.obj").string();
  EXPECT_THAT([&] { load_object(path, 10, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown object '" + path + "'")));
  EXPECT_THAT([&] { load_object(dir_.string(), 10, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("is not a regular file")));
}

TEST_F(ObjectSourceTest, RejectsUnreadableFile) {
  Random rng(8);
  const std::string path = write("broken.dae", "<COLLADA><unclosed>\n");
  EXPECT_THAT(
      [&] { load_object(path, 10, rng); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("cannot read mesh file '" + path + "'")));
}

TEST_F(ObjectSourceTest, RejectsEmptyMesh) {
  Random rng(8);
  const std::string path = write("empty.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n");
  EXPECT_THAT([&] { load_object(path, 10, rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("mesh file '" + path + "' has no triangle faces")));
}

TEST_F(ObjectSourceTest, RejectsZeroAreaMesh) {
  Random rng(8);
  const std::string path = write("line.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 3 2 1\n");
  EXPECT_THAT([&] { load_object(path, 10, rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("object file '" + path + "': has zero surface area")));
  const std::string flat = write("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_THAT([&] { load_object(flat, 10, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("cannot tell inward from outward")));
}

TEST_F(ObjectSourceTest, RejectsTooFewPoints) {
  Random rng(8);
  EXPECT_THAT([&] { load_object("duck", 3, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "object 'duck': cannot sample 3 points; a 4-finger grasp needs at least 4")));
  const std::string path = write("three.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_THAT([&] { load_object(path, 10, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "object file '" + path + "': has 3 points; a 4-finger grasp needs at least 4")));
}

TEST_F(ObjectSourceTest, RejectsNonFinitePoint) {
  Random rng(8);
  const std::string path = write("nan.xyz", "0 0 0\n1 nan 0\n0 1 0\n0 0 1\n");
  EXPECT_THAT([&] { load_object(path, 10, rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("object file '" + path + "': position of point 1 is not finite")));
}

TEST_F(ObjectSourceTest, RejectsDuplicatePoints) {
  Random rng(8);
  // Without normals too: the duplicate is named before normals are estimated.
  const std::string path = write("twice.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0\n");
  EXPECT_THAT([&] { load_object(path, 10, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "object file '" + path +
                  "': point 4 duplicates point 1 at (1, 0, 0); remove duplicate points")));
}

TEST_F(ObjectSourceTest, RejectsZeroNormal) {
  Random rng(8);
  const std::string path =
      write("zero.xyz", "0 0 0 1 0 0\n1 0 0 0 1 0\n0 1 0 0 0 0\n0 0 1 0 0 1\n");
  EXPECT_THAT([&] { load_object(path, 10, rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("object file '" + path + "': normal of point 2 is zero")));
}

}  // namespace
}  // namespace graspga
