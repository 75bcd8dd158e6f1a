#include "scene_commands.h"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>

#include "config_commands.h"
#include "drnsim/core/version.h"
#include "drnsim/grid/grid_model.h"
#include "drnsim/grid/map_export.h"
#include "drnsim/grid/reachability.h"
#include "drnsim/grid/traversability.h"
#include "drnsim/physics/collision_world.h"
#include "drnsim/scene/mesh_export.h"
#include "drnsim/sensing/radio.h"

namespace drnsim::cli {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The moves the UAV's sphere can sweep, and the regions of free cells they join
// (docs/grid.md, "Reachability").
struct MoveGraph {
  int blocked_between_free = 0;
  grid::Reachability reachability;
};

MoveGraph ComputeMoveGraph(const grid::GridModel& m) {
  physics::CollisionWorld world(m.soup());
  grid::Traversability t(m.grid(), world, m.spec().uav_radius_m);
  std::vector<grid::CellId> starts;
  for (const auto& u : m.uav_starts()) starts.push_back(u.cell);
  return {t.NumBlockedBetweenFreeCells(), grid::ComputeReachability(m.grid(), t, starts)};
}

// Per region of free cells: its size, whether a UAV starts in it, its lowest cell and its
// bounding box in cells — enough to find it on `scene grid`'s PNG.
nlohmann::json RegionsJson(const grid::NavigationGrid& g, const grid::Reachability& r) {
  const auto n = static_cast<size_t>(r.num_components());
  std::vector<Eigen::Vector2i> lo(n, Eigen::Vector2i(g.width(), g.height())), hi(n, {-1, -1});
  std::vector<grid::CellId> first(n, grid::kNoCell);
  for (const grid::CellId c : g.free_cells()) {
    const auto k = static_cast<size_t>(r.component[static_cast<size_t>(c)]);
    const Eigen::Vector2i xy = g.Coords(c);
    if (first[k] == grid::kNoCell) first[k] = c;
    lo[k] = lo[k].cwiseMin(xy);
    hi[k] = hi[k].cwiseMax(xy);
  }
  nlohmann::json regions = nlohmann::json::array();
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2i f = g.Coords(first[k]);
    regions.push_back({{"free_cells", r.component_size[k]},
                       {"has_uav_start", r.component_has_start[k] != 0},
                       {"first_cell", {f.x(), f.y()}},
                       {"cells_min", {lo[k].x(), lo[k].y()}},
                       {"cells_max", {hi[k].x(), hi[k].y()}}});
  }
  return regions;
}

// Per mesh: the unit and up axis applied and why; the import's warnings (docs/scene-format.md,
// "Up axis and units"). Kept apart from the rest of `scene info` on purpose.
nlohmann::json ImportReportJson(const scene::GeometryReport& r) {
  nlohmann::json meshes = nlohmann::json::array();
  for (const auto& mi : r.meshes)
    meshes.push_back({{"file", mi.path},
                      {"key", mi.key},
                      {"triangles", mi.triangles},
                      {"unit_m", mi.unit_m},
                      {"unit_source", mi.unit_why},
                      {"up_axis", std::string(1, mi.up_axis)},
                      {"up_axis_source", mi.up_why},
                      {"up_axis_key", mi.up_axis_key},
                      {"bounds_min_m", Vec(mi.bounds.min)},
                      {"bounds_max_m", Vec(mi.bounds.max)}});
  return {{"meshes", meshes},
          {"sdf_world", {{"triangles", r.sdf_triangles}, {"primitives", r.sdf_primitives}}},
          {"warnings", r.warnings}};
}

void PrintImportReport(const scene::GeometryReport& r) {
  for (const auto& mi : r.meshes) {
    fmt::print("mesh        {} ({} triangles; {})\n", mi.path, mi.triangles, mi.key);
    fmt::print("  unit      {:g} m per file unit, from {}\n", mi.unit_m, mi.unit_why);
    fmt::print("  up axis   {} up, from {}\n", mi.up_axis, mi.up_why);
  }
  if (r.sdf_triangles > 0)
    fmt::print("sdf world   {} triangles ({} primitive shapes tessellated)\n", r.sdf_triangles,
               r.sdf_primitives);
  for (const auto& w : r.warnings) fmt::print("warning     {}\n", w);
}

