#include "io/mesh_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "io/point_file.h"
#include "temp_dir_test.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const char* const kDuck = "/usr/share/assimp/models/Collada/duck.dae";

class MeshFileTest : public testing::TempDirTest {};

// The cube [0, 1]^3 as 6 outward quads, 4 vertices each (24 in the file, 8 distinct).
const char* const kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

TEST_F(MeshFileTest, LoadsTheDuckInMetres) {
  const TriangleMesh duck = load_mesh(kDuck);
  EXPECT_EQ(duck.faces.cols(), 4212);
  EXPECT_EQ(duck.vertices.cols(), 2399);
  EXPECT_GT(signed_volume(duck), 0.0);  // wound outward
  // The file is in centimetres with <unit meter="0.01">, Y up: about 1.65 x 1.54 x 1.15 m.
  const Eigen::Vector3d low = duck.vertices.rowwise().minCoeff();
  const Eigen::Vector3d high = duck.vertices.rowwise().maxCoeff();
  EXPECT_TRUE(low.isApprox(Eigen::Vector3d(-0.692985, 0.0992937, -0.613282), 1e-5)) << low;
  EXPECT_TRUE(high.isApprox(Eigen::Vector3d(0.961799, 1.6397, 0.539252), 1e-5)) << high;
  EXPECT_TRUE(mesh_file_has_faces(kDuck));
}

TEST_F(MeshFileTest, TriangulatesAndJoinsVertices) {
  const TriangleMesh cube = load_mesh(write("cube.obj", kCubeObj));
  EXPECT_EQ(cube.faces.cols(), 12);
  EXPECT_EQ(cube.vertices.cols(), 8);
  EXPECT_NEAR(surface_area(cube), 6.0, 1e-6);
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-6);
}

TEST_F(MeshFileTest, MergesAllMeshes) {
  const std::string two_objects = std::string("o first\n") + kCubeObj +
                                  "o second\n"
                                  "v 5 0 0\nv 6 0 0\nv 5 1 0\nv 5 0 1\n"
                                  "f 9 11 10\nf 9 10 12\nf 9 12 11\nf 10 11 12\n";
  const TriangleMesh mesh = load_mesh(write("two.obj", two_objects));
  EXPECT_EQ(mesh.faces.cols(), 16);
  EXPECT_NEAR(signed_volume(mesh), 1.0 + 1.0 / 6.0, 1e-6);
}

// One triangle, placed by its node 10 m along x and scaled by <unit meter="0.5">.
TEST_F(MeshFileTest, AppliesColladaNodeTransformsAndUnits) {
  const std::string dae = R"(<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="0.5" name="half"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri"><mesh>
      <source id="pos"><float_array id="pos-array" count="9">0 0 0 1 0 0 0 1 0</float_array>
        <technique_common><accessor source="#pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#verts" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="scene">
    <node id="n"><translate>10 0 0</translate><instance_geometry url="#tri"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
  const TriangleMesh mesh = load_mesh(write("tri.dae", dae));
  ASSERT_EQ(mesh.faces.cols(), 1);
  // assimp turns Z up into its Y up; the x axis and the lengths are what is checked.
  const Eigen::Vector3d low = mesh.vertices.rowwise().minCoeff();
  const Eigen::Vector3d high = mesh.vertices.rowwise().maxCoeff();
  EXPECT_NEAR(low.x(), 5.0, 1e-6);
  EXPECT_NEAR(high.x(), 5.5, 1e-6);
  EXPECT_NEAR(surface_area(mesh), 0.5 * 0.25, 1e-6);
}

TEST_F(MeshFileTest, PointCloudPlyHasNoFaces) {
  PointSet points;
  points.positions = Eigen::Matrix3Xd::Random(3, 10);
  points.normals = Eigen::Matrix3Xd::Zero(3, 10);
  points.normals.row(1).setConstant(-1.0);
  const std::string path = (dir_ / "cloud.ply").string();
  write_ply(path, points);
  // assimp reads what write_ply writes...
  EXPECT_FALSE(mesh_file_has_faces(path));
  // ...and load_mesh says what is missing.
  EXPECT_THAT([&] { load_mesh(path); }, ThrowsMessage<std::invalid_argument>(HasSubstr(
                                            "mesh file '" + path + "' has no triangle faces")));
}

TEST_F(MeshFileTest, RejectsMissingFile) {
  const std::string path = (dir_ / "missing.obj").string();
  EXPECT_THAT([&] { load_mesh(path); }, ThrowsMessage<std::invalid_argument>(
                                            HasSubstr("mesh file '" + path + "' does not exist")));
  EXPECT_THAT([&] { mesh_file_has_faces(path); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("does not exist")));
  EXPECT_THAT([&] { load_mesh(dir_.string()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("is not a regular file")));
}

TEST_F(MeshFileTest, RejectsUnreadableFile) {
  const std::string dae = write("broken.dae", "this is not xml\n");
  EXPECT_THAT([&] { load_mesh(dae); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "cannot read mesh file '" + dae + "': Unable to read file, malformed XML")));
  const std::string garbage = write("noise.stl", "garbage garbage\n");
  EXPECT_THAT([&] { mesh_file_has_faces(garbage); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("cannot read mesh file '" + garbage)));
}

