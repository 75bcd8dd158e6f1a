#include "drnsim/scene/sdf_import.h"

#include <fmt/format.h>
#include <fnmatch.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sdf/sdf.hh>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "drnsim/scene/mesh_import.h"

namespace drnsim::scene {
namespace fs = std::filesystem;
namespace {

// Bounds on what one world may ask for (docs/scene-format.md, "Limits"): far above a building
// (the TurtleBot3 house has 60 shapes), below what the soup's memory can take.
constexpr uint64_t kMaxSdfFileBytes = 64 * kMiB;
constexpr size_t kMaxSdfShapes = 1'000'000;
constexpr size_t kMaxSdfMeshes = 4096;

using Pose = Eigen::Isometry3d;

Pose ToEigen(const ignition::math::Pose3d& p) {
  Pose x = Pose::Identity();
  x.translation() = Eigen::Vector3d(p.Pos().X(), p.Pos().Y(), p.Pos().Z());
  x.linear() = Eigen::Quaterniond(p.Rot().W(), p.Rot().X(), p.Rot().Y(), p.Rot().Z())
                   .normalized()
                   .toRotationMatrix();
  return x;
}

bool IsDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}
bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::string JoinDirs(const std::vector<std::string>& dirs) {
  std::string s;
  for (const auto& d : dirs) s += (s.empty() ? "" : ", ") + d;
  return s.empty() ? "none" : s;
}

class Importer {
 public:
  Importer(const SdfWorldSource& source, TriangleSoup& soup, GeometryReport& report,
           const SdfImportOptions& options)
      : src_(source),
        soup_(soup),
        report_(report),
        options_(options),
        dirs_(SdfModelPaths(source, options)) {}

  // `model://NAME/rest` → DIR/NAME/rest in the first model folder that has it; `file://` and
  // plain paths: absolute, or relative to the SDF file that names them. "" = unresolved.
  std::string Resolve(const std::string& uri, const std::string& from_file) const {
    constexpr std::string_view kModel = "model://", kFile = "file://";
    if (uri.starts_with(kModel)) {
      const std::string rest = uri.substr(kModel.size());
      if (rest.empty()) return "";
      for (const auto& d : dirs_) {
        const fs::path p = fs::path(d) / rest;
        if (IsFile(p) || IsDir(p)) return p.lexically_normal().string();
      }
      return "";
    }
    std::string path = uri;
    if (uri.starts_with(kFile))
      path = uri.substr(kFile.size());
    else if (uri.find("://") != std::string::npos)
      return "";  // http(s), package, …: never fetched
    if (path.empty()) return "";
    fs::path p(path);
    if (p.is_relative()) {
      const fs::path base =
          from_file.empty() ? fs::path(src_.path).parent_path() : fs::path(from_file).parent_path();
      p = base / p;
    }
    return IsFile(p) || IsDir(p) ? p.lexically_normal().string() : "";
  }

  size_t Run() {
    CheckReadableFile(src_.path, kMaxSdfFileBytes,
                      NamedBy{src_.ref.file, src_.ref.line, src_.ref.key});
    // libsdformat keeps global state (its console); one world at a time.
    static std::mutex mutex;
    std::lock_guard lock(mutex);
    static std::once_flag quiet;
    // Its console would print every error to stderr; drnsim reports them itself.
    std::call_once(quiet, [] { sdf::Console::Instance()->SetQuiet(true); });

    sdf::ParserConfig config;
    // The only way libsdformat finds an <include>: this callback, which looks in the model
    // paths and the file system and never fetches (a Fuel URL stays unresolved: a warning).
    config.SetFindCallback([this](const std::string& uri) { return Resolve(uri, ""); });
    config.SetWarningsPolicy(sdf::EnforcementPolicy::LOG);
    config.SetDeprecatedElementsPolicy(sdf::EnforcementPolicy::LOG);
    config.SetUnrecognizedElementsPolicy(sdf::EnforcementPolicy::LOG);
    sdf::Root root;
    sdf::Errors errors;
    try {
      errors = root.Load(src_.path, config);
    } catch (const std::exception& e) {  // libsdformat throws for some malformed values
      Fail(fmt::format("'{}', which libsdformat refuses ({})", src_.path, e.what()));
    }
    for (const auto& e : errors) {
      const std::string where =
          (e.FilePath() ? *e.FilePath() : src_.path) +
          (e.LineNumber() ? ":" + std::to_string(*e.LineNumber()) : std::string());
      if (e.Code() == sdf::ErrorCode::URI_LOOKUP) {
        Warn(
            fmt::format("{}: an <include> skipped: {} (drnsim never downloads; model paths: "
                        "{})",
                        where, e.Message(), JoinDirs(dirs_)));
        continue;
      }
      Fail(fmt::format("'{}', which libsdformat refuses at {}: {}", src_.path, where, e.Message()));
    }
    if (root.WorldCount() > 0) {
      const sdf::World* w = root.WorldByIndex(0);
      for (uint64_t i = 0; i < w->ModelCount(); ++i)
        Model(*w->ModelByIndex(i), Pose::Identity(), "");
    } else if (root.Model()) {
      Model(*root.Model(), Pose::Identity(), "");
    } else {
      Fail(fmt::format("'{}' with neither a <world> nor a <model>", src_.path));
    }
    if (added_ == 0)
      Fail(fmt::format(
          "'{}' with no {} geometry that yields a triangle", src_.path,
          src_.geometry_source == SdfGeometrySource::kCollision ? "collision" : "visual"));
    report_.sdf_triangles += added_;
    report_.sdf_primitives += shapes_;
    return added_;
  }

