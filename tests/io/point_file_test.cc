#include "io/point_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "temp_dir_test.h"

namespace graspga {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class PointFileTest : public testing::TempDirTest {};

const char* const kAsciiHeader =
    "ply\n"
    "format ascii 1.0\n"
    "comment made by hand\n";

std::string binary_float(float value, bool big_endian) {
  std::uint32_t bits;
  std::memcpy(&bits, &value, 4);
  std::string out;
  for (int i = 0; i < 4; ++i) {
    const int shift = big_endian ? 8 * (3 - i) : 8 * i;
    out.push_back(static_cast<char>((bits >> shift) & 0xFF));
  }
  return out;
}

TEST_F(PointFileTest, ReadsAsciiPlyWithNormals) {
  const std::string path =
      write("a.ply", std::string(kAsciiHeader) +
                         "element vertex 2\n"
                         "property float x\nproperty float y\nproperty float z\n"
                         "property float nx\nproperty float ny\nproperty float nz\n"
                         "end_header\n"
                         "1 2 3 0 0 -1\n"
                         "-0.5 1e-3 +7 0 2 0\n");
  const PointFile file = read_point_file(path);
  ASSERT_TRUE(file.has_normals);
  ASSERT_EQ(file.positions.cols(), 2);
  EXPECT_EQ(file.positions.col(0), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(file.positions.col(1), Eigen::Vector3d(-0.5, 1e-3, 7));
  EXPECT_EQ(file.normals.col(0), Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(file.normals.col(1), Eigen::Vector3d(0, 2, 0));  // as written, not normalized
}

TEST_F(PointFileTest, ReadsAsciiPlyWithoutNormalsSkippingOtherPropertiesAndFaces) {
  const std::string path =
      write("b.ply", std::string(kAsciiHeader) +
                         "element vertex 3\r\n"
                         "property uchar red\n"
                         "property double x\nproperty double y\nproperty double z\n"
                         "property list uchar int extra\n"
                         "element face 1\n"
                         "property list uchar int vertex_indices\n"
                         "end_header\r\n"
                         "255 0 0 0 2 7 8\r\n"
                         "0 1 0 0 0\n"
                         "12 0 1 0 1 5\n"
                         "3 0 1 2\n");
  const PointFile file = read_point_file(path);
  EXPECT_FALSE(file.has_normals);
  EXPECT_EQ(file.normals.cols(), 0);
  ASSERT_EQ(file.positions.cols(), 3);
  EXPECT_EQ(file.positions.col(1), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(file.positions.col(2), Eigen::Vector3d(0, 1, 0));
}

TEST_F(PointFileTest, ReadsBinaryPlyOfEitherByteOrder) {
  for (const bool big_endian : {false, true}) {
    std::string content = std::string("ply\nformat ") +
                          (big_endian ? "binary_big_endian" : "binary_little_endian") +
                          " 1.0\n"
                          "element vertex 2\n"
                          "property float x\nproperty float y\nproperty float z\n"
                          "end_header\n";
    for (const float value : {1.5f, -2.0f, 3.25f, 0.1f, 0.0f, -1e30f}) {
      content += binary_float(value, big_endian);
    }
    const PointFile file = read_point_file(write("c.ply", content));
    ASSERT_EQ(file.positions.cols(), 2);
    EXPECT_FALSE(file.has_normals);
    EXPECT_EQ(file.positions.col(0), Eigen::Vector3d(1.5, -2.0, 3.25));
    EXPECT_EQ(file.positions.col(1), Eigen::Vector3d(0.1f, 0.0, -1e30f));
  }
}

TEST_F(PointFileTest, ReadsTextPoints) {
  const std::string path = write("p.xyz",
                                 "# a comment\n"
                                 "\n"
                                 "1 2 3   # trailing comment\n"
                                 "\t4\t5 6\r\n"
                                 "   \n"
                                 "7 8 9");
  const PointFile file = read_point_file(path);
  EXPECT_FALSE(file.has_normals);
  ASSERT_EQ(file.positions.cols(), 3);
  EXPECT_EQ(file.positions.col(2), Eigen::Vector3d(7, 8, 9));
}

TEST_F(PointFileTest, ReadsTextPointsWithNormals) {
  const PointFile file = read_point_file(write("p.txt", "1 2 3 0 0 1\n4 5 6 0 -3 0\n"));
  ASSERT_TRUE(file.has_normals);
  EXPECT_EQ(file.normals.col(1), Eigen::Vector3d(0, -3, 0));
}

TEST_F(PointFileTest, ParsesNanWithoutJudgingIt) {
  const PointFile file = read_point_file(write("n.xyz", "1 nan 3\ninf 0 0\n"));
  EXPECT_TRUE(std::isnan(file.positions(1, 0)));
  EXPECT_TRUE(std::isinf(file.positions(0, 1)));
}

TEST_F(PointFileTest, EmptyTextFileHasNoPoints) {
  const PointFile file = read_point_file(write("e.xyz", "# nothing\n"));
  EXPECT_EQ(file.positions.cols(), 0);
  EXPECT_FALSE(file.has_normals);
}

TEST_F(PointFileTest, WritePlyRoundTripsBitExact) {
  PointSet points;
  points.positions.resize(3, 5);
  points.positions << 0.1, -0.0, std::numeric_limits<double>::denorm_min(), 1e300,
      -3.14159265358979, std::numeric_limits<double>::max(), 2.0 / 3.0, -1e-300, 12345.678, 0.0,  //
      std::nextafter(1.0, 2.0), -7.0, 1.0 / 7.0, 5e-324, 42.0;
  points.normals.resize(3, 5);
  points.normals << 0.6, 0.0, 1.0 / std::sqrt(3.0), -0.48, 0.0,  //
      0.8, -1.0, 1.0 / std::sqrt(3.0), 0.6, 0.0,                 //
      0.0, 0.0, 1.0 / std::sqrt(3.0), 0.64, -1.0;
  const std::string path = (dir_ / "round.ply").string();
  write_ply(path, points);
  const PointFile file = read_point_file(path);
  ASSERT_TRUE(file.has_normals);
  ASSERT_EQ(file.positions.cols(), 5);
  EXPECT_EQ(std::memcmp(file.positions.data(), points.positions.data(), 15 * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(file.normals.data(), points.normals.data(), 15 * sizeof(double)), 0);
  EXPECT_TRUE(std::signbit(file.positions(0, 1)));  // -0.0 kept
  EXPECT_TRUE(is_ply_file(path));
}

TEST_F(PointFileTest, WritePlyRejectsInvalidPointSetAndWritesNothing) {
  PointSet points;
  points.positions = Eigen::Matrix3Xd::Zero(3, 4);
  points.positions.leftCols(3).setIdentity();
  points.normals = Eigen::Matrix3Xd::Zero(3, 4);
  points.normals.row(2).setOnes();
  points.positions(0, 1) = std::numeric_limits<double>::quiet_NaN();
  const std::string path = (dir_ / "bad.ply").string();
  EXPECT_THAT([&] { write_ply(path, points); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "point set for PLY file '" + path + "': position of point 1 is not finite")));
  EXPECT_FALSE(std::filesystem::exists(path));
  points.positions(0, 1) = 0.0;
  points.normals(2, 3) = 0.0;
  EXPECT_THAT([&] { write_ply(path, points); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("normal of point 3 is zero")));
}

TEST_F(PointFileTest, WritePlyReportsUnwritablePath) {
  PointSet points;
  points.positions = Eigen::Matrix3Xd::Zero(3, 4);
  points.positions.leftCols(3).setIdentity();
  points.normals = Eigen::Matrix3Xd::Zero(3, 4);
  points.normals.row(0).setOnes();
  const std::string path = (dir_ / "no_such_dir" / "x.ply").string();
  EXPECT_THAT([&] { write_ply(path, points); },
              ThrowsMessage<std::runtime_error>(HasSubstr("cannot write PLY file '" + path + "'")));
}

TEST_F(PointFileTest, RejectsMissingFile) {
  const std::string path = (dir_ / "missing.ply").string();
  EXPECT_THAT(
      [&] { read_point_file(path); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("point file '" + path + "' does not exist")));
  EXPECT_THAT([&] { is_ply_file(path); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("does not exist")));
  EXPECT_THAT([&] { read_point_file(dir_.string()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("is not a regular file")));
}

TEST_F(PointFileTest, RejectsBadTextLines) {
  EXPECT_THAT([&] { read_point_file(write("a.xyz", "1 2 3\n\n1 2 3 4\n")); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("line 3: expected 3 values (x y z) or 6 (x y z nx ny nz), found 4")));
  EXPECT_THAT(
      [&] { read_point_file(write("b.xyz", "# x y z\n1 2 3\n1 2 3 0 0 1\n")); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("line 3: has 6 values but line 2 has 3")));
  EXPECT_THAT([&] { read_point_file(write("c.xyz", "1 2 3\n1 2,5 3\n")); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("line 2: '2,5' is not a number")));
  const std::string path = write("d.xyz", "1 2 x\n");
  EXPECT_THAT([&] { read_point_file(path); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("point file '" + path + "': line 1")));
}

TEST_F(PointFileTest, RejectsBadPlyHeaders) {
  const std::string vertex_xyz =
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  const auto expect_error = [&](const std::string& content, const std::string& message) {
    const std::string path = write("h.ply", content);
    EXPECT_THAT(
        [&] { read_point_file(path); },
        ThrowsMessage<std::invalid_argument>(HasSubstr("PLY file '" + path + "': " + message)))
        << content;
  };
  expect_error("ply\nformat ascii 1.0\n" + vertex_xyz, "header has no end_header line");
  expect_error("ply\n" + vertex_xyz + "end_header\n0 0 0\n", "header has no format line");
  expect_error("ply\nformat binary_middle_endian 1.0\n" + vertex_xyz + "end_header\n",
               "line 2: unknown format 'binary_middle_endian'");
  expect_error("ply\nformat ascii 2.0\n", "line 2: expected 'format <ascii|binary_little_endian|");
  expect_error("ply\nformat ascii 1.0\nelement face 0\nend_header\n",
               "header has no vertex element");
  expect_error(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "end_header\n0 0\n",
      "vertex element has no property 'z'");
  expect_error("ply\nformat ascii 1.0\n" + vertex_xyz + "property float nx\nend_header\n0 0 0 1\n",
               "vertex element has only some of the normal properties nx, ny, nz");
  expect_error(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\n"
      "property float y\nproperty float z\nend_header\n1 0 0 0\n",
      "vertex property 'x' is a list, expected a scalar");
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n",
               "line 4: unknown property type 'float128'");
  expect_error("ply\nformat ascii 1.0\nelement vertex -3\n", "line 3: bad element count '-3'");
  expect_error("ply\nformat ascii 1.0\nproperty float x\n", "line 3: property before any element");
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\n",
               "line 5: second property 'x' in element 'vertex'");
  expect_error(
      "ply\nformat ascii 1.0\nelement vertex 100\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n",
      "element 'vertex' declares 100 rows, at least 600 bytes, but the data has only 6 bytes");
}

// A header line whose keyword is not PLY's is skipped with a warning (Blender 2.4's exporter
// writes "Created by Blender3D 247 ..."), as assimp skips it; it declares nothing, so every
// bound of the size check holds as before.
TEST_F(PointFileTest, SkipsHeaderLinesThatAreNoPlyKeywordWithAWarning) {
  const std::string path =
      write("blender.ply",
            "ply\nformat ascii 1.0\nCreated by Blender3D 247 - www.blender.org, source file: \n"
            "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nfrobnicate 3\n"
            "end_header\n1 2 3\n");
  const PointFile file = read_point_file(path);
  ASSERT_EQ(file.positions.cols(), 1);
  EXPECT_EQ(file.positions(2, 0), 3.0);
  const std::string what = "PLY file '" + path + "': ";
  EXPECT_THAT(file.warnings,
              ElementsAre(what + "line 3: skipped the header line 'Created by Blender3D 247 - "
                                 "www.blender.org, source file: ' (unknown keyword 'Created')",
                          what + "line 8: skipped the header line 'frobnicate 3' (unknown "
                                 "keyword 'frobnicate')"));
  EXPECT_THAT(read_ply_counts(path).warnings,
              ElementsAre(HasSubstr("line 3: skipped"), HasSubstr("line 8: skipped")));

  const std::string short_data =
      write("short.ply",
            "ply\nformat ascii 1.0\nCreated by somebody\nelement vertex 100\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n0 0 0\n");
  const std::string declares =
      "element 'vertex' declares 100 rows, at least 600 bytes, but the data has only 6 bytes";
  EXPECT_THAT([&] { read_point_file(short_data); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(declares)));
  EXPECT_THAT([&] { read_ply_counts(short_data); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(declares)));
  // Keywords PLY has keep their strict checks.
  const std::string bad_element = write("bad.ply", "ply\nformat ascii 1.0\nelement vertex\n");
  EXPECT_THAT(
      [&] { read_point_file(bad_element); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("line 3: expected 'element <name> <count>'")));
}

TEST_F(PointFileTest, RejectsBadAsciiPlyData) {
  const std::string header = std::string(kAsciiHeader) +
                             "element vertex 3\n"
                             "property float x\nproperty float y\nproperty float z\n"
                             "property int flags\n"
                             "end_header\n";
  const auto expect_error = [&](const std::string& data, const std::string& message) {
    const std::string path = write("d.ply", header + data);
    EXPECT_THAT(
        [&] { read_point_file(path); },
        ThrowsMessage<std::invalid_argument>(HasSubstr("PLY file '" + path + "': " + message)))
        << data;
  };
  // The header takes lines 1 to 9; vertex 0 is on line 10.
  expect_error("0.0 0.0 0.0 1\n1.0 1.0\n2 2 2 2\n",
               "line 11 (vertex 1): too few values: missing 'z'");
  expect_error("0 0 0 1\n1 1 1 1\n2 2 2 2 2\n", "line 12 (vertex 2): expected 4 values, found 5");
  expect_error("0 0 zero 1\n1 1 1 1\n2 2 2 2\n",
               "line 10 (vertex 0): 'zero' is not a number for 'z'");
  expect_error("0 0 0 1.5\n1 1 1 1\n2 2 2 2\n",
               "line 10 (vertex 0): '1.5' is not an integer for 'flags'");
  expect_error("0.0 0.0 0.0 1\n1.0 1.0 1.0 1\n", "data ends before vertex 2 of 3");
  // 3 rows of 4 values take at least 3 x 4 x 2 bytes ("0 " each).
  expect_error(
      "0 0 0 1\n1 1 1 1\n",
      "element 'vertex' declares 3 rows, at least 24 bytes, but the data has only 16 bytes");
}

TEST_F(PointFileTest, RejectsBinaryPlyThatCannotHoldWhatItDeclares) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n";
  std::string content = header + "end_header\n";
  for (int i = 0; i < 7; ++i) content += binary_float(1.0f, false);  // 2 and a third vertices
  std::string path = write("t.ply", content);
  EXPECT_THAT([&] { read_point_file(path); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "PLY file '" + path +
                  "': element 'vertex' declares 3 rows, at least 36 bytes, but the data has "
                  "only 28 bytes")));
  // A count that overflows any size is refused before anything is allocated for it.
  path = write("huge.ply",
               "ply\nformat binary_big_endian 1.0\nelement vertex 9223372036854775807\n"
               "property double x\nproperty double y\nproperty double z\nend_header\n");
  EXPECT_THAT([&] { read_point_file(path); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "element 'vertex' declares 9223372036854775807 rows, at least more than 2^64 "
                  "bytes, but the data has only 0 bytes")));
  // Lists may be empty, so their items are checked as they are read.
  content = header + "property list uchar int ids\nend_header\n";
  for (int v = 0; v < 3; ++v) {
    for (int d = 0; d < 3; ++d) content += binary_float(1.0f, false);
    content.push_back(static_cast<char>(v == 2 ? 200 : 0));
  }
  path = write("list.ply", content);
  EXPECT_THAT([&] { read_point_file(path); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("PLY file '" + path + "': data ends inside vertex 2 of 3")));
}