nlohmann::json SceneInfoJson(const grid::GridModel& m) {
  const auto& soup = m.soup();
  const auto& g = m.grid();
  scene::Aabb b = soup.Bounds();
  nlohmann::json j;
  j["scene"] = m.spec().name;
  j["file"] = m.spec().file;
  j["triangles"] = soup.num_triangles();
  j["vertices"] = soup.num_vertices();
  j["materials"] = soup.material_names;
  j["bounds_min_m"] = Vec(b.min);
  j["bounds_max_m"] = Vec(b.max);
  j["extent_m"] = Vec(b.extent());
  j["grid"] = {{"width", g.width()},
               {"height", g.height()},
               {"cell_m", g.cell_m()},
               {"altitude_m", g.altitude_m()},
               {"origin_m", {g.origin_m().x(), g.origin_m().y()}}};
  j["cells"] = g.num_cells();
  j["free_cells"] = g.free_cells().size();
  // Directed (cell, action) pairs between two free cells that the UAV's sphere cannot sweep
  // (docs/model.md §5: Bullet sweep from centre to centre).
  const MoveGraph moves = ComputeMoveGraph(m);
  const auto& r = moves.reachability;
  j["blocked_moves_between_free_cells"] = moves.blocked_between_free;
  j["reachability"] = {{"reachable_free_cells", r.num_reachable},
                       {"unreachable_free_cells", r.num_unreachable},
                       {"regions", RegionsJson(g, r)}};
  // Derived radio constants (docs/model.md §3), computed from the parameters, never typed in.
  const double power = m.targets().empty() ? 10.0 : m.targets()[0].power_dbm;
  const auto rc = sensing::ComputeRadioConstants(m.spec().radio, g.cell_m(), power);
  j["radio"] = {{"target_power_dbm", power},
                {"rss_1m_los_dbm", rc.rss_1m_dbm},
                {"rss_max_dbm", rc.rss_max_dbm},
                {"zeta_db", rc.zeta_db},
                {"rss_floor_dbm", rc.rss_floor_dbm}};
  j["uav_radius_m"] = m.spec().uav_radius_m;
  j["uavs"] = nlohmann::json::array();
  for (const auto& u : m.uav_starts()) {
    Eigen::Vector2i c = g.Coords(u.cell);
    j["uavs"].push_back({{"cell", {c.x(), c.y()}}, {"heading_deg", u.heading_deg}});
  }
  j["targets"] = nlohmann::json::array();
  for (const auto& t : m.targets()) {
    Eigen::Vector2i c = g.Coords(t.cell);
    j["targets"].push_back({{"name", t.name},
                            {"cell", {c.x(), c.y()}},
                            {"position_m", Vec(t.position_m)},
                            {"power_dbm", t.power_dbm},
                            {"reachable", r.reachable(t.cell)}});
  }
  j["import"] = ImportReportJson(m.scene().report);
  j["drnsim_version"] = Version();
  return j;
}