 private:
  [[noreturn]] void Fail(const std::string& got) const {
    ThrowInputError(src_.ref.file, src_.ref.line, src_.ref.key, got,
                    "an SDF world (or model) libsdformat 12 reads, with at least one triangle");
  }
  void Warn(std::string w) { report_.warnings.push_back(std::move(w)); }

  // A resolved pose relative to the element's default frame (its parent), SDFormat's own
  // semantics of relative_to and placement frames; the raw pose where no graph resolves it.
  template <typename E>
  Pose LocalPose(const E& e, const std::string& what) {
    ignition::math::Pose3d p;
    const sdf::Errors errs = e.SemanticPose().Resolve(p);
    if (!errs.empty()) {
      if (!e.PoseRelativeTo().empty())
        Fail(fmt::format("'{}' where the pose of {} relative to '{}' cannot be resolved ({})",
                         src_.path, what, e.PoseRelativeTo(), errs.front().Message()));
      p = e.RawPose();
    }
    const Pose x = ToEigen(p);
    if (!x.matrix().allFinite())
      Fail(fmt::format("'{}' where {} has a pose that is not finite", src_.path, what));
    return x;
  }

  void Model(const sdf::Model& m, const Pose& parent, const std::string& scope) {
    const std::string name = scope.empty() ? m.Name() : scope + "::" + m.Name();
    const Pose x_wm = parent * LocalPose(m, "model '" + name + "'");
    for (uint64_t i = 0; i < m.LinkCount(); ++i) {
      const sdf::Link& l = *m.LinkByIndex(i);
      const std::string link = name + "::" + l.Name();
      const Pose x_wl = x_wm * LocalPose(l, "link '" + link + "'");
      const MaterialId mat = soup_.InternMaterial(MaterialOf(link));
      if (src_.geometry_source == SdfGeometrySource::kCollision) {
        for (uint64_t c = 0; c < l.CollisionCount(); ++c) {
          const sdf::Collision& col = *l.CollisionByIndex(c);
          const std::string what = fmt::format("collision '{}' of link '{}'", col.Name(), link);
          Geometry(*col.Geom(), x_wl * LocalPose(col, what), mat, link, what);
        }
      } else {
        for (uint64_t v = 0; v < l.VisualCount(); ++v) {
          const sdf::Visual& vis = *l.VisualByIndex(v);
          const std::string what = fmt::format("visual '{}' of link '{}'", vis.Name(), link);
          Geometry(*vis.Geom(), x_wl * LocalPose(vis, what), mat, link, what);
        }
      }
    }
    for (uint64_t i = 0; i < m.ModelCount(); ++i) Model(*m.ModelByIndex(i), x_wm, name);
  }

  std::string MaterialOf(const std::string& link) const {
    for (const auto& r : src_.materials_by_name)
      if (::fnmatch(r.pattern.c_str(), link.c_str(), 0) == 0) return r.material;
    return "default";
  }

  // A vertex in the scene, checked as every imported vertex is (docs/scene-format.md, Limits).
  Eigen::Vector3f Place(const Pose& x, const Eigen::Vector3d& p, const std::string& what) const {
    const Eigen::Vector3d q = x * p;
    if (!(q.array().abs() <= kMaxCoordinate_m).all())
      Fail(fmt::format("'{}' where {} has a vertex at ({}, {}, {}) m", src_.path, what, q.x(),
                       q.y(), q.z()));
    return q.cast<float>();
  }

