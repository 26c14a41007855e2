// Mesh files through assimp, flattened into one triangle list in the file's frame.
#include "goalbench/robots/urdf.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace goalbench::robots {
namespace {

void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                 physics::Mesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
    const int offset = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines survive triangulation
      out.triangles.push_back({offset + static_cast<int>(face.mIndices[0]),
                               offset + static_cast<int>(face.mIndices[1]),
                               offset + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    append_node(scene, *node.mChildren[c], transform, out);
  }
}

}  // namespace

std::shared_ptr<const physics::Mesh> load_mesh(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) {
    throw AssetError(file.string() + ": no such mesh file");
  }
  Assimp::Importer importer;
  // Only positions are kept, so drop the other vertex data first: vertices then join by position
  // alone instead of staying split wherever normals or texture coordinates differ.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                  aiComponent_COLORS | aiComponent_TEXCOORDS);
  const aiScene* scene = importer.ReadFile(
      file.string(),
      aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 ||
      scene->mRootNode == nullptr) {
    throw AssetError(file.string() + ": cannot read the mesh: " + importer.GetErrorString());
  }
  auto mesh = std::make_shared<physics::Mesh>();
  mesh->source = file.string();
  append_node(*scene, *scene->mRootNode, aiMatrix4x4(), *mesh);
  if (mesh->triangles.empty()) throw AssetError(file.string() + ": the mesh has no triangles");
  return mesh;
}

}  // namespace goalbench::robots
