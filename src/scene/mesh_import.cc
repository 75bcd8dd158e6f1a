#include "drnsim/scene/mesh_import.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <sys/stat.h>

#include <assimp/DefaultIOSystem.h>
#include <Eigen/LU>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"

namespace drnsim::scene {
namespace {

// Formats whose assimp importer rotates the file's own up axis into assimp's y-up convention
// (COLLADA <up_axis>, glTF and FBX are y-up by definition). For every other format assimp
// passes coordinates through, and drnsim reads them as z-up, the robotics convention.
std::string LowerExtension(const std::string& path);

bool ImporterOutputsYUp(const std::string& path) {
  const std::string ext = LowerExtension(path);
  return ext == ".dae" || ext == ".gltf" || ext == ".glb" || ext == ".fbx";
}

// A COLLADA file's own <unit meter="..."> and <up_axis> (its <asset>, at the top of the file),
// for the report only: assimp applies them through the root node's transform but keeps no
// record of them (assimp 5.2 sets no metadata for either).
struct ColladaAsset {
  std::string unit_meter;  // the attribute's text, "" when absent
  std::string up_axis;     // "X_UP", "Y_UP", "Z_UP", "" when absent
};

ColladaAsset ReadColladaAsset(const std::string& path) {
  ColladaAsset a;
  std::ifstream in(path, std::ios::binary);
  std::string head(64 * 1024, '\0');  // <asset> comes first in a COLLADA document
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  const size_t asset_end = head.find("</asset>");
  if (asset_end != std::string::npos) head.resize(asset_end);
  if (size_t u = head.find("<unit"); u != std::string::npos) {
    const size_t close = head.find('>', u);
    const std::string tag = head.substr(u, close == std::string::npos ? 256 : close - u);
    if (size_t m = tag.find("meter="); m != std::string::npos && m + 7 < tag.size()) {
      const char quote = tag[m + 6];
      const size_t end = tag.find(quote, m + 7);
      if (end != std::string::npos) a.unit_meter = tag.substr(m + 7, end - m - 7);
    }
  }
  if (size_t u = head.find("<up_axis>"); u != std::string::npos) {
    const size_t end = head.find("</up_axis>", u);
    if (end != std::string::npos) {
      a.up_axis = head.substr(u + 9, end - u - 9);
      a.up_axis.erase(0, a.up_axis.find_first_not_of(" \t\r\n"));
      a.up_axis.erase(a.up_axis.find_last_not_of(" \t\r\n") + 1);
    }
  }
  return a;
}

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext;
}

// The report's unit and up axis of one mesh and why (docs/scene-format.md, "Up axis and
// units"); `file_unit_m` is the unit assimp applied (COLLADA: the root node's scale).
void DescribeUnitsAndAxis(const MeshSource& mesh, double file_unit_m, bool treat_as_y_up,
                          MeshImportInfo& info) {
  const std::string ext = LowerExtension(mesh.path);
  ColladaAsset asset;
  if (ext == ".dae") asset = ReadColladaAsset(mesh.path);
  info.unit_m = file_unit_m * mesh.unit_scale;
  if (ext == ".dae")
    info.unit_why = asset.unit_meter.empty()
                        ? "the file: COLLADA without <unit> (1 m per unit by the COLLADA spec)"
                        : fmt::format("the file: COLLADA <unit meter=\"{}\">", asset.unit_meter);
  else
    info.unit_why = fmt::format("the default: {} files carry no unit (1 m per unit)",
                                ext.empty() ? std::string("such") : ext.substr(1));
  if (mesh.unit_scale != 1.0)
    info.unit_why += fmt::format(", times unit_scale {}", mesh.unit_scale);

  const std::string key = mesh.up_axis_key.empty() ? "up_axis" : mesh.up_axis_key;
  if (mesh.up_axis != UpAxis::kAuto) {
    info.up_axis = mesh.up_axis == UpAxis::kY ? 'y' : 'z';
    info.up_why =
        fmt::format("the scene: {}: {} (the file's metadata, if any, ignored)", key, info.up_axis);
    return;
  }
  if (ext == ".dae") {
    // assimp rotates X_UP and Z_UP into its y-up output; the file's axis is the one read.
    info.up_axis = asset.up_axis == "Z_UP" ? 'z' : asset.up_axis == "X_UP" ? 'x' : 'y';
    info.up_why = asset.up_axis.empty()
                      ? "the file: COLLADA without <up_axis> (Y_UP by the COLLADA spec)"
                      : fmt::format("the file: COLLADA <up_axis>{}</up_axis>", asset.up_axis);
  } else if (treat_as_y_up) {
    info.up_axis = 'y';
    info.up_why = fmt::format("the format: {} is y-up by definition", ext.substr(1));
  } else {
    info.up_axis = 'z';
    info.up_why = fmt::format(
        "the default: z up for {} files (the robotics convention; set {} for a y-up file)",
        ext.empty() ? std::string("such") : ext.substr(1), key);
  }
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

// assimp's file access, with the checks of core's ReadFile: every file it opens (the mesh, and
// any file the mesh refers to: OBJ materials, glTF buffers, ...) must be a regular file of at
// most kMaxMeshFileBytes, and all of them together at most kMaxMeshTotalBytes; otherwise the
// open fails and the reason is kept for the message (assimp's own would be "unable to open").
class CheckedIoSystem : public Assimp::DefaultIOSystem {
 public:
  static constexpr uint64_t kMaxMeshTotalBytes = 4 * kMaxMeshFileBytes;

  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (std::strchr(mode, 'w') || std::strchr(mode, 'a') || std::strchr(mode, '+')) {
      Refuse(file, "a request to write it");
      return nullptr;
    }
    struct stat st {};
    if (::stat(file, &st) != 0) return nullptr;  // missing: assimp reports it
    if (!S_ISREG(st.st_mode)) {
      Refuse(file, S_ISDIR(st.st_mode) ? "a directory" : "not a regular file (a device or FIFO)");
      return nullptr;
    }
    const uint64_t size = static_cast<uint64_t>(st.st_size);
    if (size > kMaxMeshFileBytes) {
      Refuse(file, fmt::format("a file of {} bytes, above the cap of {}", size,
                               DescribeBytes(kMaxMeshFileBytes)));
      return nullptr;
    }
    if (total_ + size > kMaxMeshTotalBytes) {
      Refuse(file,
             fmt::format("{} bytes more than the {} all files of one mesh may hold",
                         total_ + size - kMaxMeshTotalBytes, DescribeBytes(kMaxMeshTotalBytes)));
      return nullptr;
    }
    total_ += size;
    return Assimp::DefaultIOSystem::Open(file, mode);
  }

  /// Why an open was refused ("" when none was).
  const std::string& refusal() const { return refusal_; }

 private:
  void Refuse(const char* file, const std::string& why) {
    if (refusal_.empty()) refusal_ = fmt::format("'{}' is {}", file, why);
  }
  uint64_t total_ = 0;
  std::string refusal_;
};

struct Walker {
  const aiScene* scene;
  Eigen::Matrix4d post;  // file frame (after node transforms) → metres, z up
  TriangleSoup* soup;
  MaterialId material;
  const MeshSource* source;
  std::string key;  // the scene key that names the file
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
          // Embree and Bullet need finite coordinates, and the grid a bounded extent.
          if (!(q.head<3>().array().abs() <= kMaxCoordinate_m).all())
            ThrowInputError(
                source->ref.file, source->ref.line, key,
                fmt::format("'{}' whose vertex {} of mesh '{}' is ({}, {}, {}) m in the scene "
                            "(file ({}, {}, {}))",
                            source->path, face.mIndices[k], mesh->mName.C_Str(), q.x(), q.y(),
                            q.z(), p.x, p.y, p.z),
                fmt::format("finite vertices within {} m of the origin (after unit_scale, the "
                            "file's unit and transforms)",
                            kMaxCoordinate_m));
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

size_t ImportMesh(const MeshSource& mesh, TriangleSoup& soup, MeshImportInfo* info) {
  const std::string key = mesh.ref.key.empty() ? "file" : mesh.ref.key;
  // The mesh itself as every file drnsim reads: a regular file under the cap (a symlink loop,
  // a device or a folder is the input's fault, named with the key).
  CheckReadableFile(mesh.path, kMaxMeshFileBytes, NamedBy{mesh.ref.file, mesh.ref.line, key});

  Assimp::Importer importer;
  auto* io = new CheckedIoSystem;  // owned by the importer
  importer.SetIOHandler(io);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const bool y_up_output = ImporterOutputsYUp(mesh.path);
  // An explicit up_axis replaces the file's metadata: COLLADA's rotation is switched off and
  // the raw coordinates are read in the axis the scene file names.
  if (mesh.up_axis != UpAxis::kAuto)
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* ai = importer.ReadFile(
      mesh.path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!io->refusal().empty())
    ThrowInputError(mesh.ref.file, mesh.ref.line, key,
                    fmt::format("'{}', for which {}", mesh.path, io->refusal()),
                    fmt::format("mesh files that are regular files of at most {} each",
                                DescribeBytes(kMaxMeshFileBytes)));
  if (!ai || !ai->mRootNode)
    ThrowInputError(
        mesh.ref.file, mesh.ref.line, key,
        fmt::format("'{}', which assimp cannot read ({})", mesh.path, importer.GetErrorString()),
        "a mesh file in a format assimp reads");
  // The file's unit: COLLADA's <unit meter> is assimp's scale of the root node (with the
  // up-axis rotation), FBX's is the metadata UnitScaleFactor. A unit that is not a positive
  // finite number mirrors, collapses or blows up the building.
  double file_unit_m = 1.0;
  {
    const Eigen::Matrix4d root = ToEigen(ai->mRootNode->mTransformation);
    const double det = root.topLeftCorner<3, 3>().determinant();
    if (!(std::isfinite(det) && det > 0))
      ThrowInputError(mesh.ref.file, mesh.ref.line, key,
                      fmt::format("'{}' whose root transform (the file's unit, e.g. COLLADA's "
                                  "<unit meter>) has determinant {}",
                                  mesh.path, det),
                      "a positive, finite unit (metres per file unit)");
    file_unit_m = std::cbrt(det);
    double unit = 1.0;
    float unit_f = 1.0f;
    if (ai->mMetaData && (ai->mMetaData->Get("UnitScaleFactor", unit) ||
                          (ai->mMetaData->Get("UnitScaleFactor", unit_f) && (unit = unit_f, true))))
      if (!(std::isfinite(unit) && unit > 0))
        ThrowInputError(mesh.ref.file, mesh.ref.line, key,
                        fmt::format("'{}' with the unit (UnitScaleFactor) {}", mesh.path, unit),
                        "a positive, finite unit");
  }

  const bool treat_as_y_up =
      mesh.up_axis == UpAxis::kY || (mesh.up_axis == UpAxis::kAuto && y_up_output);

  Eigen::Matrix4d axis = Eigen::Matrix4d::Identity();
  if (treat_as_y_up) {
    // y-up → z-up: rotation of +90° about x, (x, y, z) → (x, −z, y).
    axis << 1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1;
  }
  Eigen::Matrix4d scale = Eigen::Matrix4d::Identity();
  scale.topLeftCorner<3, 3>() *= mesh.unit_scale;

  const size_t first_vertex = soup.vertices.size();
  Walker w{ai, mesh.transform * scale * axis, &soup, soup.InternMaterial(mesh.material), &mesh,
           key};
  w.Visit(ai->mRootNode, Eigen::Matrix4d::Identity());
  if (w.added == 0)
    ThrowInputError(mesh.ref.file, mesh.ref.line, key,
                    fmt::format("'{}' with no non-degenerate triangles", mesh.path),
                    "a mesh with at least one triangle");
  if (info) {
    info->path = mesh.path;
    info->key = key;
    info->up_axis_key = mesh.up_axis_key.empty() ? "up_axis" : mesh.up_axis_key;
    info->triangles = w.added;
    info->bounds = Aabb{};
    for (size_t v = first_vertex; v < soup.vertices.size(); ++v)
      info->bounds.Extend(soup.vertices[v].cast<double>());
    DescribeUnitsAndAxis(mesh, file_unit_m, treat_as_y_up, *info);
  }
  return w.added;
}

}  // namespace drnsim::scene
