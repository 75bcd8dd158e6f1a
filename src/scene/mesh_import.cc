#include "drnsim/scene/mesh_import.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <filesystem>

#include "drnsim/core/error.h"

namespace drnsim::scene {
namespace {

// Formats whose assimp importer rotates the file's own up axis into assimp's y-up convention
// (COLLADA <up_axis>, glTF and FBX are y-up by definition). For every other format assimp
// passes coordinates through, and drnsim reads them as z-up, the robotics convention.
bool ImporterOutputsYUp(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".dae" || ext == ".gltf" || ext == ".glb" || ext == ".fbx";
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

struct Walker {
  const aiScene* scene;
  Eigen::Matrix4d post;  // file frame (after node transforms) → metres, z up
  TriangleSoup* soup;
  MaterialId material;
  size_t added = 0;
  size_t dropped = 0;

  void Visit(const aiNode* node, const Eigen::Matrix4d& parent) {
    // Node transforms carry COLLADA's <unit> and up-axis rotation (assimp 5.2), so the root
    // is included (docs/scene-format.md).
    Eigen::Matrix4d world = parent * ToEigen(node->mTransformation);
    Eigen::Matrix4d full = post * world;
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
      if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines carry no surface
        Eigen::Vector3f v[3];
        for (int k = 0; k < 3; ++k) {
          const aiVector3D& p = mesh->mVertices[face.mIndices[k]];
          Eigen::Vector4d q = full * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
          v[k] = q.head<3>().cast<float>();
        }
        if (soup->AddTriangle(v[0], v[1], v[2], material))
          ++added;
        else
          ++dropped;
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) Visit(node->mChildren[c], world);
  }
};

}  // namespace

size_t ImportMesh(const MeshSource& mesh, TriangleSoup& soup) {
  const std::string key = mesh.ref.key.empty() ? "file" : mesh.ref.key;
  if (!std::filesystem::exists(mesh.path))
    ThrowInputError(mesh.ref.file, mesh.ref.line, key,
                    fmt::format("'{}' (no such file)", mesh.path), "a mesh file assimp can read");
  if (!std::filesystem::is_regular_file(mesh.path))
    ThrowInputError(mesh.ref.file, mesh.ref.line, key, fmt::format("'{}' (not a file)", mesh.path),
                    "a mesh file assimp can read");

  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const bool y_up_output = ImporterOutputsYUp(mesh.path);
  // An explicit up_axis replaces the file's metadata: COLLADA's rotation is switched off and
  // the raw coordinates are read in the axis the scene file names.
  if (mesh.up_axis != UpAxis::kAuto)
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* ai = importer.ReadFile(
      mesh.path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!ai || !ai->mRootNode)
    ThrowInputError(
        mesh.ref.file, mesh.ref.line, key,
        fmt::format("'{}', which assimp cannot read ({})", mesh.path, importer.GetErrorString()),
        "a mesh file in a format assimp reads");

  const bool treat_as_y_up =
      mesh.up_axis == UpAxis::kY || (mesh.up_axis == UpAxis::kAuto && y_up_output);

  Eigen::Matrix4d axis = Eigen::Matrix4d::Identity();
  if (treat_as_y_up) {
    // y-up → z-up: rotation of +90° about x, (x, y, z) → (x, −z, y).
    axis << 1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1;
  }
  Eigen::Matrix4d scale = Eigen::Matrix4d::Identity();
  scale.topLeftCorner<3, 3>() *= mesh.unit_scale;

  Walker w{ai, mesh.transform * scale * axis, &soup, soup.InternMaterial(mesh.material)};
  w.Visit(ai->mRootNode, Eigen::Matrix4d::Identity());
  if (w.added == 0)
    ThrowInputError(mesh.ref.file, mesh.ref.line, key,
                    fmt::format("'{}' with no non-degenerate triangles", mesh.path),
                    "a mesh with at least one triangle");
  return w.added;
}

}  // namespace drnsim::scene