TEST_F(MeshFileTest, RefusesFormatsItDoesNotCheck) {
  const std::string unknown = write("noise.3ds", "garbage garbage\n");
  EXPECT_THAT([&] { load_mesh(unknown); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "mesh file '" + unknown +
                  "': format '.3ds' is not read; graspga reads meshes in .obj, .stl, .ply, .off, "
                  ".dae, .gltf, .glb (convert others, e.g. with 'assimp export IN OUT.obj')")));
  EXPECT_THAT([&] { load_mesh(write("Makefile", "all:\n")); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("has no extension is not read")));
}

TEST_F(MeshFileTest, RefusesHeadersThatDeclareMoreThanTheFileHolds) {
  // assimp would allocate 10^9 vertices (tens of GB) for these few bytes.
  const std::string off =
      write("big.off", "OFF\n1000000000 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT([&] { load_mesh(off); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "OFF file '" + off +
                  "': line 2: declares 1000000000 vertices and 1000000000 faces, more than "
                  "its 54 bytes can hold")));
  const std::string bad = write("bad.off", "OFF\n3 x 0\n");
  EXPECT_THAT([&] { load_mesh(bad); }, ThrowsMessage<std::invalid_argument>(
                                           HasSubstr("line 2: face count 'x' is not a count")));
  const std::string ply =
      write("big.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 500000000\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT([&] { load_mesh(ply); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("PLY file '" + ply + "': element 'face' declares 500000000 rows")));
  const std::string deep = write("deep.gltf", std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_THAT([&] { load_mesh(deep); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("mesh file '" + deep + "': not glTF: its JSON is not an object")));
  const std::string nested =
      write("nested.gltf", "{\"a\": " + std::string(65, '[') + std::string(65, ']') + "}");
  EXPECT_THAT([&] { load_mesh(nested); }, ThrowsMessage<std::invalid_argument>(
                                              HasSubstr("its JSON nests deeper than 64 levels")));
  const std::string glb =
      write("short.glb", std::string("glTF\x02\0\0\0\x20\0\0\0\xff\0\0\0JSON{}", 22));
  EXPECT_THAT([&] { load_mesh(glb); }, ThrowsMessage<std::invalid_argument>(HasSubstr(
                                           "its JSON chunk of 255 bytes is longer than the file")));
  // OFF is read by graspga (assimp's reader reads past its arrays on a face naming a vertex it
  // lacks); each problem names its line.
  const auto expect_off_error = [&](const std::string& content, const std::string& message) {
    const std::string path = write("e.off", content);
    EXPECT_THAT([&] { load_mesh(path); }, ThrowsMessage<std::invalid_argument>(
                                              HasSubstr("OFF file '" + path + "': " + message)))
        << content;
  };
  expect_off_error("OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
                   "line 9: the file ends at face 2 of 4");
  expect_off_error("OFF 4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 9\n",
                   "line 6: face 0 names vertex 9 of 4");
  expect_off_error("OFF 4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n4 0 1 2\n",
                   "line 6: face 0 lists 3 of its 4 corners");
  expect_off_error("OFF 4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 1\n",
                   "line 6: face 0 has 2 corners, fewer than 3");
  expect_off_error("OFF 4 1 0\n0 0 0\n1 nan 0\n0 1 0\n0 0 1\n3 0 1 2\n",
                   "line 3: 'nan' is not a finite number");
  expect_off_error("4OFF\n1 1 0\n", "line 1: expected the keyword OFF");
  // A quad with a colour after it, and colours after a vertex (COFF): both read.
  const TriangleMesh quad =
      load_mesh(write("quad.off",
                      "COFF\n5 3 0\n0 0 0 255 0 0 255\n1 0 0 1 1 1 1\n1 1 0 1 1 1 1\n0 1 0 1 1 1 "
                      "1\n0.5 0.5 1 1 1 1 1\n4 0 3 2 1 0.5 0.5 0.5\n3 0 1 4\n3 1 2 4\n"));
  EXPECT_EQ(quad.faces.cols(), 4);
  // A well-formed OFF reads.
  const std::string tetrahedron = write("tet.off",
                                        "OFF\n# a comment\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                        "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  EXPECT_EQ(load_mesh(tetrahedron).faces.cols(), 4);
}

TEST_F(MeshFileTest, RejectsMeshWithoutFaces) {
  const std::string path = write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_FALSE(mesh_file_has_faces(path));
  EXPECT_THAT([&] { load_mesh(path); }, ThrowsMessage<std::invalid_argument>(HasSubstr(
                                            "mesh file '" + path + "' has no triangle faces")));
}

}  // namespace
}  // namespace graspga
