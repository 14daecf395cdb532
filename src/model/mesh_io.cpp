// Mesh loading through assimp (Debian libassimp-dev): STL, COLLADA, OBJ and the other formats it reads.
// Kept in its own translation unit so the assimp headers stay out of everything else.
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <functional>

#include "telegrasp/model/loader.hpp"
#include "telegrasp/util/excerpt.hpp"

namespace telegrasp {
namespace {
// An excerpt of a value in quotes (telegrasp::quoted, named so that std::quoted is not found by ADL).
std::string q(std::string_view v) { return telegrasp::quoted(v); }
}  // namespace

std::vector<MeshPart> load_mesh_parts(const std::filesystem::path& path, const Eigen::Vector3d& scale) {
  Assimp::Importer importer;
  // Keep COLLADA's <unit> scaling (metres) but not its Y-up → Z-up conversion: URDF tools use the file's axes.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // assimp logs nothing unless a logger is created (none is), and its validation step refuses files
  // whose indices point outside their vertices.
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    throw ModelError(excerpt(path.string(), 4096) + ": cannot read the mesh (" + excerpt(importer.GetErrorString()) +
                     "); expected an STL, OBJ, COLLADA or other assimp-readable mesh");
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
    throw ModelError(excerpt(path.string(), 4096) +
                     ": the mesh file is incomplete (assimp could not read all of it); expected a complete mesh");
  std::vector<MeshPart> parts;
  std::function<void(const aiNode*, const aiMatrix4x4&)> walk = [&](const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 T = parent * node->mTransformation;
    for (unsigned mi = 0; mi < node->mNumMeshes; ++mi) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[mi]];
      MeshPart part;
      part.name = mesh->mName.length > 0 ? std::string(mesh->mName.C_Str()) : std::string(node->mName.C_Str());
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D w = T * mesh->mVertices[v];
        part.vertices.emplace_back(scale.x() * w.x, scale.y() * w.y, scale.z() * w.z);
      }
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;
        for (unsigned k = 0; k < 3; ++k)
          if (face.mIndices[k] >= mesh->mNumVertices)
            throw ModelError(excerpt(path.string(), 4096) + ": mesh part " + q(part.name) +
                             " has a face index past its vertices; expected a valid mesh");
        part.triangles.push_back(
            {static_cast<int>(face.mIndices[0]), static_cast<int>(face.mIndices[1]), static_cast<int>(face.mIndices[2])});
      }
      for (const auto& v : part.vertices)
        if (!v.allFinite())
          throw ModelError(excerpt(path.string(), 4096) + ": mesh part " + q(part.name) +
                           " has a non-finite vertex; expected finite coordinates");
      if (!part.triangles.empty()) parts.push_back(std::move(part));
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], T);
  };
  walk(scene->mRootNode, aiMatrix4x4());
  if (parts.empty()) throw ModelError(excerpt(path.string(), 4096) + ": mesh holds no triangles");
  return parts;
}

void load_mesh_file(const std::filesystem::path& path, const Eigen::Vector3d& scale, std::vector<Eigen::Vector3d>& vertices,
                    std::vector<std::array<int, 3>>& triangles) {
  vertices.clear();
  triangles.clear();
  for (const MeshPart& part : load_mesh_parts(path, scale)) {
    const int base = static_cast<int>(vertices.size());
    vertices.insert(vertices.end(), part.vertices.begin(), part.vertices.end());
    for (const auto& t : part.triangles) triangles.push_back({base + t[0], base + t[1], base + t[2]});
  }
}

}  // namespace telegrasp
