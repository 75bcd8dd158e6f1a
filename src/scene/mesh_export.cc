#include "drnsim/scene/mesh_export.h"

#include <fmt/format.h>

#include <assimp/material.h>
#include <assimp/scene.h>
#include <algorithm>
#include <assimp/Exporter.hpp>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "drnsim/core/io.h"

namespace drnsim::scene {

std::string ObjText(const TriangleSoup& soup, const std::string& header_comment) {
  std::string out;
  std::istringstream comment(header_comment);
  for (std::string line; std::getline(comment, line);) out += "# " + line + "\n";
  // Shortest round-trip float formatting keeps plan coordinates (0.5, 9.5, ...) exact.
  for (const auto& v : soup.vertices) out += fmt::format("v {} {} {}\n", v.x(), v.y(), v.z());
  for (size_t m = 0; m < soup.material_names.size(); ++m) {
    bool any = false;
    for (size_t t = 0; t < soup.num_triangles(); ++t) {
      if (soup.triangle_material[t] != m) continue;
      if (!any) out += fmt::format("usemtl {}\n", soup.material_names[m]);
      any = true;
      const auto& tri = soup.triangles[t];
      out += fmt::format("f {} {} {}\n", tri[0] + 1, tri[1] + 1, tri[2] + 1);
    }
  }
  return out;
}

void WriteObj(const TriangleSoup& soup, const std::string& path,
              const std::string& header_comment) {
  WriteFileAtomic(path, ObjText(soup, header_comment));
}

namespace {

// A fixed light palette by material id, so that walls of different materials stand apart.
aiColor4D MaterialColour(size_t m) {
  static constexpr float kPalette[][3] = {{0.78f, 0.78f, 0.76f}, {0.70f, 0.62f, 0.52f},
                                          {0.60f, 0.68f, 0.74f}, {0.72f, 0.72f, 0.60f},
                                          {0.66f, 0.58f, 0.66f}, {0.58f, 0.70f, 0.62f}};
  const auto& c = kPalette[m % std::size(kPalette)];
  return {c[0], c[1], c[2], 1.0f};
}

}  // namespace

std::string GlbBytes(const TriangleSoup& soup) {
  soup.CheckInvariants();
  std::vector<std::vector<size_t>> by_material(soup.material_names.size());
  for (size_t t = 0; t < soup.num_triangles(); ++t)
    by_material[soup.triangle_material[t]].push_back(t);
  std::vector<size_t> used;
  for (size_t m = 0; m < by_material.size(); ++m)
    if (!by_material[m].empty()) used.push_back(m);

  // aiScene's destructor frees everything below, so every array is allocated with new[].
  aiScene scene;
  scene.mRootNode = new aiNode("building");
  scene.mNumMaterials = static_cast<unsigned>(std::max<size_t>(used.size(), 1));
  scene.mMaterials = new aiMaterial*[scene.mNumMaterials];
  for (unsigned i = 0; i < scene.mNumMaterials; ++i) {
    auto* mat = new aiMaterial();
    const size_t m = used.empty() ? 0 : used[i];
    aiString name(used.empty() ? std::string("default") : soup.material_names[m]);
    mat->AddProperty(&name, AI_MATKEY_NAME);
    aiColor4D colour = MaterialColour(m);
    mat->AddProperty(&colour, 1, AI_MATKEY_COLOR_DIFFUSE);
    mat->AddProperty(&colour, 1, AI_MATKEY_BASE_COLOR);
    float metallic = 0.0f, roughness = 0.9f;
    mat->AddProperty(&metallic, 1, AI_MATKEY_METALLIC_FACTOR);
    mat->AddProperty(&roughness, 1, AI_MATKEY_ROUGHNESS_FACTOR);
    scene.mMaterials[i] = mat;
  }
  scene.mNumMeshes = static_cast<unsigned>(used.size());
  scene.mMeshes = used.empty() ? nullptr : new aiMesh*[used.size()];
  scene.mRootNode->mNumMeshes = scene.mNumMeshes;
  scene.mRootNode->mMeshes = used.empty() ? nullptr : new unsigned[used.size()];
  auto gltf = [](const Eigen::Vector3f& p) { return aiVector3D(p.x(), p.z(), -p.y()); };
  for (size_t i = 0; i < used.size(); ++i) {
    const auto& tris = by_material[used[i]];
    auto* mesh = new aiMesh();
    mesh->mName = aiString(soup.material_names[used[i]]);
    mesh->mMaterialIndex = static_cast<unsigned>(i);
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mNumVertices = static_cast<unsigned>(3 * tris.size());
    mesh->mVertices = new aiVector3D[mesh->mNumVertices];
    mesh->mNormals = new aiVector3D[mesh->mNumVertices];
    mesh->mNumFaces = static_cast<unsigned>(tris.size());
    mesh->mFaces = new aiFace[tris.size()];
    for (size_t f = 0; f < tris.size(); ++f) {
      const auto& tri = soup.triangles[tris[f]];
      aiVector3D v[3];
      for (int c = 0; c < 3; ++c) v[c] = gltf(soup.vertices[tri[static_cast<size_t>(c)]]);
      aiVector3D n = (v[1] - v[0]) ^ (v[2] - v[0]);
      n.NormalizeSafe();
      aiFace& face = mesh->mFaces[f];
      face.mNumIndices = 3;
      face.mIndices = new unsigned[3];
      for (unsigned c = 0; c < 3; ++c) {
        const unsigned idx = static_cast<unsigned>(3 * f) + c;
        mesh->mVertices[idx] = v[c];
        mesh->mNormals[idx] = n;
        face.mIndices[c] = idx;
      }
    }
    scene.mMeshes[i] = mesh;
    scene.mRootNode->mMeshes[i] = static_cast<unsigned>(i);
  }

  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(&scene, "glb2");
  if (blob == nullptr)
    throw std::runtime_error(std::string("assimp glb2 export failed: ") +
                             exporter.GetErrorString());
  return std::string(static_cast<const char*>(blob->data), blob->size);
}

void WriteGlb(const TriangleSoup& soup, const std::string& path) {
  WriteFileAtomic(path, GlbBytes(soup));
}

}  // namespace drnsim::scene
