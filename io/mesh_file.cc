#include "io/mesh_file.h"

#include <assimp/DefaultIOSystem.h>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "io/child_process.h"
#include "io/file_bytes.h"
#include "io/point_file.h"

namespace graspga {
namespace {

std::string quoted(const std::string& path) { return "mesh file '" + path + "'"; }

// The formats graspga hands to assimp: their readers are checked (tests, fuzzing) not to
// allocate for what a file declares but does not hold, once the headers below are checked.
const std::array<std::string_view, 7> kMeshExtensions = {".obj", ".stl",  ".ply", ".off",
                                                         ".dae", ".gltf", ".glb"};

std::string lowercase_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::string mesh_extension_list() {
  std::string list;
  for (const std::string_view extension : kMeshExtensions) {
    list += (list.empty() ? "" : ", ") + std::string(extension);
  }
  return list;
}

// OFF is read here, not by assimp: its OFF reader allocates the header's counts before reading
// a row and reads past its arrays on a face that names a vertex it does not have.
// Line by line: the keyword ((ST)(C)(N)OFF; the counts may follow it on its line), the counts
// "V F E", V vertex lines (x y z first; colours, normals and texture coordinates after them
// are skipped), F face lines "K i1 ... iK" (a colour may follow). Faces are fan-triangulated.
TriangleMesh read_off(const std::string& text, const std::string& path) {
  const std::string what = "OFF file '" + path + "'";
  std::istringstream lines(text);
  std::size_t number = 0;
  // The words of the next line that has any ('#' starts a comment), or none at the end.
  const auto next_words = [&]() {
    std::vector<std::string> words;
    std::string line;
    while (words.empty() && std::getline(lines, line)) {
      ++number;
      if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      std::istringstream split(line);
      for (std::string word; split >> word;) words.push_back(word);
    }
    return words;
  };
  const auto fail = [&](const std::string& problem) -> void {
    throw std::invalid_argument(what + ": line " + std::to_string(number) + ": " + problem);
  };
  const auto count = [&](const std::string& word, const char* name) {
    std::size_t used = 0;
    unsigned long long value = 0;
    try {
      value = std::stoull(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size() || word[0] == '-')
      fail(std::string(name) + " '" + word + "' is not a count");
    return value;
  };
  const auto real = [&](const std::string& word) {
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size() || !std::isfinite(value)) fail("'" + word + "' is not a finite number");
    return value;
  };
  std::vector<std::string> words = next_words();
  static const std::array<std::string_view, 8> kKeywords = {"OFF",   "COFF",   "NOFF",   "CNOFF",
                                                            "STOFF", "STCOFF", "STNOFF", "STCNOFF"};
  if (words.empty() || std::find(kKeywords.begin(), kKeywords.end(), words[0]) == kKeywords.end()) {
    fail("expected the keyword OFF (or COFF, NOFF, CNOFF, ST...), got '" +
         (words.empty() ? std::string() : words[0]) + "'");
  }
  words.erase(words.begin());
  if (words.empty()) words = next_words();
  if (words.size() < 2) fail("expected the counts 'vertices faces [edges]'");
  const unsigned long long vertex_count = count(words[0], "vertex count");
  const unsigned long long face_count = count(words[1], "face count");
  // Refused before anything is allocated for them: a vertex line takes 6 bytes, a face 2.
  const auto size = static_cast<unsigned long long>(text.size());
  if (vertex_count > size / 6 || face_count > size / 2 ||
      vertex_count * 6 + face_count * 2 > size) {
    fail("declares " + std::to_string(vertex_count) + " vertices and " +
         std::to_string(face_count) + " faces, more than its " + std::to_string(text.size()) +
         " bytes can hold");
  }
  TriangleMesh mesh;
  mesh.vertices.resize(3, static_cast<Eigen::Index>(vertex_count));
  for (unsigned long long v = 0; v < vertex_count; ++v) {
    words = next_words();
    if (words.size() < 3) {
      fail(words.empty() ? "the file ends at vertex " + std::to_string(v) + " of " +
                               std::to_string(vertex_count)
                         : "vertex " + std::to_string(v) + " has fewer than 3 coordinates");
    }
    for (Eigen::Index d = 0; d < 3; ++d) {
      mesh.vertices(d, static_cast<Eigen::Index>(v)) = real(words[static_cast<std::size_t>(d)]);
    }
  }
  std::vector<std::array<int, 3>> triangles;
  for (unsigned long long f = 0; f < face_count; ++f) {
    words = next_words();
    if (words.empty()) {
      fail("the file ends at face " + std::to_string(f) + " of " + std::to_string(face_count));
    }
    const unsigned long long corners = count(words[0], "corner count");
    if (corners < 3)
      fail("face " + std::to_string(f) + " has " + words[0] + " corners, fewer than 3");
    if (words.size() < corners + 1) {
      fail("face " + std::to_string(f) + " lists " + std::to_string(words.size() - 1) + " of its " +
           words[0] + " corners");
    }
    std::vector<int> corner(corners);
    for (std::size_t k = 0; k < corners; ++k) {
      const unsigned long long index = count(words[k + 1], "vertex index");
      if (index >= vertex_count) {
        fail("face " + std::to_string(f) + " names vertex " + words[k + 1] + " of " +
             std::to_string(vertex_count));
      }
      corner[k] = static_cast<int>(index);
    }
    for (std::size_t k = 1; k + 1 < corners; ++k)
      triangles.push_back({corner[0], corner[k], corner[k + 1]});
  }
  mesh.faces.resize(3, static_cast<Eigen::Index>(triangles.size()));
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (Eigen::Index k = 0; k < 3; ++k) {
      mesh.faces(k, static_cast<Eigen::Index>(t)) = triangles[t][static_cast<std::size_t>(k)];
    }
  }
  if (mesh.faces.cols() == 0) throw std::invalid_argument(quoted(path) + " has no triangle faces");
  validate_mesh(mesh, quoted(path));
  return mesh;
}

// assimp parses glTF's JSON recursively and, when it is not a glTF object, tries every other
// reader on it: the JSON must be an object nested at most kMaxJsonDepth deep.
constexpr int kMaxJsonDepth = 64;

void check_gltf_json(const std::string& bytes, const std::string& path, bool binary) {
  std::string text = bytes;
  if (binary) {
    // glb: a 12-byte header, then the JSON chunk (length, type "JSON", bytes).
    if (text.size() < 20 || text.compare(0, 4, "glTF") != 0 || text.compare(16, 4, "JSON") != 0) {
      throw std::invalid_argument(quoted(path) +
                                  ": not a binary glTF (no glTF header and JSON chunk)");
    }
    std::uint32_t length = 0;
    for (int i = 3; i >= 0; --i) length = (length << 8) | static_cast<unsigned char>(text[12 + i]);
    if (length > text.size() - 20) {
      throw std::invalid_argument(quoted(path) + ": its JSON chunk of " + std::to_string(length) +
                                  " bytes is longer than the file");
    }
    text = text.substr(20, length);
  }
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] != '{') {
    throw std::invalid_argument(quoted(path) + ": not glTF: its JSON is not an object");
  }
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = first; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth) {
        throw std::invalid_argument(quoted(path) + ": its JSON nests deeper than " +
                                    std::to_string(kMaxJsonDepth) + " levels");
      }
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
}