void PrintSceneInfo(const grid::GridModel& m) {
  nlohmann::json j = SceneInfoJson(m);
  const auto& b = m.soup().Bounds();
  fmt::print("scene       {} ({})\n", m.spec().name, m.spec().file);
  fmt::print("triangles   {} ({} vertices, materials: {})\n", m.soup().num_triangles(),
             m.soup().num_vertices(), fmt::join(m.soup().material_names, ", "));
  PrintImportReport(m.scene().report);
  fmt::print("bounds      [{:.3f}, {:.3f}, {:.3f}] .. [{:.3f}, {:.3f}, {:.3f}] m\n", b.min.x(),
             b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z());
  fmt::print("extent      {:.3f} x {:.3f} x {:.3f} m\n", b.extent().x(), b.extent().y(),
             b.extent().z());
  const auto& g = m.grid();
  fmt::print("grid        {} x {} cells of {} m at altitude {} m, origin [{}, {}] m\n", g.width(),
             g.height(), g.cell_m(), g.altitude_m(), g.origin_m().x(), g.origin_m().y());
  fmt::print("free cells  {} of {}\n", g.free_cells().size(), g.num_cells());
  fmt::print("blocked     {} moves between free cells (UAV sphere sweeps)\n",
             j["blocked_moves_between_free_cells"].get<int>());
  const auto& reach = j["reachability"];
  const auto& regions = reach["regions"];
  fmt::print("reachable   {} free cells from the UAV starts, {} unreachable in {} of {} regions\n",
             reach["reachable_free_cells"].get<int>(), reach["unreachable_free_cells"].get<int>(),
             std::count_if(regions.begin(), regions.end(),
                           [](const nlohmann::json& x) { return !x["has_uav_start"].get<bool>(); }),
             regions.size());
  // The unreachable regions, largest first (a sealed pocket, the outdoors of a house), at most 8.
  std::vector<const nlohmann::json*> cut_off;
  for (const auto& x : regions)
    if (!x["has_uav_start"].get<bool>()) cut_off.push_back(&x);
  std::stable_sort(cut_off.begin(), cut_off.end(),
                   [](const nlohmann::json* x, const nlohmann::json* y) {
                     return (*x)["free_cells"].get<int>() > (*y)["free_cells"].get<int>();
                   });
  for (size_t i = 0; i < cut_off.size() && i < 8; ++i) {
    const auto& x = *cut_off[i];
    fmt::print("  region    {} free cells, cells [{}, {}] .. [{}, {}], no UAV start\n",
               x["free_cells"].get<int>(), x["cells_min"][0].get<int>(),
               x["cells_min"][1].get<int>(), x["cells_max"][0].get<int>(),
               x["cells_max"][1].get<int>());
  }
  if (cut_off.size() > 8)
    fmt::print("  ...       {} more regions (--json lists all)\n", cut_off.size() - 8);
  fmt::print(
      "radio       RSS(1 m, LOS) {:.2f} dBm, RSS_max {:.2f} dBm, zeta {:.2f} dB, "
      "RSS_floor {:.2f} dBm (target {} dBm)\n",
      j["radio"]["rss_1m_los_dbm"].get<double>(), j["radio"]["rss_max_dbm"].get<double>(),
      j["radio"]["zeta_db"].get<double>(), j["radio"]["rss_floor_dbm"].get<double>(),
      j["radio"]["target_power_dbm"].get<double>());
  fmt::print("UAVs        {} (radius {} m)\n", m.uav_starts().size(), m.spec().uav_radius_m);
  for (size_t i = 0; i < m.uav_starts().size(); ++i) {
    Eigen::Vector2i c = g.Coords(m.uav_starts()[i].cell);
    fmt::print("  uav {}     cell ({}, {}), heading {} deg\n", i, c.x(), c.y(),
               m.uav_starts()[i].heading_deg);
  }
  fmt::print("targets     {}\n", m.targets().size());
  for (size_t ti = 0; ti < m.targets().size(); ++ti) {
    const auto& t = m.targets()[ti];
    Eigen::Vector2i c = g.Coords(t.cell);
    fmt::print("  {:<9} cell ({}, {}), at [{:.2f}, {:.2f}, {:.2f}] m, {} dBm{}\n", t.name, c.x(),
               c.y(), t.position_m.x(), t.position_m.y(), t.position_m.z(), t.power_dbm,
               j["targets"][ti]["reachable"].get<bool>()
                   ? ""
                   : " — UNREACHABLE: no UAV start's region holds it");
  }
}

}  // namespace

