#pragma once
/// @file
/// Point files: PLY vertices (ascii, binary little or big endian) and text `x y z [nx ny nz]`.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/point_set.h"

namespace graspga {

/// The points of a point file, as the file has them.
struct PointFile {
  Eigen::Matrix3Xd positions;  ///< 3 x N point coordinates.
  Eigen::Matrix3Xd normals;    ///< 3 x N normals as written (not normalized), 3 x 0 if absent.
  bool has_normals = false;    ///< Whether the file gives normals.
  /// What the reader skipped, one sentence each naming the file and line (a PLY header line
  /// that is not a PLY keyword); empty for most files.
  std::vector<std::string> warnings;
};

/// Reads a point file. The format is told by the content, not the name:
/// - PLY (first line `ply`): `format ascii 1.0`, `binary_little_endian 1.0` or
///   `binary_big_endian 1.0`; the `vertex` element must have scalar properties `x y z` and may
///   have `nx ny nz` (all three or none), of any PLY numeric type; other vertex properties are
///   skipped, as are elements other than `vertex` (a mesh's faces too). In ascii every element
///   row must be on one line. A header line whose keyword is not PLY's (Blender 2.4 writes
///   "Created by Blender3D ...") is skipped with a warning, as assimp skips it.
/// - Text otherwise: one point per line, `x y z` or `x y z nx ny nz` separated by spaces or
///   tabs, the same column count on every line; `#` starts a comment, blank lines are skipped.
/// Values are parsed, not checked: NaN, infinities and the number of points are left to
/// validate_positions() / validate_point_set().
/// @throws std::invalid_argument if the file is missing or unreadable, or for any format error;
///         the message names the file and the line (text, PLY header and ascii data) or the
///         element and its index (binary data).
PointFile read_point_file(const std::string& path);

/// As read_point_file(), on the file's bytes; `path` names the file in messages.
PointFile parse_point_file(std::string_view bytes, const std::string& path);

/// The element counts a PLY header declares.
struct PlyCounts {
  std::uint64_t vertices = 0;         ///< Rows of the `vertex` element (0 if absent).
  std::uint64_t faces = 0;            ///< Rows of the `face` element (0 if absent).
  std::vector<std::string> warnings;  ///< Header lines skipped, as in PointFile::warnings.
};

/// Reads a PLY header and checks that the data can hold every element it declares, at the
/// smallest size of its rows, so that no reader (this one or assimp) allocates for rows the
/// file does not have.
/// @throws std::invalid_argument for a header error, or "element 'E' declares N rows, at least
///         B bytes, but the data has only S bytes".
PlyCounts read_ply_counts(const std::string& path);

/// As read_ply_counts(), on the file's bytes (a caller that reads the file once).
PlyCounts parse_ply_counts(std::string_view bytes, const std::string& path);

/// Whether the bytes start with the PLY magic line `ply`.
bool has_ply_magic(std::string_view bytes);

/// Whether the file starts with the PLY magic line `ply`.
/// @throws std::invalid_argument if the file does not exist or cannot be opened.
bool is_ply_file(const std::string& path);

/// Writes `points` as a binary_little_endian PLY with double `x y z nx ny nz` per vertex and
/// no faces; read_point_file() gives back the same bits, and assimp and MeshLab read it.
/// The normals written are the inward ones of the PointSet.
/// @throws std::invalid_argument if validate_point_set() fails (nothing is written then).
/// @throws std::runtime_error if the file cannot be written.
void write_ply(const std::string& path, const PointSet& points);

}  // namespace graspga