// What graspga checks before assimp reads the file, on its bytes; returns what was skipped.
std::vector<std::string> check_before_assimp(const std::string& bytes, const std::string& path) {
  const std::string extension = lowercase_extension(path);
  if (extension == ".ply") return parse_ply_counts(bytes, path).warnings;
  if (extension == ".gltf" || extension == ".glb")
    check_gltf_json(bytes, path, extension == ".glb");
  return {};
}

// The file's format is one graspga reads (told by its extension).
void check_mesh_extension(const std::string& path) {
  const std::string extension = lowercase_extension(path);
  if (std::find(kMeshExtensions.begin(), kMeshExtensions.end(), extension) ==
      kMeshExtensions.end()) {
    throw std::invalid_argument(
        quoted(path) + ": " +
        (extension.empty() ? std::string("has no extension") : "format '" + extension + "'") +
        " is not read; graspga reads meshes in " + mesh_extension_list() +
        " (convert others, e.g. with 'assimp export IN OUT.obj')");
  }
}

// The file exists, is a regular file, and its format is one graspga reads (no byte read yet).
void read_scene_checks(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    if (std::filesystem::exists(path, error)) {
      throw std::invalid_argument(quoted(path) + " is not a regular file");
    }
    throw std::invalid_argument(quoted(path) + " does not exist");
  }
  check_mesh_extension(path);
}

