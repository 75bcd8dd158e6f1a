// glTF (GLB) export of the triangle soup for the replay viewer: assimp reads the file back
// with every triangle where the soup has it, after glTF's y-up mapping (x, y, z) → (x, z, −y).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <map>

#include "drnsim/scene/mesh_export.h"
#include "drnsim/scene/scene_file.h"

namespace drnsim::scene {
namespace {

// The soup's triangles as assimp reads them back from GLB bytes, z up again, by material name.
std::map<std::string, std::vector<std::array<Eigen::Vector3f, 3>>> Reimport(
    const std::string& glb) {
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFileFromMemory(glb.data(), glb.size(), 0, "glb");
  EXPECT_NE(s, nullptr) << importer.GetErrorString();
  std::map<std::string, std::vector<std::array<Eigen::Vector3f, 3>>> out;
  if (s == nullptr) return out;
  for (unsigned m = 0; m < s->mNumMeshes; ++m) {
    const aiMesh* mesh = s->mMeshes[m];
    aiString name;
    s->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_NAME, name);
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      EXPECT_EQ(mesh->mFaces[f].mNumIndices, 3u);
      std::array<Eigen::Vector3f, 3> tri;
      for (int c = 0; c < 3; ++c) {
        const aiVector3D& v = mesh->mVertices[mesh->mFaces[f].mIndices[c]];
        tri[static_cast<size_t>(c)] = {v.x, -v.z, v.y};
      }
      out[name.C_Str()].push_back(tri);
    }
  }
  return out;
}

void ExpectRoundTrip(const TriangleSoup& soup) {
  auto back = Reimport(GlbBytes(soup));
  size_t total = 0;
  for (const auto& [name, tris] : back) total += tris.size();
  ASSERT_EQ(total, soup.num_triangles());
  std::map<std::string, size_t> next;
  float worst = 0;
  for (size_t t = 0; t < soup.num_triangles(); ++t) {
    const std::string& name = soup.material_names[soup.triangle_material[t]];
    ASSERT_TRUE(back.count(name)) << name;
    const auto& tri = back[name][next[name]++];
    for (size_t c = 0; c < 3; ++c)
      worst = std::max(worst, (tri[c] - soup.vertices[soup.triangles[t][c]]).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(worst, 0.0f) << "float coordinates survive the GLB round trip exactly";
}

TEST(GltfExport, BoxesOfTwoMaterialsRoundTrip) {
  TriangleSoup soup;
  MaterialId wall = soup.InternMaterial("wall");
  MaterialId glass = soup.InternMaterial("glass");
  soup.InternMaterial("unused");
  soup.AddBox({0, 0, 0}, {1, 2, 3}, wall);
  soup.AddBox({2.5f, -1, 0}, {3, 4, 2.75f}, glass);
  soup.AddBox({-4, -4, 0}, {-3.5f, 0.25f, 1}, wall);
  ExpectRoundTrip(soup);
  auto back = Reimport(GlbBytes(soup));
  EXPECT_EQ(back.size(), 2u) << "materials without triangles make no mesh";
  EXPECT_EQ(back["glass"].size(), 12u);
}

TEST(GltfExport, PlanSceneRoundTrips) { ExpectRoundTrip(LoadScene("paper-single").soup); }

TEST(GltfExport, WillowGarageRoundTrips) { ExpectRoundTrip(LoadScene("willowgarage").soup); }

TEST(GltfExport, NormalsFaceLikeTheWinding) {
  TriangleSoup soup;
  MaterialId m = soup.InternMaterial("default");
  soup.AddTriangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, m);  // counter-clockwise seen from +z
  const std::string glb = GlbBytes(soup);
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFileFromMemory(glb.data(), glb.size(), 0, "glb");
  ASSERT_NE(s, nullptr);
  ASSERT_TRUE(s->mMeshes[0]->HasNormals());
  const aiVector3D n = s->mMeshes[0]->mNormals[0];
  // +z (up) in the soup is +y in glTF.
  EXPECT_NEAR(n.x, 0, 1e-6);
  EXPECT_NEAR(n.y, 1, 1e-6);
  EXPECT_NEAR(n.z, 0, 1e-6);
}

}  // namespace
}  // namespace drnsim::scene