TEST_F(PointFileTest, SkipsBinaryElementsWithoutPropertiesHoweverMany) {
  std::string content =
      "ply\nformat binary_little_endian 1.0\nelement nothing 9223372036854775807\n"
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (int d = 0; d < 3; ++d) content += binary_float(2.0f, false);
  const PointFile file = read_point_file(write("empty-rows.ply", content));
  ASSERT_EQ(file.positions.cols(), 1);
  EXPECT_EQ(file.positions.col(0), Eigen::Vector3d(2, 2, 2));
}

TEST_F(PointFileTest, CountsPlyElementsAndChecksThatFacesFit) {
  const std::string vertices =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\n";
  const std::string rows = "0 0 0\n1 0 0\n0 1 0\n";
  const PlyCounts counts = read_ply_counts(
      write("mesh.ply", vertices +
                            "element face 1\nproperty list uchar int vertex_indices\n"
                            "end_header\n" +
                            rows + "3 0 1 2\n"));
  EXPECT_EQ(counts.vertices, 3u);
  EXPECT_EQ(counts.faces, 1u);
  const std::string path =
      write("faces.ply", vertices +
                             "element face 4000000000\n"
                             "property list uchar int vertex_indices\nend_header\n" +
                             rows + "3 0 1 2\n");
  EXPECT_THAT([&] { read_ply_counts(path); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "element 'face' declares 4000000000 rows, at least 8000000018 bytes, but the "
                  "data has only 26 bytes")));
  // A header without elements counts nothing (the mesh fuzzer's smoke found its check reading
  // before the start of the element list).
  const PlyCounts none =
      read_ply_counts(write("none.ply", "ply\nformat ascii 1.0\nend_header\n0 0 0\n"));
  EXPECT_EQ(none.vertices, 0u);
  EXPECT_EQ(none.faces, 0u);
}

TEST_F(PointFileTest, TellsPlyFromOtherFiles) {
  EXPECT_TRUE(is_ply_file(write("a.dat", "ply\r\nformat ascii 1.0\n")));
  EXPECT_FALSE(is_ply_file(write("b.ply", "plywood 1 2\n")));
  EXPECT_FALSE(is_ply_file(write("c.xyz", "1 2 3\n")));
}

}  // namespace
}  // namespace graspga