// assimp's file system for one read: the mesh file itself comes from the bytes already read
// (assimp opens it several times: to see that it exists, to let each importer peek at it, to
// read it), any other file (an OBJ's materials, a glTF's buffers) from the disk.
class OneFileIOSystem final : public Assimp::DefaultIOSystem {
 public:
  OneFileIOSystem(const std::string& bytes, const std::string& path) : bytes_(bytes), path_(path) {}

  bool Exists(const char* file) const override {
    return file == path_ || Assimp::DefaultIOSystem::Exists(file);
  }

  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (file == path_ && mode != nullptr && mode[0] == 'r') {
      return new Assimp::MemoryIOStream(reinterpret_cast<const std::uint8_t*>(bytes_.data()),
                                        bytes_.size());
    }
    return Assimp::DefaultIOSystem::Open(file, mode);
  }

 private:
  const std::string& bytes_;
  std::string path_;
};

// Reads the file with `flags` (read_scene_checks() has passed); the importer owns the scene.
const aiScene* read_scene(Assimp::Importer& importer, const std::string& path, unsigned flags) {
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr) {
    throw std::invalid_argument("cannot read " + quoted(path) + ": " + importer.GetErrorString());
  }
  return scene;
}

Eigen::Index count_triangles(const aiScene& scene) {
  Eigen::Index count = 0;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) count += mesh->mFaces[f].mNumIndices == 3;
  }
  return count;
}

// Whether some face has 3 or more corners (before triangulation a quad counts).
bool has_polygons(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices >= 3) return true;
    }
  }
  return false;
}

// assimp's post-processing steps assert (and abort: Debian builds assimp with its assertions)
// on some scenes a malformed file gives, such as a face without indices; its validation step
// refuses those first.
const aiScene* post_process(Assimp::Importer& importer, const std::string& path, unsigned steps) {
  const aiScene* scene = importer.ApplyPostProcessing(steps);
  if (scene == nullptr) {
    throw std::invalid_argument("cannot read " + quoted(path) + ": " + importer.GetErrorString());
  }
  return scene;
}

// What assimp may use in its reader process: a runaway is stopped at these, well above what
// the formats need (docs/robustness.md measures 64 MB + 20 x the file size at most).
ChildLimits assimp_limits(std::size_t size) {
  const std::size_t megabytes = (size >> 20) + 1;
  ChildLimits limits;
  limits.cpu_seconds = static_cast<int>(std::min<std::size_t>(5 + 2 * megabytes, 3600));
  limits.extra_address_space_bytes = (std::size_t{256} << 20) + 32 * size;
  return limits;
}