  void Tri(const Pose& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
           const Eigen::Vector3d& c, MaterialId mat, const std::string& what) {
    if (soup_.AddTriangle(Place(x, a, what), Place(x, b, what), Place(x, c, what), mat)) ++added_;
  }
  // A planar quad a b c d (counter-clockwise seen from its outside) as two triangles.
  void Quad(const Pose& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
            const Eigen::Vector3d& c, const Eigen::Vector3d& d, MaterialId mat,
            const std::string& what) {
    Tri(x, a, b, c, mat, what);
    Tri(x, a, c, d, mat, what);
  }

  double Length(double v, const std::string& what, const char* field) const {
    if (!(std::isfinite(v) && v > 0 && v <= 2 * kMaxCoordinate_m))
      Fail(fmt::format("'{}' where {} has {} {}", src_.path, what, field, v));
    return v;
  }

  void Geometry(const sdf::Geometry& g, const Pose& x, MaterialId mat, const std::string& link,
                const std::string& what) {
    if (g.Type() == sdf::GeometryType::EMPTY) return;
    if (g.Type() != sdf::GeometryType::MESH && ++shapes_ > kMaxSdfShapes)
      Fail(fmt::format("'{}' with more than {} primitive shapes", src_.path, kMaxSdfShapes));
    switch (g.Type()) {
      case sdf::GeometryType::BOX: {
        const auto s = g.BoxShape()->Size();
        const Eigen::Vector3d h(Length(s.X(), what, "box size x") / 2,
                                Length(s.Y(), what, "box size y") / 2,
                                Length(s.Z(), what, "box size z") / 2);
        auto c = [&](int i, int j, int k) {
          return Eigen::Vector3d(i ? h.x() : -h.x(), j ? h.y() : -h.y(), k ? h.z() : -h.z());
        };
        Quad(x, c(0, 0, 0), c(0, 1, 0), c(1, 1, 0), c(1, 0, 0), mat, what);  // -z
        Quad(x, c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1), mat, what);  // +z
        Quad(x, c(0, 0, 0), c(1, 0, 0), c(1, 0, 1), c(0, 0, 1), mat, what);  // -y
        Quad(x, c(0, 1, 0), c(0, 1, 1), c(1, 1, 1), c(1, 1, 0), mat, what);  // +y
        Quad(x, c(0, 0, 0), c(0, 0, 1), c(0, 1, 1), c(0, 1, 0), mat, what);  // -x
        Quad(x, c(1, 0, 0), c(1, 1, 0), c(1, 1, 1), c(1, 0, 1), mat, what);  // +x
        return;
      }
      case sdf::GeometryType::CYLINDER: {
        const double r = Length(g.CylinderShape()->Radius(), what, "radius");
        const double h = Length(g.CylinderShape()->Length(), what, "length") / 2;
        for (int i = 0; i < kSdfRoundSides; ++i) {
          const double a0 = 2 * M_PI * i / kSdfRoundSides, a1 = 2 * M_PI * (i + 1) / kSdfRoundSides;
          const Eigen::Vector3d p0(r * std::cos(a0), r * std::sin(a0), 0);
          const Eigen::Vector3d p1(r * std::cos(a1), r * std::sin(a1), 0);
          const Eigen::Vector3d dz(0, 0, h);
          Quad(x, p0 - dz, p1 - dz, p1 + dz, p0 + dz, mat, what);
          Tri(x, dz, p0 + dz, p1 + dz, mat, what);
          Tri(x, -dz, p1 - dz, p0 - dz, mat, what);
        }
        return;
      }
      case sdf::GeometryType::SPHERE: {
        const double r = Length(g.SphereShape()->Radius(), what, "radius");
        constexpr int kStacks = kSdfRoundSides / 2;
        auto p = [&](int st, int sl) {
          const double th = M_PI * st / kStacks, ph = 2 * M_PI * sl / kSdfRoundSides;
          return Eigen::Vector3d(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph),
                                 r * std::cos(th));
        };
        for (int st = 0; st < kStacks; ++st)
          for (int sl = 0; sl < kSdfRoundSides; ++sl) {
            // The poles' degenerate halves are dropped by AddTriangle.
            Tri(x, p(st, sl), p(st + 1, sl), p(st + 1, sl + 1), mat, what);
            Tri(x, p(st, sl), p(st + 1, sl + 1), p(st, sl + 1), mat, what);
          }
        return;
      }
      case sdf::GeometryType::PLANE: {
        // docs/scene-format.md: an SDF plane is infinite for Gazebo's physics; drnsim makes it
        // the finite quad of its <size>, centred on the frame's origin, normal <normal>.
        const auto n_ = g.PlaneShape()->Normal();
        const auto s = g.PlaneShape()->Size();
        Eigen::Vector3d n(n_.X(), n_.Y(), n_.Z());
        if (!(n.allFinite() && n.norm() > 0))
          Fail(fmt::format("'{}' where {} has the plane normal ({}, {}, {})", src_.path, what,
                           n.x(), n.y(), n.z()));
        n.normalize();
        // An in-plane axis: x for a floor-like plane, else z projected onto the plane.
        const Eigen::Vector3d a =
            std::abs(n.z()) > 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
        const Eigen::Vector3d u = (a - a.dot(n) * n).normalized();
        const Eigen::Vector3d v = n.cross(u);
        const double hu = Length(s.X(), what, "plane size x") / 2;
        const double hv = Length(s.Y(), what, "plane size y") / 2;
        Quad(x, -hu * u - hv * v, hu * u - hv * v, hu * u + hv * v, -hu * u + hv * v, mat, what);
        return;
      }
      case sdf::GeometryType::MESH: {
        MeshGeometry(*g.MeshShape(), x, link, what);
        return;
      }
      default:
        Warn(
            fmt::format("{}: {} skipped: its geometry (capsule, ellipsoid, heightmap, "
                        "polyline) is not supported, only box, cylinder, sphere, plane, mesh",
                        src_.path, what));
        --shapes_;
        return;
    }
  }

  void MeshGeometry(const sdf::Mesh& m, const Pose& x, const std::string& link,
                    const std::string& what) {
    const std::string path = Resolve(m.Uri(), m.FilePath());
    if (path.empty() || !IsFile(path)) {
      Warn(fmt::format(
          "{}: the mesh '{}' of {} skipped: the URI cannot be resolved (model "
          "paths: {}; drnsim never downloads)",
          m.FilePath().empty() ? src_.path : m.FilePath(), m.Uri(), what, JoinDirs(dirs_)));
      return;
    }
    if (++meshes_ > kMaxSdfMeshes)
      Fail(fmt::format("'{}' with more than {} mesh geometries", src_.path, kMaxSdfMeshes));
    if (!m.Submesh().empty())
      Warn(
          fmt::format("{}: the <submesh> '{}' of {} is not supported: the whole mesh '{}' is "
                      "used",
                      src_.path, m.Submesh(), what, m.Uri()));
    const auto s = m.Scale();
    const Eigen::Vector3d scale(Length(s.X(), what, "mesh scale x"),
                                Length(s.Y(), what, "mesh scale y"),
                                Length(s.Z(), what, "mesh scale z"));
    if (!options_.import_meshes) return;
    MeshSource mesh;
    mesh.path = path;
    mesh.up_axis = src_.mesh_up_axis;
    mesh.up_axis_key = "geometry.sdf_mesh_up_axis";
    // The SDF's per-axis <scale> acts in the mesh's frame, after its unit and up axis.
    Eigen::Matrix4d t = x.matrix();
    t.topLeftCorner<3, 3>() = x.linear() * scale.asDiagonal();
    mesh.transform = t;
    mesh.material = MaterialOf(link);
    mesh.ref = src_.ref;
    MeshImportInfo info;
    added_ += ImportMesh(mesh, soup_, &info);
    info.key = fmt::format("{} ({}, '{}')", src_.ref.key, what, m.Uri());
    report_.meshes.push_back(std::move(info));
  }

  const SdfWorldSource& src_;
  TriangleSoup& soup_;
  GeometryReport& report_;
  const SdfImportOptions& options_;
  std::vector<std::string> dirs_;
  size_t added_ = 0;
  size_t shapes_ = 0;
  size_t meshes_ = 0;
};

}  // namespace

std::vector<std::string> SdfModelPaths(const SdfWorldSource& source,
                                       const SdfImportOptions& options) {
  std::vector<std::string> dirs = source.model_paths;
  if (options.env_model_paths) {
    dirs.insert(dirs.end(), options.env_model_paths->begin(), options.env_model_paths->end());
  } else if (const char* env = std::getenv("GAZEBO_MODEL_PATH"); env && *env) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const size_t colon = rest.find(':');
      const std::string_view d = rest.substr(0, colon);
      if (!d.empty()) dirs.emplace_back(d);
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  return dirs;
}

size_t ImportSdfWorld(const SdfWorldSource& source, TriangleSoup& soup, GeometryReport& report,
                      const SdfImportOptions& options) {
  return Importer(source, soup, report, options).Run();
}

}  // namespace drnsim::scene
