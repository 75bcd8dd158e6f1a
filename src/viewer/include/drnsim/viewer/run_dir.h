// Reading a `drnsim run` result directory for the replay viewer (docs/viewer.md): every file
// the viewer shows is read and checked here, and a missing or malformed one is an InputError
// that names the file, the line or key, what it held and what was expected.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drnsim/grid/grid_model.h"
#include "drnsim/mission/mission_config.h"

namespace drnsim::viewer {

/// Which recording to show. Only the last episode of run 0 is recorded today; −1 = default.
struct ViewOptions {
  int episode = -1;  ///< 1-based episode (`--episode`)
  int run = -1;      ///< 0-based Monte Carlo run (`--run`)
};

/// A map of the run as the ROS map stored it: PGM values (254 (1 − p), 205 unknown), row 0 at
/// the grid's bottom (y = 0), so value[x + y · width] is cell (x, y).
struct RunMap {
  std::string name;   ///< belief_uav0, …, belief_team, ground_truth
  std::string label;  ///< for the page
  std::string file;   ///< the PGM it came from
  std::vector<uint8_t> values;
};

/// One row of sr.csv.
struct SrRow {
  int episode = 0;
  double cumulative = 0, cumulative_lo = 0, cumulative_hi = 0;
  double per_episode = 0, success_fraction = 0;
};

/// One row of is.csv.
struct IsRow {
  int episode = 0, step = 0;
  double mean_uav = 0, mean_uav_lo = 0, mean_uav_hi = 0;
  double team = 0, team_lo = 0, team_hi = 0;
};

/// A flight-mode trajectory (flight_trajectory.csv + flight_steps.csv): samples at common
/// times for every UAV, and the time at which each mission step ends.
struct FlightTrack {
  std::vector<double> t_s;                              ///< [sample], increasing
  std::vector<std::vector<std::array<double, 4>>> uav;  ///< [uav][sample] x, y, z (m), yaw (deg)
  std::vector<double> step_t_s;                         ///< [step 0..K]
};

/// Everything the viewer shows of one run directory, checked for consistency.
struct RunData {
  std::string dir;
  mission::MissionConfig config;
  std::string scene;  ///< config.yaml's scene
  std::shared_ptr<const grid::GridModel> model;
  int run = 0;      ///< the run shown (0)
  int episode = 0;  ///< the episode shown (the last)
  int uavs = 0;     ///< M
  int steps = 0;    ///< K
  /// trajectories.csv: [uav][step 0..K] cell and reward (reward[0] = 0).
  std::vector<std::vector<grid::CellId>> cells;
  std::vector<std::vector<double>> rewards;
  /// scans.npy / scan_headings.npy (optional; runs before the viewer lack them):
  /// ranges[uav][step 1..K][beam] in metres (< 0: no return), heading_deg[uav][step 1..K].
  bool has_scans = false;
  int num_beams = 0;
  std::vector<double> ranges;
  std::vector<double> heading_deg;
  std::optional<FlightTrack> flight;  ///< flight mode, when flight_trajectory.csv exists
  std::vector<RunMap> maps;           ///< M beliefs, the team map, the ground truth
  std::vector<SrRow> sr;
  std::vector<IsRow> is;
  int khat = -1;  ///< success step of the shown episode (runs/run_00000.json), −1: none
  /// Several targets: the found step of each target in the shown episode (−1: never); one
  /// target: {khat}.
  std::vector<int> found_step;
  std::vector<std::string> notes;  ///< what is missing but optional, for the page
};

/// Reads and checks `dir` (InputError naming the file on any problem). Loads the scene named
/// by config.yaml (grid::GridModel::Load).
RunData ReadRunDir(const std::string& dir, const ViewOptions& options);

/// A small NPY reader (little-endian '<f8' or '<f4', C order) for the run's arrays: the
/// values as doubles and the shape. InputError naming `path` on a malformed file.
std::vector<double> ReadNpy(const std::string& path, std::vector<size_t>& shape);

/// Splits a CSV file into rows of fields, checking the header line equals `header` and every
/// row has as many fields. InputError "FILE:LINE: ..." otherwise.
std::vector<std::vector<std::string>> ReadCsv(const std::string& path, const std::string& header);

/// ROS map thresholds (map_export.cc's YAML): a PGM value v is occupied when
/// (255 − v)/255 > 0.65, free when < 0.196, unknown otherwise. 0 free, 1 occupied, 2 unknown.
int MapClass(uint8_t value);

}  // namespace drnsim::viewer