// The mesh as assimp gives it, in the reader process: V and F (8 bytes each), then V x 3
// doubles, then F x 3 ints. Only this runs assimp; validation is the caller's.
std::string read_with_assimp(const std::string& file, const std::string& path) {
  Assimp::Importer importer;
  importer.SetIOHandler(new OneFileIOSystem(file, path));  // the importer owns it
  const aiScene* scene = read_scene(importer, path, 0);
  // Checked before validating and pre-transforming: assimp calls a scene of bare points
  // invalid ("contains no faces") or refuses it ("all meshes are orphaned"), which would hide
  // the real problem.
  if (!has_polygons(*scene)) throw std::invalid_argument(quoted(path) + " has no triangle faces");
  post_process(importer, path, aiProcess_ValidateDataStructure);
  scene = post_process(importer, path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (count_triangles(*scene) == 0) {
    throw std::invalid_argument(quoted(path) + " has no triangle faces");
  }
  scene = post_process(importer, path, aiProcess_PreTransformVertices);
  const std::uint64_t face_count = static_cast<std::uint64_t>(count_triangles(*scene));
  // Meshes no node refers to are dropped by the pre-transform.
  if (face_count == 0) throw std::invalid_argument(quoted(path) + " has no triangle faces");
  std::uint64_t vertex_count = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) vertex_count += scene->mMeshes[m]->mNumVertices;

  std::string bytes;
  bytes.reserve(16 + vertex_count * 3 * sizeof(double) + face_count * 3 * sizeof(int));
  const auto put = [&bytes](const auto& value) {
    bytes.append(reinterpret_cast<const char*>(&value), sizeof(value));
  };
  put(vertex_count);
  put(face_count);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      for (const double coordinate : {double{p.x}, double{p.y}, double{p.z}}) put(coordinate);
    }
  }
  std::uint64_t first_vertex = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& triangle = mesh->mFaces[f];
      if (triangle.mNumIndices != 3) continue;  // points and lines left by aiProcess_Triangulate
      for (int k = 0; k < 3; ++k) put(static_cast<int>(first_vertex + triangle.mIndices[k]));
    }
    first_vertex += mesh->mNumVertices;
  }
  return bytes;
}

TriangleMesh decode_mesh(const std::string& bytes, const std::string& path) {
  std::uint64_t counts[2] = {0, 0};
  if (bytes.size() >= sizeof(counts)) std::memcpy(counts, bytes.data(), sizeof(counts));
  const std::uint64_t vertex_count = counts[0];
  const std::uint64_t face_count = counts[1];
  const std::size_t vertex_bytes = vertex_count * 3 * sizeof(double);
  if (bytes.size() < sizeof(counts) || vertex_count > bytes.size() || face_count > bytes.size() ||
      bytes.size() != sizeof(counts) + vertex_bytes + face_count * 3 * sizeof(int)) {
    throw std::runtime_error(quoted(path) + ": its reader's answer is garbled");
  }
  TriangleMesh mesh;
  mesh.vertices.resize(3, static_cast<Eigen::Index>(vertex_count));
  mesh.faces.resize(3, static_cast<Eigen::Index>(face_count));
  std::memcpy(mesh.vertices.data(), bytes.data() + sizeof(counts), vertex_bytes);
  std::memcpy(mesh.faces.data(), bytes.data() + sizeof(counts) + vertex_bytes,
              face_count * 3 * sizeof(int));
  return mesh;
}

}  // namespace

// assimp is not graspga's: fuzzing has found files that crash it (a null read in one of its
// importers) after every check above. It reads in a child process, so such a file is refused
// with a message and the caller lives on.
TriangleMesh load_mesh(const std::string& path) { return read_mesh_file(path).mesh; }

MeshFile read_mesh_file(const std::string& path) {
  read_scene_checks(path);
  return parse_mesh_file(read_file_bytes(path, "mesh file"), path);
}

MeshFile parse_mesh_file(const std::string& bytes, const std::string& path) {
  check_mesh_extension(path);
  MeshFile result;
  result.warnings = check_before_assimp(bytes, path);
  if (lowercase_extension(path) == ".off") {
    result.mesh = read_off(bytes, path);
    return result;
  }
  result.mesh = decode_mesh(run_in_child_process([&] { return read_with_assimp(bytes, path); },
                                                 assimp_limits(bytes.size()), quoted(path)),
                            path);
  validate_mesh(result.mesh, quoted(path));
  return result;
}

bool mesh_file_has_faces(const std::string& path) {
  read_scene_checks(path);
  const std::string bytes = read_file_bytes(path, "mesh file");
  check_before_assimp(bytes, path);
  if (lowercase_extension(path) == ".off") return read_off(bytes, path).faces.cols() > 0;
  const std::string answer = run_in_child_process(
      [&] {
        Assimp::Importer importer;
        importer.SetIOHandler(new OneFileIOSystem(bytes, path));
        return std::string(has_polygons(*read_scene(importer, path, 0)) ? "1" : "0");
      },
      assimp_limits(bytes.size()), quoted(path));
  return answer == "1";
}

}  // namespace graspga
