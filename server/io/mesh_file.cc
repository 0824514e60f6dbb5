#include "io/mesh_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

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

// assimp's OFF reader allocates the vertex and face counts of the header before reading a row:
// they must fit in the file, at a vertex line "0 0 0\n" (6 bytes) and a face line of 2 bytes.
void check_off_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream lines(text);
  std::string line;
  std::vector<std::string> words;
  // The counts follow the keyword (OFF, COFF, NOFF, ...), on its line or the next one that is
  // not a comment.
  while (words.size() < 4 && std::getline(lines, line)) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream split(line);
    for (std::string word; split >> word;) words.push_back(word);
  }
  if (words.empty() || words[0].find("OFF") == std::string::npos) return;  // assimp says why
  const auto count = [&](std::size_t i, const char* what) -> unsigned long long {
    if (i >= words.size()) {
      throw std::invalid_argument(quoted(path) + ": OFF header has no " + what + " count");
    }
    try {
      std::size_t used = 0;
      const unsigned long long value = std::stoull(words[i], &used);
      if (used == words[i].size() && words[i][0] != '-') return value;
    } catch (const std::exception&) {
    }
    throw std::invalid_argument(quoted(path) + ": OFF header's " + what + " count '" + words[i] +
                                "' is not a count");
  };
  const unsigned long long vertices = count(1, "vertex");
  const unsigned long long faces = count(2, "face");
  const auto limit = static_cast<unsigned long long>(text.size());
  if (vertices > limit / 6 || faces > limit / 2 || vertices * 6 + faces * 2 > limit) {
    throw std::invalid_argument(quoted(path) + ": OFF header declares " + std::to_string(vertices) +
                                " vertices and " + std::to_string(faces) +
                                " faces, more than its " + std::to_string(text.size()) +
                                " bytes can hold");
  }
}

// assimp parses glTF's JSON recursively and, when it is not a glTF object, tries every other
// reader on it: the JSON must be an object nested at most kMaxJsonDepth deep.
constexpr int kMaxJsonDepth = 64;

void check_gltf_json(const std::string& path, bool binary) {
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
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

// What graspga checks before assimp reads the file.
void check_before_assimp(const std::string& path) {
  const std::string extension = lowercase_extension(path);
  if (std::find(kMeshExtensions.begin(), kMeshExtensions.end(), extension) ==
      kMeshExtensions.end()) {
    throw std::invalid_argument(
        quoted(path) + ": " +
        (extension.empty() ? std::string("has no extension") : "format '" + extension + "'") +
        " is not read; graspga reads meshes in " + mesh_extension_list() +
        " (convert others, e.g. with 'assimp export IN OUT.obj')");
  }
  if (extension == ".ply") read_ply_counts(path);
  if (extension == ".off") check_off_header(path);
  if (extension == ".gltf" || extension == ".glb") check_gltf_json(path, extension == ".glb");
}

// Reads the file with `flags`; the importer owns the scene.
const aiScene* read_scene(Assimp::Importer& importer, const std::string& path, unsigned flags) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    if (std::filesystem::exists(path, error)) {
      throw std::invalid_argument(quoted(path) + " is not a regular file");
    }
    throw std::invalid_argument(quoted(path) + " does not exist");
  }
  check_before_assimp(path);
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

}  // namespace

TriangleMesh load_mesh(const std::string& path) {
  Assimp::Importer importer;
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
  const Eigen::Index face_count = count_triangles(*scene);
  // Meshes no node refers to are dropped by the pre-transform.
  if (face_count == 0) throw std::invalid_argument(quoted(path) + " has no triangle faces");
  Eigen::Index vertex_count = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) vertex_count += scene->mMeshes[m]->mNumVertices;

  TriangleMesh result;
  result.vertices.resize(3, vertex_count);
  result.faces.resize(3, face_count);
  Eigen::Index first_vertex = 0;
  Eigen::Index face = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      result.vertices.col(first_vertex + v) << p.x, p.y, p.z;
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& triangle = mesh->mFaces[f];
      if (triangle.mNumIndices != 3) continue;  // points and lines left by aiProcess_Triangulate
      for (int k = 0; k < 3; ++k) {
        result.faces(k, face) = static_cast<int>(first_vertex + triangle.mIndices[k]);
      }
      ++face;
    }
    first_vertex += mesh->mNumVertices;
  }
  validate_mesh(result, quoted(path));
  return result;
}

bool mesh_file_has_faces(const std::string& path) {
  Assimp::Importer importer;
  return has_polygons(*read_scene(importer, path, 0));
}

}  // namespace graspga
