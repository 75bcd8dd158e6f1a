// Sweep files (docs/scale-out.md): a base scene and mission config plus a grid (cartesian
// product) and/or zipped lists of parameter values; every resulting point is a mission of
// N_MC Monte Carlo runs. Reading is strict like every drnsim input: an unknown key or a bad
// value is an InputError naming the sweep file, the line, the key and what was expected.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "drnsim/mission/mission_config.h"

namespace drnsim::sweep {

/// One point of the sweep: the base config with one value per swept key.
struct SweepPoint {
  int index = 0;   ///< 0-based, in enumeration order (zip rows slowest, last grid axis fastest)
  std::string id;  ///< "p0003": the point's directory under points/
  /// The swept (key, value) pairs, in axis order (zip keys, then grid keys).
  std::vector<std::pair<std::string, std::string>> params;
  std::string scene;                   ///< scene file (absolute) or built-in name
  std::vector<std::string> overrides;  ///< applied to the base config file, in order
  mission::MissionConfig config;       ///< resolved (threads left at 0: not a sweep setting)
  std::string config_yaml;             ///< MissionConfigYaml(config, scene): its config.yaml
  std::string config_hash;             ///< ConfigHash(config_yaml), carried by every run record
};

struct SweepSpec {
  std::string file;         ///< the sweep file as named on the command line
  std::string scene;        ///< base scene (file made absolute, or built-in name)
  std::string config_file;  ///< base mission config (absolute), empty = defaults
  /// The base overrides: `set:` (flattened to dotted keys), `mc_runs:`, `seed:`, then the
  /// command line's --set.
  std::vector<std::string> base_overrides;
  std::vector<std::string> zip_keys;   ///< zipped lists (one point per position)
  std::vector<std::string> grid_keys;  ///< cartesian axes, first slowest
  bool artifacts = true;  ///< run 0's trajectories, Q-tables and maps per point (drnsim run)
  std::vector<SweepPoint> points;

  /// Zip keys then grid keys: the columns of index.csv.
  std::vector<std::string> AxisKeys() const;
  /// Σ over points of N_MC: the (point, run) work units.
  int64_t NumUnits() const;
};

/// Reads a sweep file. `cli_sets` ("key=value", the command line's --set) apply to every point
/// after the file's `set:`; a --set of a swept key is an InputError. Every point's config is
/// resolved here, so a bad value fails before anything runs.
SweepSpec LoadSweepFile(const std::string& path, const std::vector<std::string>& cli_sets = {});

/// As LoadSweepFile for YAML held in memory; `file` names it in messages and its folder
/// resolves relative paths.
SweepSpec ParseSweepString(const std::string& text, const std::string& file,
                           const std::vector<std::string>& cli_sets = {});

/// The plan, written to DIR/sweep.json before any unit runs: the points with their
/// parameters, scene, overrides, N_MC and config hash. `--resume` refuses a directory whose
/// sweep.json differs.
std::string SweepPlanJson(const SweepSpec& spec);

}  // namespace drnsim::sweep
