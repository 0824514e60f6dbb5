#include "io/mesh_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <stdexcept>

namespace graspga {
namespace {

std::string quoted(const std::string& path) { return "mesh file '" + path + "'"; }

// Reads the file with `flags`; the importer owns the scene.
const aiScene* read_scene(Assimp::Importer& importer, const std::string& path, unsigned flags) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    if (std::filesystem::exists(path, error)) {
      throw std::invalid_argument(quoted(path) + " is not a regular file");
    }
    throw std::invalid_argument(quoted(path) + " does not exist");
  }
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

}  // namespace

TriangleMesh load_mesh(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene =
      read_scene(importer, path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  // Checked before pre-transforming: assimp refuses to pre-transform a scene of bare points
  // ("all meshes are orphaned"), which would hide the real problem.
  if (count_triangles(*scene) == 0) {
    throw std::invalid_argument(quoted(path) + " has no triangle faces");
  }
  scene = importer.ApplyPostProcessing(aiProcess_PreTransformVertices);
  if (scene == nullptr) {
    throw std::invalid_argument("cannot read " + quoted(path) + ": " + importer.GetErrorString());
  }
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
  const aiScene* scene = read_scene(importer, path, 0);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices >= 3) return true;
    }
  }
  return false;
}

}  // namespace graspga
