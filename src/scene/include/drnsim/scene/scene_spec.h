// What a scene file says, as plain parameter structs with units and defaults (docs/model.md §1–4).
// Parsing lives in scene_file.h; nothing here reads YAML.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "drnsim/core/params.h"
#include "drnsim/scene/flight_params.h"

namespace drnsim::scene {

/// Largest distance of any coordinate from the origin (m): every position, bound and vertex of
/// a scene. 1000 km keeps float vertices at ≤ 6 cm resolution and the grid's arithmetic exact;
/// georeferenced meshes (UTM) need a transform that moves them near the origin.
inline constexpr double kMaxCoordinate_m = 1e6;

/// Bounds of the radio and radar numbers: physical ranges far wider than any use (1 Hz to
/// 1 PHz, levels of ±500 dB, exponents up to 10, arrays up to 1024 × 1024 elements), narrow
/// enough that every derived quantity stays finite (10^(x/10) of a few levels) and every
/// derived size (rays, beams, range bins) allocatable.
inline constexpr double kMaxFrequency_hz = 1e15;
inline constexpr double kMaxLevel_db = 500;
inline constexpr int kMaxArrayElementsPerSide = 1024;
inline constexpr int kMaxBeams = 256;
inline constexpr int kMaxPulses = 1'000'000;
inline constexpr double kMinFanStep_deg = 0.01;

/// Where a value came from, so later checks (a UAV start inside a wall, found only once the
/// grid exists) can name the file, the line and the key.
struct SourceRef {
  std::string file;
  int line = 0;
  std::string key;
};

enum class UpAxis { kAuto, kY, kZ };

/// One mesh file imported through assimp.
struct MeshSource {
  std::string path;         ///< absolute, or resolved against the scene file's folder
  double unit_scale = 1.0;  ///< extra factor after the file's own unit (1 = as the file says)
  UpAxis up_axis = UpAxis::kAuto;  ///< auto: the file's metadata (COLLADA, glTF), else z up
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();  ///< applied last, in metres, z up
  std::string material = "default";
  SourceRef ref;
  /// The scene key that sets up_axis ("geometry.meshes[0].up_axis"), named by `scene info` and
  /// by the side-view warning (docs/scene-format.md, "Up axis and units").
  std::string up_axis_key;
};

/// Which of a Gazebo link's geometries an SDF world contributes (docs/scene-format.md,
/// "geometry.sdf_world"): collisions by default, the shapes Gazebo's own physics and sensors
/// collide with.
enum class SdfGeometrySource { kCollision, kVisual };

/// A material for the links whose scoped name ("model::nested::link") matches a glob.
struct SdfMaterialRule {
  std::string pattern;  ///< fnmatch glob; `*` also matches "::"
  std::string material;
  SourceRef ref;
};

/// A Gazebo SDF world (docs/scene-format.md, "geometry.sdf_world"), read through libsdformat.
struct SdfWorldSource {
  std::string path;  ///< the .world / .sdf file, resolved against the scene file's folder
  /// Folders `model://NAME/...` resolves in (`DIR/NAME/...`), in order; $GAZEBO_MODEL_PATH's
  /// folders are searched after these, at import.
  std::vector<std::string> model_paths;
  SdfGeometrySource geometry_source = SdfGeometrySource::kCollision;
  std::vector<SdfMaterialRule> materials_by_name;  ///< first match wins; none → "default"
  UpAxis mesh_up_axis = UpAxis::kAuto;             ///< up_axis of every mesh the world names
  SourceRef ref;
};

/// A 2-D plan extruded into walls (full height) with optional floor and ceiling planes.
struct PlanSource {
  enum class Kind { kAscii, kRosMap } kind = Kind::kAscii;
  std::string ascii;               ///< kAscii: the plan's text; first line = top row
  std::string ros_yaml_path;       ///< kRosMap: map_server YAML
  double cell_m = 0.0;             ///< kAscii: plan cell side (0 = the grid's cell_m)
  Eigen::Vector2d origin_m{0, 0};  ///< kAscii: world position of the plan's bottom-left corner
  /// kRosMap: what the map's unknown pixels become (map_server reads them as unknown;
  /// a laser map's unknown space is mostly the inside of walls and the outside).
  bool unknown_is_wall = false;
  double wall_height_m = 3.0;
  bool floor = true;
  bool ceiling = true;
  std::string wall_material = "wall";
  std::string floor_material = "floor";
  std::string ceiling_material = "ceiling";
  SourceRef ref;
};

/// What a scene's target that no UAV start can reach is (docs/grid.md, "Reachability").
enum class UnreachableTargets : uint8_t {
  kError = 0,  ///< an input error (exit 2): the mission could never succeed
  kAllow = 1,  ///< accepted (a scene that studies detection through walls, say)
};
inline constexpr params::Name<UnreachableTargets> kUnreachableTargetsNames[] = {
    {UnreachableTargets::kError, "error"},
    {UnreachableTargets::kAllow, "allow"},
};

struct GridSpec {
  double cell_m = 0.5;      ///< Δ, side of a square cell (docs/model.md §1)
  double altitude_m = 1.5;  ///< h, the UAVs' flight altitude (docs/model.md §1)
  /// Automatic bounds (no bounds_min_m / bounds_max_m) are rounded to the nearest multiple of
  /// this (m; 0 = not rounded), so that a building loaded two ways whose coordinates differ by
  /// float noise gets the same cell boundaries (docs/grid.md, "Footprint").
  double bounds_snap_m = 1e-3;
  UnreachableTargets unreachable_targets = UnreachableTargets::kError;
  /// Grid footprint; absent = the geometry's x–y bounds, widened to whole cells.
  std::optional<Eigen::Vector2d> bounds_min_m;
  std::optional<Eigen::Vector2d> bounds_max_m;
  SourceRef ref;
};

/// A position given as a grid cell or in metres.
struct Placement {
  std::optional<Eigen::Vector2i> cell;        ///< (column x, row y), row 0 at the bottom
  std::optional<Eigen::Vector3d> position_m;  ///< z absent in the file = the flight altitude
  bool z_given = false;
  SourceRef ref;
};

struct UavStart {
  Placement at;
  double heading_deg = 0.0;  ///< initial heading, counter-clockwise from +x (docs/model.md §1)
};

struct TargetSpec {
  Placement at;
  double power_dbm = 10.0;  ///< P_n (docs/model.md §3)
  std::string name;
};

struct MaterialSpec {
  std::string name;
  double reflectivity = 0.3;  ///< diffuse radar reflectivity ρ (docs/model.md §4)
  double wall_loss_db =
      10.0;  ///< radio loss per crossing (per-wall attenuation option, docs/model.md §3)
};

struct PointScatterer {
  Eigen::Vector3d position_m{0, 0, 0};
  double rcs_m2 = 1.0;
  SourceRef ref;
};

/// Target-radio link parameters (docs/model.md §3, eqs. 1–3).
struct RadioParams {
  double carrier_hz = 2.4e9;
  double bandwidth_hz = 120e6;
  double uav_gain_dbi = 5.0;          ///< G_i
  double target_gain_dbi = 0.0;       ///< G_n [choice]
  double pathloss_exponent = 2.0;     ///< α_pl
  double reference_distance_m = 1.0;  ///< d_1
  double shadowing_los_db = 1.7;
  double shadowing_nlos_db = 3.0;
  double nlos_loss_db = 30.0;  ///< L_NLOS
  double noise_dbm = -90.0;
  double decode_snr_db = 10.0;
  double success_distance_m = 2.0;    ///< ζ = noiseless LOS SNR at this distance
  bool per_wall_attenuation = false;  ///< option: walls crossed × material loss instead of L_NLOS
};

/// Most range bins T_f · W of one scan: 4096 bins are a 614 m range at W = 1 GHz. Each bin
/// costs 8 bytes per beam in every cached scan (4 per free cell).
inline constexpr int kMaxRangeBins = 4096;

/// 140 GHz radar parameters (docs/model.md §4, App. A).
struct RadarParams {
  double carrier_hz = 140e9;
  int array_rows = 10;
  int array_cols = 10;
  double element_spacing_wavelengths = 0.5;
  double peak_gain_dbi = 26.0;
  int num_beams = 25;
  double beam_step_deg = 5.0;  ///< steering −60° … +60°
  double tx_power_dbm = 5.0;
  double noise_dbm = -80.0;
  double bandwidth_hz = 1e9;          ///< W; T_ED = 1/W
  double frame_s = 50e-9;             ///< T_f (25 ns = the 3.75 m variant)
  int pulses = 4;                     ///< N_p [choice]
  double gamma = 0.5;                 ///< scan-vector threshold γ [choice]
  double detection_margin_db = 10.0;  ///< peak bin must exceed mean noise by this [choice]
  double fan_step_deg = 0.25;         ///< ray-fan resolution (finer than the beams)
};

/// The keys of a scene file's `radio:` and `radar:` sections (docs/scene-format.md), pointing
/// into the struct: the one list the reader, the Python dicts and the docs' tables use.
std::vector<params::Field> Fields(RadioParams& r);
std::vector<params::Field> Fields(RadarParams& r);

/// The keys of a scene file's `grid:` section that are numbers (docs/scene-format.md):
/// cell_m and altitude_m, pointing into `g`. The footprint (bounds_min_m, bounds_max_m) is a
/// pair of optional coordinate lists the scene reader reads after them.
std::vector<params::Field> Fields(GridSpec& g);

struct SceneSpec;
/// The keys of a scene file's `uav:` section (docs/scene-format.md), pointing into `s`:
/// radius_m is SceneSpec::uav_radius_m.
std::vector<params::Field> UavFields(SceneSpec& s);

/// Everything a scene file says.
struct SceneSpec {
  std::string file;  ///< the scene file's path, for messages
  std::string name;
  std::vector<MeshSource> meshes;
  std::vector<PlanSource> plans;
  std::optional<SdfWorldSource> sdf_world;
  GridSpec grid;
  double uav_radius_m = 0.2;
  std::vector<UavStart> uavs;
  std::vector<TargetSpec> targets;
  std::vector<MaterialSpec> materials;  ///< always holds "default"
  std::vector<PointScatterer> scatterers;
  RadioParams radio;
  RadarParams radar;
  /// Flight mode's bodies and controller (the `flight:` section); radius_m = uav_radius_m.
  FlightParams flight;

  const MaterialSpec& Material(const std::string& name) const;  ///< falls back to "default"
};

}  // namespace drnsim::scene