void AddSceneCommands(CLI::App& app) {
  CLI::App* scene = app.add_subcommand("scene", "Inspect and convert scene files");
  scene->require_subcommand(1);

  {
    auto* keys = scene->add_subcommand(
        "keys",
        "Print the keys of a scene file's grid, uav, radio, radar or flight section with defaults");
    auto section = std::make_shared<std::string>();
    auto markdown = std::make_shared<bool>(false);
    keys->add_option("SECTION", *section, "grid, uav, radio, radar or flight")
        ->required()
        ->check(CLI::IsMember({"grid", "uav", "radio", "radar", "flight"}));
    keys->add_flag("--markdown", *markdown,
                   "print the key table of docs/scene-format.md (grid, uav, radio, radar) or "
                   "docs/flight.md");
    keys->callback([section, markdown] {
      scene::SceneSpec defaults;
      std::cout << KeysText(*section == "grid"    ? scene::Fields(defaults.grid)
                            : *section == "uav"   ? scene::UavFields(defaults)
                            : *section == "radio" ? scene::Fields(defaults.radio)
                            : *section == "radar" ? scene::Fields(defaults.radar)
                                                  : scene::Fields(defaults.flight),
                            *markdown);
    });
  }
  {
    auto* info = scene->add_subcommand("info", "Print a scene's geometry, grid, UAVs and targets");
    auto file = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    info->add_option("FILE", *file, "scene file or built-in scene name")->required();
    info->add_flag("--json", *json, "print one JSON object");
    info->callback([file, json] {
      auto model = grid::GridModel::Load(*file);
      if (*json)
        std::cout << SceneInfoJson(*model).dump(2, ' ', false,
                                                nlohmann::json::error_handler_t::replace)
                  << "\n";
      else
        PrintSceneInfo(*model);
    });
  }
  {
    auto* g = scene->add_subcommand(
        "grid",
        "Write the ground-truth grid as a ROS map (PREFIX.pgm + PREFIX.yaml) and PREFIX.png");
    auto file = std::make_shared<std::string>();
    auto prefix = std::make_shared<std::string>();
    g->add_option("FILE", *file, "scene file or built-in scene name")->required();
    g->add_option("--out", *prefix, "output prefix")->required();
    g->callback([file, prefix] {
      auto model = grid::GridModel::Load(*file);
      std::vector<double> p = grid::GroundTruthProbability(model->grid());
      grid::WriteRosMap(*prefix, model->grid(), p);
      std::vector<grid::MapMarker> markers;
      // Free cells no UAV start reaches, in orange (docs/grid.md, "Reachability").
      const MoveGraph moves = ComputeMoveGraph(*model);
      for (const grid::CellId c : model->grid().free_cells())
        if (!moves.reachability.reachable(c)) markers.push_back({c, 245, 160, 50});
      for (const auto& u : model->uav_starts()) markers.push_back({u.cell, 40, 90, 230});
      for (const auto& t : model->targets()) markers.push_back({t.cell, 220, 40, 40});
      grid::WriteMapPng(*prefix + ".png", model->grid(), p, markers);
      fmt::print(
          "wrote {0}.pgm, {0}.yaml, {0}.png ({1} x {2} cells, {3} free, {4} of them unreachable: "
          "orange in the PNG)\n",
          *prefix, model->grid().width(), model->grid().height(), model->grid().free_cells().size(),
          moves.reachability.num_unreachable);
    });
  }
  {
    auto* mesh = scene->add_subcommand("mesh", "Write a scene's triangle soup as an OBJ mesh");
    auto file = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    mesh->add_option("FILE", *file, "scene file or built-in scene name")->required();
    mesh->add_option("--out", *out, "output .obj path")->required();
    mesh->callback([file, out] {
      scene::Scene s = scene::LoadScene(*file);
      scene::WriteObj(s.soup, *out,
                      fmt::format("drnsim {} — triangle soup of scene '{}' ({})\nmetres, z up",
                                  Version(), s.spec.name, s.spec.file));
      fmt::print("wrote {} ({} triangles)\n", *out, s.soup.num_triangles());
    });
  }
}

}  // namespace drnsim::cli
