#include "drnsim/scene/scene_file.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "data_dir_default.h"
#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "drnsim/core/yaml_reader.h"
#include "drnsim/scene/mesh_import.h"
#include "drnsim/scene/plan_extrude.h"
#include "drnsim/scene/sdf_import.h"

namespace drnsim::scene {
namespace fs = std::filesystem;
namespace {

// Counts of list entries: far above any building, below what quadratic checks (one UAV per
// cell), per-target caches (cells × targets) and 16-bit material ids can take. 64 targets is
// the bandit's limit (learning/bandit.h).
constexpr size_t kMaxGeometrySources = 1024;  // meshes + plans
constexpr size_t kMaxUavStarts = 1024;
constexpr size_t kMaxTargets = 64;
constexpr size_t kMaxScatterers = 100'000;
constexpr size_t kMaxMaterials = 1024;

// A list of mappings of at most `max` entries.
std::vector<YamlMap> BoundedList(YamlMap& m, const std::string& key, size_t max) {
  std::vector<YamlMap> list = m.GetMapList(key);
  if (list.size() > max)
    m.Fail(key, fmt::format("a list of {} entries", list.size()), fmt::format("at most {}", max));
  return list;
}

SourceRef RefOf(const YamlMap& m, const std::string& key) {
  return SourceRef{m.file(), m.LineOf(key), m.KeyPath(key)};
}

// fs::exists without its exception for a path the system refuses to look up (a name longer
// than NAME_MAX, a symlink loop): such a path names no file, an InputError at the caller.
bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

std::string Resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

NamedBy ByOf(const SourceRef& ref) { return NamedBy{ref.file, ref.line, ref.key}; }

double Positive(YamlMap& m, const std::string& key, double fallback, const char* what) {
  double v = m.GetDouble(key, fallback);
  if (!(v > 0)) m.Fail(key, fmt::format("{}", v), what);
  return v;
}

// A positive length no larger than the scene's coordinate range.
double PositiveLength(YamlMap& m, const std::string& key, double fallback, const char* what) {
  double v = m.GetDouble(key, fallback);
  if (!(v > 0 && v <= kMaxCoordinate_m))
    m.Fail(key, fmt::format("{}", v), fmt::format("{} (at most {} m)", what, kMaxCoordinate_m));
  return v;
}

double InRange(YamlMap& m, const std::string& key, double fallback, double lo, double hi) {
  double v = m.GetDouble(key, fallback);
  if (v < lo || v > hi)
    m.Fail(key, fmt::format("{}", v), fmt::format("a number in [{}, {}]", lo, hi));
  return v;
}

// A number in (lo, hi]: frequencies, bandwidths, spacings (0 is never meaningful).
double InHalfOpen(YamlMap& m, const std::string& key, double fallback, double lo, double hi,
                  const char* unit) {
  double v = m.GetDouble(key, fallback);
  if (!(v > lo && v <= hi))
    m.Fail(key, fmt::format("{}", v), fmt::format("a number in ({}, {}] {}", lo, hi, unit));
  return v;
}

// Coordinates in metres: each within kMaxCoordinate_m of the origin.
template <size_t N>
std::array<double, N> Coordinates(YamlMap& m, const std::string& key,
                                  std::optional<std::array<double, N>> fallback) {
  auto v = m.GetVector<N>(key, fallback);
  for (double x : v)
    if (std::abs(x) > kMaxCoordinate_m)
      m.Fail(key, fmt::format("{}", x),
             fmt::format("coordinates within {} m of the origin", kMaxCoordinate_m));
  return v;
}

// Levels in dB or dBm (kMaxLevel_db).
double Level(YamlMap& m, const std::string& key, double fallback) {
  return InRange(m, key, fallback, -kMaxLevel_db, kMaxLevel_db);
}

Eigen::Matrix4d ParseTransform(YamlMap t) {
  t.ExpectOnly({"translation_m", "rotation_deg", "scale"});
  auto tr = Coordinates<3>(t, "translation_m", std::array<double, 3>{0, 0, 0});
  auto rot = t.GetVector<3>("rotation_deg", std::array<double, 3>{0, 0, 0});
  // scale: one factor, or one per axis [sx, sy, sz] (docs/scene-format.md), applied first.
  double scale = 1.0;
  std::optional<Eigen::Vector3d> axis_scale;
  if (t.Has("scale") && t.node()["scale"].IsSequence()) {
    auto s = t.GetVector<3>("scale");
    for (double v : s)
      if (!(v > 0 && v <= kMaxCoordinate_m))
        t.Fail("scale", fmt::format("{}", v),
               "a positive number or a list [sx, sy, sz] of positive numbers");
    axis_scale = Eigen::Vector3d(s[0], s[1], s[2]);
  } else {
    scale = t.GetDouble("scale", 1.0);
    if (!(scale > 0))
      t.Fail("scale", fmt::format("{}", scale),
             "a positive number or a list [sx, sy, sz] of positive numbers");
  }
  t.Finish();
  constexpr double kDeg = M_PI / 180.0;
  // Extrinsic x, then y, then z rotation (roll, pitch, yaw).
  Eigen::Matrix3d r = (Eigen::AngleAxisd(rot[2] * kDeg, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(rot[1] * kDeg, Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(rot[0] * kDeg, Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (axis_scale)
    m.topLeftCorner<3, 3>() = r * axis_scale->asDiagonal();
  else
    m.topLeftCorner<3, 3>() = r * scale;  // as before per-axis scales: results unchanged
  m.topRightCorner<3, 1>() = Eigen::Vector3d(tr[0], tr[1], tr[2]);
  return m;
}

UpAxis ParseUpAxis(YamlMap& m, const std::string& key) {
  std::string up = m.GetString(key, "auto");
  if (up == "auto") return UpAxis::kAuto;
  if (up == "y" || up == "Y") return UpAxis::kY;
  if (up == "z" || up == "Z") return UpAxis::kZ;
  m.Fail(key, fmt::format("'{}'", up), "one of: auto, y, z");
}

MeshSource ParseMesh(YamlMap m, const std::string& base_dir) {
  m.ExpectOnly({"file", "unit_scale", "up_axis", "transform", "material"});
  MeshSource mesh;
  mesh.ref = RefOf(m, "file");
  mesh.path = Resolve(base_dir, m.GetString("file"));
  mesh.unit_scale = Positive(m, "unit_scale", 1.0, "a positive number (metres per file unit)");
  mesh.up_axis = ParseUpAxis(m, "up_axis");
  mesh.up_axis_key = m.KeyPath("up_axis");
  if (m.Has("transform")) mesh.transform = ParseTransform(m.GetMap("transform"));
  mesh.material = m.GetString("material", "default");
  m.Finish();
  return mesh;
}

// A list of strings (model paths).
std::vector<std::string> StringList(YamlMap& m, const std::string& key, size_t max) {
  std::vector<std::string> out;
  if (!m.Has(key)) return out;
  const YAML::Node n = m.node()[key];
  if (!n.IsSequence()) m.Fail(key, DescribeNode(n), "a list of folder paths");
  if (n.size() > max)
    m.Fail(key, fmt::format("a list of {} entries", n.size()), fmt::format("at most {}", max));
  for (const auto& e : n) {
    if (!e.IsScalar() || e.Scalar().empty())
      m.Fail(key, DescribeNode(e), "a list of folder paths (strings)");
    out.push_back(e.Scalar());
  }
  return out;
}

// geometry.sdf_world and its keys (docs/scene-format.md, "geometry.sdf_world").
SdfWorldSource ParseSdfWorld(YamlMap& geo, const std::string& base_dir) {
  SdfWorldSource w;
  w.ref = RefOf(geo, "sdf_world");
  w.path = Resolve(base_dir, geo.GetString("sdf_world"));
  CheckReadableFile(w.path, kMaxPlanFileBytes, ByOf(w.ref));
  for (const auto& d : StringList(geo, "model_paths", 64)) {
    const std::string dir = Resolve(base_dir, d);
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      geo.Fail("model_paths", fmt::format("'{}' (not a folder)", dir),
               "folders that hold Gazebo models (DIR/NAME/model.config)");
    w.model_paths.push_back(dir);
  }
  const std::string src = geo.GetString("geometry_source", "collision");
  if (src == "collision")
    w.geometry_source = SdfGeometrySource::kCollision;
  else if (src == "visual")
    w.geometry_source = SdfGeometrySource::kVisual;
  else
    geo.Fail("geometry_source", fmt::format("'{}'", src), "one of: collision, visual");
  for (auto& r : BoundedList(geo, "materials_by_name", kMaxMaterials)) {
    r.ExpectOnly({"pattern", "material"});
    SdfMaterialRule rule;
    rule.ref = RefOf(r, "pattern");
    rule.pattern = r.GetString("pattern");
    rule.material = r.GetString("material");
    if (rule.pattern.empty()) r.Fail("pattern", "''", "a glob on model::link names");
    r.Finish();
    w.materials_by_name.push_back(rule);
  }
  w.mesh_up_axis = ParseUpAxis(geo, "sdf_mesh_up_axis");
  return w;
}

PlanSource ParsePlan(YamlMap m, const std::string& base_dir, double grid_cell_m) {
  m.ExpectOnly({"ascii", "ascii_file", "ros_map", "cell_m", "unknown", "origin_m", "wall_height_m",
                "floor", "ceiling", "wall_material", "floor_material", "ceiling_material"});
  PlanSource plan;
  int sources = int(m.Has("ascii")) + int(m.Has("ascii_file")) + int(m.Has("ros_map"));
  if (sources != 1)
    m.FailHere(fmt::format("{} plan sources", sources),
               "exactly one of: ascii (inline text), ascii_file, ros_map (map_server YAML)");
  if (m.Has("ascii")) {
    plan.ref = RefOf(m, "ascii");
    plan.ascii = m.GetString("ascii");
  } else if (m.Has("ascii_file")) {
    plan.ref = RefOf(m, "ascii_file");
    std::string p = Resolve(base_dir, m.GetString("ascii_file"));
    plan.ascii = ReadFile(p, kMaxPlanFileBytes, ByOf(plan.ref));
  } else {
    plan.kind = PlanSource::Kind::kRosMap;
    plan.ref = RefOf(m, "ros_map");
    plan.ros_yaml_path = Resolve(base_dir, m.GetString("ros_map"));
    CheckReadableFile(plan.ros_yaml_path, kMaxYamlFileBytes, ByOf(plan.ref));
  }
  plan.cell_m = PositiveLength(m, "cell_m", grid_cell_m, "a positive cell size in metres");
  if (plan.kind == PlanSource::Kind::kRosMap && m.Has("cell_m"))
    m.Fail("cell_m", "a cell size for a ROS map", "none (the map's YAML gives its resolution)");
  plan.unknown_is_wall = m.GetString("unknown", "free") == "wall";
  if (m.Has("unknown") && m.GetString("unknown") != "wall" && m.GetString("unknown") != "free")
    m.Fail("unknown", fmt::format("'{}'", m.GetString("unknown")), "free or wall");
  if (plan.kind != PlanSource::Kind::kRosMap && m.Has("unknown"))
    m.Fail("unknown", "a setting for an ASCII plan", "none (ROS maps only)");
  auto o = Coordinates<2>(m, "origin_m", std::array<double, 2>{0, 0});
  plan.origin_m = {o[0], o[1]};
  plan.wall_height_m = PositiveLength(m, "wall_height_m", 3.0, "a positive height in metres");
  plan.floor = m.GetBool("floor", true);
  plan.ceiling = m.GetBool("ceiling", true);
  plan.wall_material = m.GetString("wall_material", "wall");
  plan.floor_material = m.GetString("floor_material", "floor");
  plan.ceiling_material = m.GetString("ceiling_material", "ceiling");
  m.Finish();
  return plan;
}

// A placement: exactly one of cell, position_m, mark (a letter of an ASCII plan).
Placement ParsePlacement(YamlMap& m, const std::vector<PlanSource>& plans, double grid_cell_m) {
  Placement p;
  int n = int(m.Has("cell")) + int(m.Has("position_m")) + int(m.Has("mark"));
  if (n != 1)
    m.FailHere(fmt::format("{} of cell / position_m / mark", n),
               "exactly one of: cell [x, y], position_m [x, y] or [x, y, z], mark (plan letter)");
  if (m.Has("cell")) {
    p.ref = RefOf(m, "cell");
    std::vector<double> c = m.GetNumberList("cell", 2, std::nullopt);
    for (double v : c)
      if (v != std::floor(v) || std::abs(v) > 1e9)  // int(v) below must be defined
        m.Fail("cell", fmt::format("{}", v), "integer cell coordinates");
    p.cell = Eigen::Vector2i(int(c[0]), int(c[1]));
  } else if (m.Has("position_m")) {
    p.ref = RefOf(m, "position_m");
    std::vector<double> v = m.GetNumberList("position_m", 0, std::nullopt);
    if (v.size() != 2 && v.size() != 3)
      m.Fail("position_m", fmt::format("a list of {} numbers", v.size()), "[x, y] or [x, y, z]");
    for (double x : v)
      if (std::abs(x) > kMaxCoordinate_m)
        m.Fail("position_m", fmt::format("{}", x),
               fmt::format("coordinates within {} m of the origin", kMaxCoordinate_m));
    p.position_m = Eigen::Vector3d(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
    p.z_given = v.size() == 3;
  } else {
    p.ref = RefOf(m, "mark");
    std::string mark = m.GetString("mark");
    for (const auto& plan : plans) {
      if (plan.kind != PlanSource::Kind::kAscii) continue;
      PlanRaster r = ParseAsciiPlan(plan.ascii, plan.cell_m > 0 ? plan.cell_m : grid_cell_m,
                                    plan.origin_m, plan.ref);
      for (const auto& [c, xy] : r.marks) {
        if (mark.size() == 1 && c == mark[0]) {
          p.position_m = Eigen::Vector3d(r.origin_m.x() + (xy.x() + 0.5) * r.cell_m,
                                         r.origin_m.y() + (xy.y() + 0.5) * r.cell_m, 0.0);
          return p;
        }
      }
    }
    m.Fail("mark", fmt::format("'{}'", mark), "a letter that appears in an ASCII plan");
  }
  return p;
}

void ParseRadio(YamlMap m, RadioParams& r) { params::Read(m, Fields(r)); }

void ParseRadar(YamlMap m, RadarParams& r) {
  params::Read(m, Fields(r));
  // Beams steer from −(N − 1)·step/2 to +(N − 1)·step/2: within the front half-space.
  if ((r.num_beams - 1) * r.beam_step_deg / 2 > 90)
    m.Fail(m.Has("beam_step_deg") ? "beam_step_deg" : "num_beams",
           fmt::format("{} beams {} degrees apart (steering to ±{} degrees)", r.num_beams,
                       r.beam_step_deg, (r.num_beams - 1) * r.beam_step_deg / 2),
           "(num_beams − 1) · beam_step_deg / 2 <= 90 degrees");
  // The range bins T_f · W of one scan (a mission sets T_f from its radar.range_m).
  const double bins = r.frame_s * r.bandwidth_hz;  // rounded to the nearest integer
  if (!(bins >= 0.5 && bins < kMaxRangeBins + 0.5))
    m.Fail(m.Has("frame_s") ? "frame_s" : "bandwidth_hz",
           fmt::format("{} s with bandwidth_hz {} Hz ({} range bins)", r.frame_s, r.bandwidth_hz,
                       bins),
           fmt::format("frame_s · bandwidth_hz between 1 and {} range bins", kMaxRangeBins));
}

// Flight mode's parameters (docs/flight.md); every key optional, the checks across keys are
// Validate's (the caller's). The radius is the UAV's collision radius of `uav:`.
void ParseFlight(YamlMap m, double uav_radius_m, FlightParams& f) {
  params::Read(m, Fields(f));
  f.radius_m = uav_radius_m;
}

}  // namespace

SceneSpec ParseSceneString(const std::string& yaml, const std::string& file,
                           const std::string& base_dir) {
  YamlMap root = YamlMap::LoadString(yaml, file);
  root.ExpectOnly({"name", "grid", "geometry", "uav", "uavs", "targets", "materials", "scatterers",
                   "radio", "radar", "flight"});
  SceneSpec spec;
  spec.file = file;
  spec.name = root.GetString("name", fs::path(file).stem().string());

  // Grid first: plans default their cell size to it.
  {
    YamlMap g = root.GetMap("grid");
    spec.grid.ref = SourceRef{file, g.line(), "grid"};
    params::Read(g, Fields(spec.grid), {"bounds_min_m", "bounds_max_m"});
    if (g.Has("bounds_min_m") != g.Has("bounds_max_m"))
      g.FailHere("only one of bounds_min_m / bounds_max_m", "both or neither");
    if (g.Has("bounds_min_m")) {
      auto lo = Coordinates<2>(g, "bounds_min_m", std::nullopt);
      auto hi = Coordinates<2>(g, "bounds_max_m", std::nullopt);
      if (!(lo[0] < hi[0] && lo[1] < hi[1]))
        g.Fail("bounds_max_m",
               fmt::format("[{}, {}] with bounds_min_m [{}, {}]", hi[0], hi[1], lo[0], lo[1]),
               "bounds_max_m greater than bounds_min_m on both axes");
      spec.grid.bounds_min_m = Eigen::Vector2d(lo[0], lo[1]);
      spec.grid.bounds_max_m = Eigen::Vector2d(hi[0], hi[1]);
    }
    g.Finish();
  }

  {
    YamlMap geo = root.GetMap("geometry");
    geo.ExpectOnly({"meshes", "plans", "sdf_world", "model_paths", "geometry_source",
                    "materials_by_name", "sdf_mesh_up_axis"});
    for (auto& m : BoundedList(geo, "meshes", kMaxGeometrySources))
      spec.meshes.push_back(ParseMesh(m, base_dir));
    for (auto& p : BoundedList(geo, "plans", kMaxGeometrySources - spec.meshes.size()))
      spec.plans.push_back(ParsePlan(p, base_dir, spec.grid.cell_m));
    if (geo.Has("sdf_world")) {
      spec.sdf_world = ParseSdfWorld(geo, base_dir);
    } else {
      for (const char* k :
           {"model_paths", "geometry_source", "materials_by_name", "sdf_mesh_up_axis"})
        if (geo.Has(k))
          geo.Fail(k, "a setting without geometry.sdf_world",
                   "geometry.sdf_world, the SDF world it applies to");
    }
    if (spec.meshes.empty() && spec.plans.empty() && !spec.sdf_world)
      ThrowInputError(file, root.Has("geometry") ? root.LineOf("geometry") : 0, "geometry",
                      "no meshes and no plans (and no sdf_world)",
                      "at least one entry in geometry.meshes or geometry.plans, or "
                      "geometry.sdf_world");
    geo.Finish();
  }

  {
    YamlMap u = root.GetMap("uav");
    params::Read(u, UavFields(spec));
    u.Finish();
  }

  for (auto& m : BoundedList(root, "uavs", kMaxUavStarts)) {
    m.ExpectOnly({"cell", "position_m", "mark", "heading_deg"});
    UavStart s;
    s.at = ParsePlacement(m, spec.plans, spec.grid.cell_m);
    s.heading_deg = InRange(m, "heading_deg", 0.0, -360, 360);
    m.Finish();
    spec.uavs.push_back(s);
  }
  int target_index = 0;
  for (auto& m : BoundedList(root, "targets", kMaxTargets)) {
    m.ExpectOnly({"cell", "position_m", "mark", "power_dbm", "name"});
    TargetSpec t;
    t.at = ParsePlacement(m, spec.plans, spec.grid.cell_m);
    t.power_dbm = Level(m, "power_dbm", 10.0);
    t.name = m.GetString("name", fmt::format("target{}", target_index++));
    m.Finish();
    spec.targets.push_back(t);
  }

  spec.materials.push_back(MaterialSpec{"default"});
  const auto materials = root.GetNamedEntries("materials");
  if (materials.size() > kMaxMaterials)
    root.Fail("materials", fmt::format("{} materials", materials.size()),
              fmt::format("at most {}", kMaxMaterials));
  for (auto& [name, node] : materials) {
    YamlMap m(node, file, "materials." + name);
    if (!node.IsMap()) m.FailHere(DescribeNode(node), "a mapping with reflectivity, wall_loss_db");
    MaterialSpec* mat = nullptr;
    for (auto& existing : spec.materials)
      if (existing.name == name) mat = &existing;
    if (!mat) {
      spec.materials.push_back(MaterialSpec{name});
      mat = &spec.materials.back();
    }
    mat->reflectivity = InRange(m, "reflectivity", mat->reflectivity, 0, 1);
    mat->wall_loss_db = InRange(m, "wall_loss_db", mat->wall_loss_db, 0, 1000);
    m.Finish();
  }

  for (auto& m : BoundedList(root, "scatterers", kMaxScatterers)) {
    m.ExpectOnly({"position_m", "rcs_m2"});
    PointScatterer s;
    s.ref = RefOf(m, "position_m");
    auto p = Coordinates<3>(m, "position_m", std::nullopt);
    s.position_m = {p[0], p[1], p[2]};
    s.rcs_m2 = InHalfOpen(m, "rcs_m2", 1.0, 0, 1e6, "m^2 (a radar cross-section)");
    m.Finish();
    spec.scatterers.push_back(s);
  }

  ParseRadio(root.GetMap("radio"), spec.radio);
  ParseRadar(root.GetMap("radar"), spec.radar);
  ParseFlight(root.GetMap("flight"), spec.uav_radius_m, spec.flight);
  try {
    spec.flight.Validate();
  } catch (const InputError& e) {
    // Validate names "flight.KEY" without a file: re-raise it at the key's line (the radius
    // is the UAV's, uav.radius_m).
    if (!e.parts() || !e.parts()->file.empty()) throw;
    const auto& p = *e.parts();
    root.FailPath(p.key == "flight.radius_m" ? "uav.radius_m" : p.key, p.got, p.expected);
  }
  root.Finish();
  return spec;
}

SceneSpec ParseSceneFile(const std::string& path) {
  if (!Exists(path))
    ThrowInputError(path, 0, "", "a path that does not exist", "a scene file (YAML)");
  std::string text = ReadFile(path, kMaxYamlFileBytes);
  std::string base = fs::path(path).has_parent_path() ? fs::path(path).parent_path().string() : ".";
  return ParseSceneString(text, path, base);
}

TriangleSoup BuildGeometry(const SceneSpec& spec, GeometryReport* report_out) {
  TriangleSoup soup;
  GeometryReport report;
  soup.InternMaterial("default");
  for (const auto& mesh : spec.meshes) {
    MeshImportInfo info;
    ImportMesh(mesh, soup, &info);
    // docs/scene-format.md, "Up axis and units": a building read on its side.
    if (std::string w = SideViewWarning(fmt::format("mesh '{}'", mesh.path), info.bounds,
                                        spec.grid.cell_m, info.up_axis_key);
        !w.empty())
      report.warnings.push_back(std::move(w));
    report.meshes.push_back(std::move(info));
  }
  if (spec.sdf_world) {
    const size_t first_mesh = report.meshes.size();
    const size_t first_vertex = soup.vertices.size();
    ImportSdfWorld(*spec.sdf_world, soup, report);
    // The world as a whole (its furniture may well be taller than wide), when it has meshes:
    // the up axis only matters for them.
    if (report.meshes.size() > first_mesh) {
      Aabb b;
      for (size_t v = first_vertex; v < soup.vertices.size(); ++v)
        b.Extend(soup.vertices[v].cast<double>());
      if (std::string w = SideViewWarning(fmt::format("the SDF world '{}'", spec.sdf_world->path),
                                          b, spec.grid.cell_m, "geometry.sdf_mesh_up_axis");
          !w.empty())
        report.warnings.push_back(std::move(w));
    }
  }
  for (const auto& plan : spec.plans) {
    PlanRaster raster = plan.kind == PlanSource::Kind::kAscii
                            ? ParseAsciiPlan(plan.ascii, plan.cell_m, plan.origin_m, plan.ref)
                            : ReadRosMap(plan.ros_yaml_path, plan.ref, plan.unknown_is_wall);
    // The plan's far corner, like every vertex, within the coordinate range.
    const Eigen::Vector2d far =
        raster.origin_m + raster.cell_m * Eigen::Vector2d(raster.width, raster.height);
    if (!(far.array().abs() <= kMaxCoordinate_m).all())
      ThrowInputError(plan.ref.file, plan.ref.line, plan.ref.key,
                      fmt::format("a plan of {} x {} cells of {} m from [{}, {}] m, reaching "
                                  "[{}, {}] m",
                                  raster.width, raster.height, raster.cell_m, raster.origin_m.x(),
                                  raster.origin_m.y(), far.x(), far.y()),
                      fmt::format("a plan within {} m of the origin", kMaxCoordinate_m));
    ExtrudePlan(raster, plan, soup);
  }
  if (soup.num_triangles() == 0)
    ThrowInputError(spec.file, 0, "geometry", "no triangles after import",
                    "meshes or plans that contain geometry");
  soup.CheckInvariants();
  for (const auto& w : report.warnings) fmt::print(stderr, "drnsim: warning: {}\n", w);
  if (report_out) *report_out = std::move(report);
  return soup;
}

namespace {
// The binary (executable or shared object) whose code holds this function: the mapping of
// /proc/self/maps that contains its address. dladdr would name the executable by argv[0],
// relative to a working directory that may have changed; the kernel's path is absolute.
fs::path BinaryOfThisCode() {
  const auto self = reinterpret_cast<uintptr_t>(&BinaryOfThisCode);
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    // start-end perms offset dev inode   path
    std::istringstream in(line);
    std::string range, perms, offset, dev, inode;
    if (!(in >> range >> perms >> offset >> dev >> inode)) continue;
    uintptr_t begin = 0, end = 0;
    const char* const last = range.data() + range.size();
    auto [dash, e1] = std::from_chars(range.data(), last, begin, 16);
    if (e1 != std::errc() || dash == last || *dash != '-') continue;
    if (std::from_chars(dash + 1, last, end, 16).ec != std::errc()) continue;
    if (self < begin || self >= end) continue;
    std::string path;
    std::getline(in >> std::ws, path);
    constexpr std::string_view kDeleted = " (deleted)";  // the file was replaced meanwhile
    if (path.ends_with(kDeleted)) path.resize(path.size() - kDeleted.size());
    return path.starts_with('/') ? fs::path(path) : fs::path();
  }
  return {};
}
}  // namespace

std::vector<DataDir> DataDirs() {
  std::vector<DataDir> dirs;
  auto add = [&dirs](fs::path p, std::string origin) {
    p = p.lexically_normal();
    if (!p.empty() && p.filename().empty()) p = p.parent_path();  // no trailing '/'
    for (const auto& d : dirs)
      if (d.path == p) return;
    dirs.push_back({std::move(p), std::move(origin)});
  };
  if (const char* env = std::getenv("DRNSIM_DATA_DIR"); env && *env) add(env, "$DRNSIM_DATA_DIR");
  // The install layout, relative to the binary: bin/ → share/drnsim for the executable, the
  // Python package's folder → share/drnsim for the extension (src/scene/CMakeLists.txt).
  if (const fs::path binary = BinaryOfThisCode(); !binary.empty()) {
    std::error_code ec;
    const bool is_executable = fs::equivalent(binary, "/proc/self/exe", ec);
    const std::string rel =
        is_executable ? detail::ExecutableToDataDir() : detail::ModuleToDataDir();
    if (!rel.empty()) add(binary.parent_path() / rel, "the install prefix of " + binary.string());
  }
  add(detail::CompiledDataDir(), detail::CompiledDataDirOrigin());
  return dirs;
}

std::string ResolveScenePath(const std::string& path_or_name) {
  if (Exists(path_or_name) && fs::is_regular_file(path_or_name)) return path_or_name;
  const std::vector<DataDir> dirs = DataDirs();
  if (path_or_name.find('/') == std::string::npos)
    for (const auto& d : dirs) {
      fs::path builtin = d.path / "scenes" / (path_or_name + ".yaml");
      if (Exists(builtin)) return builtin.string();
    }
  std::vector<std::string> found;
  std::string looked;
  for (const auto& d : dirs) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(d.path / "scenes", ec))
      if (e.path().extension() == ".yaml") found.push_back(e.path().stem().string());
    const bool missing = !fs::is_directory(d.path / "scenes", ec);
    looked += fmt::format("{}{} ({}{})", looked.empty() ? "" : ", ", (d.path / "scenes").string(),
                          d.origin, missing ? "; no such folder" : "");
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  std::string names;
  for (const auto& n : found) names += (names.empty() ? "" : ", ") + n;
  ThrowInputError(
      path_or_name, 0, "", "neither a scene file nor a built-in scene name",
      fmt::format("{} (built-in scenes looked for in {})",
                  names.empty() ? std::string("a scene file") : "a scene file or one of: " + names,
                  looked));
}

std::string SceneReference(const std::string& path_or_name, const std::string& base_dir) {
  std::error_code ec;
  const fs::path p(path_or_name);
  if (!base_dir.empty() && p.is_relative() && fs::is_regular_file(fs::path(base_dir) / p, ec))
    return fs::weakly_canonical(fs::path(base_dir) / p).string();
  if (fs::is_regular_file(p, ec)) return fs::weakly_canonical(p).string();
  ResolveScenePath(path_or_name);  // throws InputError listing the built-in names
  return path_or_name;
}

Scene LoadScene(const std::string& path_or_name) {
  Scene scene;
  scene.spec = ParseSceneFile(ResolveScenePath(path_or_name));
  scene.soup = BuildGeometry(scene.spec, &scene.report);
  return scene;
}

}  // namespace drnsim::scene
