#include "drnsim/viewer/run_dir.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"

namespace drnsim::viewer {
namespace fs = std::filesystem;

namespace {

std::string PathIn(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

void RequireFile(const std::string& path, const std::string& what) {
  if (!fs::is_regular_file(path)) ThrowInputError(path, 0, "", "no such file", what);
}

double ParseDouble(const std::string& s, const std::string& file, int line,
                   const std::string& key) {
  const char* begin = s.c_str();
  char* end = nullptr;
  double v = std::strtod(begin, &end);
  if (s.empty() || end != begin + s.size())
    ThrowInputError(file, line, key, "'" + s + "'", "a number");
  return v;
}

int ParseInt(const std::string& s, const std::string& file, int line, const std::string& key) {
  double v = ParseDouble(s, file, line, key);
  if (v != std::floor(v) || std::abs(v) > 2e9)
    ThrowInputError(file, line, key, "'" + s + "'", "an integer");
  return static_cast<int>(v);
}

std::vector<std::string> SplitHeader(const std::string& header) {
  std::vector<std::string> names;
  std::stringstream ss(header);
  for (std::string f; std::getline(ss, f, ',');) names.push_back(f);
  return names;
}

nlohmann::json ReadJson(const std::string& path) {
  RequireFile(path, "a JSON file written by drnsim run");
  try {
    return nlohmann::json::parse(ReadFile(path));
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(path, 0, "", fmt::format("malformed JSON ({})", e.what()), "valid JSON");
  }
}

int JsonInt(const nlohmann::json& j, const std::string& path, const std::string& key) {
  if (!j.contains(key) || !j[key].is_number_integer())
    ThrowInputError(path, 0, key, j.contains(key) ? j[key].dump() : "nothing", "an integer");
  return j[key].get<int>();
}

// A ROS map YAML (map_export.cc): resolution and origin must match the scene's grid.
void CheckMapYaml(const std::string& path, const grid::NavigationGrid& g) {
  RequireFile(path, "the ROS map YAML beside the PGM");
  std::stringstream ss(ReadFile(path));
  int line_no = 0;
  bool has_res = false, has_origin = false;
  for (std::string line; std::getline(ss, line);) {
    ++line_no;
    if (line.rfind("resolution:", 0) == 0) {
      has_res = true;
      std::string v = line.substr(11);
      v.erase(0, v.find_first_not_of(' '));
      double r = ParseDouble(v, path, line_no, "resolution");
      if (std::abs(r - g.cell_m()) > 1e-9)
        ThrowInputError(path, line_no, "resolution", v,
                        fmt::format("{} (the cell size of the scene's grid)", g.cell_m()));
    } else if (line.rfind("origin:", 0) == 0) {
      has_origin = true;
      std::string v = line.substr(7);
      const size_t a = v.find('['), b = v.find(']');
      if (a == std::string::npos || b == std::string::npos)
        ThrowInputError(path, line_no, "origin", v, "[x, y, yaw]");
      std::vector<std::string> parts = SplitHeader(v.substr(a + 1, b - a - 1));
      if (parts.size() != 3) ThrowInputError(path, line_no, "origin", v, "[x, y, yaw]");
      for (auto& p : parts) p.erase(0, p.find_first_not_of(' '));
      const double x = ParseDouble(parts[0], path, line_no, "origin");
      const double y = ParseDouble(parts[1], path, line_no, "origin");
      if (std::abs(x - g.origin_m().x()) > 1e-6 || std::abs(y - g.origin_m().y()) > 1e-6)
        ThrowInputError(path, line_no, "origin", v,
                        fmt::format("[{}, {}, 0.0] (the origin of the scene's grid)",
                                    g.origin_m().x(), g.origin_m().y()));
    }
  }
  if (!has_res || !has_origin)
    ThrowInputError(path, 0, has_res ? "origin" : "resolution", "nothing",
                    "a ROS map YAML with resolution and origin");
}

RunMap ReadMap(const std::string& dir, const std::string& name, const std::string& label,
               const grid::NavigationGrid& g) {
  RunMap m;
  m.name = name;
  m.label = label;
  m.file = PathIn(dir, name + ".pgm");
  RequireFile(m.file, "a ROS map (PGM) written by drnsim run");
  Image8 img = ReadPgm(m.file);
  if (img.width != g.width() || img.height != g.height())
    ThrowInputError(m.file, 0, "size", fmt::format("{} x {} pixels", img.width, img.height),
                    fmt::format("{} x {} (the scene's grid)", g.width(), g.height()));
  CheckMapYaml(PathIn(dir, name + ".yaml"), g);
  m.values.resize(static_cast<size_t>(g.width()) * g.height());
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      m.values[static_cast<size_t>(y) * g.width() + x] = img.at(x, g.height() - 1 - y);
  return m;
}

void ReadTrajectories(const std::string& dir, RunData& d) {
  const std::string path = PathIn(dir, "trajectories.csv");
  RequireFile(path, "the trajectories written by drnsim run");
  auto rows = ReadCsv(path, "uav,step,cell_x,cell_y,x_m,y_m,reward");
  const auto& g = d.model->grid();
  const size_t per = static_cast<size_t>(d.steps) + 1;
  if (rows.size() != per * static_cast<size_t>(d.uavs))
    ThrowInputError(path, 0, "", fmt::format("{} rows", rows.size()),
                    fmt::format("{} rows ({} UAVs x {} steps + 1)", per * d.uavs, d.uavs, d.steps));
  d.cells.assign(static_cast<size_t>(d.uavs), std::vector<grid::CellId>(per));
  d.rewards.assign(static_cast<size_t>(d.uavs), std::vector<double>(per));
  for (size_t r = 0; r < rows.size(); ++r) {
    const int line = static_cast<int>(r) + 2;
    const auto& f = rows[r];
    const int uav = ParseInt(f[0], path, line, "uav"), step = ParseInt(f[1], path, line, "step");
    if (uav != static_cast<int>(r / per))
      ThrowInputError(path, line, "uav", f[0], fmt::format("{}", r / per));
    if (step != static_cast<int>(r % per))
      ThrowInputError(path, line, "step", f[1], fmt::format("{}", r % per));
    const int cx = ParseInt(f[2], path, line, "cell_x"), cy = ParseInt(f[3], path, line, "cell_y");
    const grid::CellId c = g.Id(cx, cy);
    if (c == grid::kNoCell)
      ThrowInputError(path, line, "cell_x", fmt::format("({}, {})", cx, cy),
                      fmt::format("a cell of the {} x {} grid", g.width(), g.height()));
    const Eigen::Vector3d centre = g.Centre_m(c);
    const double x = ParseDouble(f[4], path, line, "x_m"), y = ParseDouble(f[5], path, line, "y_m");
    if (std::abs(x - centre.x()) > 1e-3 || std::abs(y - centre.y()) > 1e-3)
      ThrowInputError(path, line, "x_m", fmt::format("({}, {})", f[4], f[5]),
                      fmt::format("({:.4f}, {:.4f}), the centre of cell ({}, {})", centre.x(),
                                  centre.y(), cx, cy));
    d.cells[static_cast<size_t>(uav)][static_cast<size_t>(step)] = c;
    d.rewards[static_cast<size_t>(uav)][static_cast<size_t>(step)] =
        ParseDouble(f[6], path, line, "reward");
  }
}

void ReadScans(const std::string& dir, RunData& d) {
  const std::string path = PathIn(dir, "scans.npy");
  const std::string hpath = PathIn(dir, "scan_headings.npy");
  if (!fs::exists(path)) {
    d.notes.push_back("no scans.npy in the run directory (written since the viewer): no beams");
    return;
  }
  std::vector<size_t> shape, hshape;
  d.ranges = ReadNpy(path, shape);
  const size_t M = static_cast<size_t>(d.uavs), K = static_cast<size_t>(d.steps);
  const int beams = d.model->spec().radar.num_beams;
  if (shape != std::vector<size_t>{M, K, static_cast<size_t>(beams)})
    ThrowInputError(path, 0, "shape", fmt::format("({})", fmt::join(shape, ", ")),
                    fmt::format("({}, {}, {}): UAVs, steps, beams", M, K, beams));
  RequireFile(hpath, "the scan headings written beside scans.npy");
  d.heading_deg = ReadNpy(hpath, hshape);
  if (hshape != std::vector<size_t>{M, K})
    ThrowInputError(hpath, 0, "shape", fmt::format("({})", fmt::join(hshape, ", ")),
                    fmt::format("({}, {}): UAVs, steps", M, K));
  for (double h : d.heading_deg)
    if (!std::isfinite(h))
      ThrowInputError(hpath, 0, "", fmt::format("{}", h), "finite headings in degrees");
  for (double r : d.ranges)
    if (std::isnan(r)) ThrowInputError(path, 0, "", "NaN", "ranges in metres or -1 (no return)");
  d.num_beams = beams;
  d.has_scans = true;
}

void ReadFlight(const std::string& dir, RunData& d) {
  const std::string path = PathIn(dir, "flight_trajectory.csv");
  const std::string spath = PathIn(dir, "flight_steps.csv");
  if (!fs::exists(path)) {
    if (d.config.mode == mission::Mode::kFlight)
      ThrowInputError(path, 0, "", "no such file",
                      "the flight trajectory of a flight-mode run (config.yaml says mode: flight)");
    return;
  }
  RequireFile(spath, "the step times written beside flight_trajectory.csv");
  auto rows = ReadCsv(path, "t_s,uav,x_m,y_m,z_m,yaw_deg");
  std::vector<std::vector<std::pair<double, std::array<double, 4>>>> per(
      static_cast<size_t>(d.uavs));
  for (size_t r = 0; r < rows.size(); ++r) {
    const int line = static_cast<int>(r) + 2;
    const auto& f = rows[r];
    const double t = ParseDouble(f[0], path, line, "t_s");
    const int uav = ParseInt(f[1], path, line, "uav");
    if (uav < 0 || uav >= d.uavs)
      ThrowInputError(path, line, "uav", f[1], fmt::format("0 .. {}", d.uavs - 1));
    std::array<double, 4> p{};
    const char* keys[] = {"x_m", "y_m", "z_m", "yaw_deg"};
    for (int c = 0; c < 4; ++c) {
      p[static_cast<size_t>(c)] = ParseDouble(f[static_cast<size_t>(c) + 2], path, line, keys[c]);
      if (!std::isfinite(p[static_cast<size_t>(c)]))
        ThrowInputError(path, line, keys[c], f[static_cast<size_t>(c) + 2], "a finite number");
    }
    auto& list = per[static_cast<size_t>(uav)];
    if (!list.empty() && !(t > list.back().first))
      ThrowInputError(path, line, "t_s", f[0],
                      fmt::format("a time after {} (samples of UAV {} in increasing time)",
                                  list.back().first, uav));
    list.push_back({t, p});
  }
  FlightTrack track;
  for (size_t i = 0; i < per.size(); ++i) {
    if (per[i].size() < 2 || per[i].size() != per[0].size())
      ThrowInputError(
          path, 0, "uav", fmt::format("{} samples of UAV {}", per[i].size(), i),
          fmt::format("at least 2 samples for every UAV, the same number ({})", per[0].size()));
    track.uav.emplace_back();
    for (size_t s = 0; s < per[i].size(); ++s) {
      if (i == 0) track.t_s.push_back(per[i][s].first);
      if (std::abs(per[i][s].first - track.t_s[s]) > 1e-9)
        ThrowInputError(path, 0, "t_s",
                        fmt::format("{} for sample {} of UAV {}", per[i][s].first, s, i),
                        fmt::format("{} (every UAV sampled at the same times)", track.t_s[s]));
      track.uav.back().push_back(per[i][s].second);
    }
  }
  auto srows = ReadCsv(spath, "step,t_s");
  for (size_t r = 0; r < srows.size(); ++r) {
    const int line = static_cast<int>(r) + 2;
    const int step = ParseInt(srows[r][0], spath, line, "step");
    const int first = srows.empty() ? 0 : ParseInt(srows[0][0], spath, 2, "step");
    if ((first != 0 && first != 1) || step != first + static_cast<int>(r))
      ThrowInputError(
          spath, line, "step", srows[r][0],
          fmt::format("{} (steps 0 or 1 .. {} in order)", first + static_cast<int>(r), d.steps));
    const double t = ParseDouble(srows[r][1], spath, line, "t_s");
    if (r == 0 && first == 1) track.step_t_s.push_back(track.t_s.front());
    if (!track.step_t_s.empty() && t < track.step_t_s.back())
      ThrowInputError(spath, line, "t_s", srows[r][1],
                      fmt::format("a time >= {} (steps in time order)", track.step_t_s.back()));
    track.step_t_s.push_back(t);
  }
  if (track.step_t_s.size() != static_cast<size_t>(d.steps) + 1)
    ThrowInputError(spath, 0, "", fmt::format("{} steps", srows.size()),
                    fmt::format("the {} steps of the episode", d.steps));
  d.flight = std::move(track);
}

void ReadCurves(const std::string& dir, RunData& d) {
  const std::string sr_path = PathIn(dir, "sr.csv");
  RequireFile(sr_path, "the success-rate curve written by drnsim run");
  auto sr = ReadCsv(sr_path,
                    "episode,sr_cumulative,sr_cumulative_lo,sr_cumulative_hi,sr_per_episode,"
                    "sr_per_episode_lo,sr_per_episode_hi,success_fraction");
  if (sr.size() != static_cast<size_t>(d.config.episodes))
    ThrowInputError(sr_path, 0, "", fmt::format("{} rows", sr.size()),
                    fmt::format("{} rows, one per episode", d.config.episodes));
  for (size_t r = 0; r < sr.size(); ++r) {
    const int line = static_cast<int>(r) + 2;
    SrRow row;
    row.episode = ParseInt(sr[r][0], sr_path, line, "episode");
    if (row.episode != static_cast<int>(r) + 1)
      ThrowInputError(sr_path, line, "episode", sr[r][0], fmt::format("{}", r + 1));
    row.cumulative = ParseDouble(sr[r][1], sr_path, line, "sr_cumulative");
    row.cumulative_lo = ParseDouble(sr[r][2], sr_path, line, "sr_cumulative_lo");
    row.cumulative_hi = ParseDouble(sr[r][3], sr_path, line, "sr_cumulative_hi");
    row.per_episode = ParseDouble(sr[r][4], sr_path, line, "sr_per_episode");
    row.success_fraction = ParseDouble(sr[r][7], sr_path, line, "success_fraction");
    d.sr.push_back(row);
  }
  const std::string is_path = PathIn(dir, "is.csv");
  RequireFile(is_path, "the image-similarity curve written by drnsim run");
  auto is = ReadCsv(is_path,
                    "episode,step,is_mean_uav,is_mean_uav_lo,is_mean_uav_hi,is_team,is_team_lo,"
                    "is_team_hi");
  const char* keys[] = {"episode",        "step",    "is_mean_uav", "is_mean_uav_lo",
                        "is_mean_uav_hi", "is_team", "is_team_lo",  "is_team_hi"};
  for (size_t r = 0; r < is.size(); ++r) {
    const int line = static_cast<int>(r) + 2;
    IsRow row;
    row.episode = ParseInt(is[r][0], is_path, line, keys[0]);
    row.step = ParseInt(is[r][1], is_path, line, keys[1]);
    if (row.episode < 1 || row.episode > d.config.episodes)
      ThrowInputError(is_path, line, "episode", is[r][0],
                      fmt::format("1 .. {}", d.config.episodes));
    if (row.step < 1 || row.step > d.steps)
      ThrowInputError(is_path, line, "step", is[r][1], fmt::format("1 .. {}", d.steps));
    double* v[] = {&row.mean_uav, &row.mean_uav_lo, &row.mean_uav_hi,
                   &row.team,     &row.team_lo,     &row.team_hi};
    for (int c = 0; c < 6; ++c)
      *v[c] = ParseDouble(is[r][static_cast<size_t>(c) + 2], is_path, line, keys[c + 2]);
    d.is.push_back(row);
  }
}

void ReadRunRecord(const std::string& dir, RunData& d) {
  const std::string path = PathIn(PathIn(dir, "runs"), fmt::format("run_{:05d}.json", d.run));
  nlohmann::json j = ReadJson(path);
  if (!j.contains("khat") || !j["khat"].is_array() ||
      j["khat"].size() != static_cast<size_t>(d.config.episodes))
    ThrowInputError(path, 0, "khat", j.contains("khat") ? j["khat"].dump() : "nothing",
                    fmt::format("{} success steps, one per episode", d.config.episodes));
  for (const auto& k : j["khat"])
    if (!k.is_number_integer()) ThrowInputError(path, 0, "khat", k.dump(), "integers");
  d.khat = j["khat"][static_cast<size_t>(d.episode - 1)].get<int>();
  const size_t T = d.model->targets().size();
  if (T <= 1) {
    d.found_step = {d.khat};
    return;
  }
  if (!j.contains("found_step") || !j["found_step"].is_array() ||
      j["found_step"].size() != T * static_cast<size_t>(d.config.episodes))
    ThrowInputError(
        path, 0, "found_step",
        j.contains("found_step") ? fmt::format("{} values", j["found_step"].size()) : "nothing",
        fmt::format("{} values ({} episodes x {} targets)",
                    T * static_cast<size_t>(d.config.episodes), d.config.episodes, T));
  for (size_t t = 0; t < T; ++t) {
    const auto& v = j["found_step"][static_cast<size_t>(d.episode - 1) * T + t];
    if (!v.is_number_integer()) ThrowInputError(path, 0, "found_step", v.dump(), "integers");
    d.found_step.push_back(v.get<int>());
  }
}

}  // namespace

int MapClass(uint8_t value) {
  const double p = (255.0 - value) / 255.0;
  return p > 0.65 ? 1 : p < 0.196 ? 0 : 2;
}

std::vector<std::vector<std::string>> ReadCsv(const std::string& path, const std::string& header) {
  std::stringstream ss(ReadFile(path));
  std::string line;
  if (!std::getline(ss, line))
    ThrowInputError(path, 1, "", "an empty file", "header '" + header + "'");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != header) ThrowInputError(path, 1, "", "header '" + line + "'", "'" + header + "'");
  const size_t n = SplitHeader(header).size();
  std::vector<std::vector<std::string>> rows;
  int line_no = 1;
  while (std::getline(ss, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> f = SplitHeader(line);
    if (!line.empty() && line.back() == ',') f.push_back("");
    if (f.size() != n)
      ThrowInputError(path, line_no, "", fmt::format("{} fields", f.size()),
                      fmt::format("{} fields ({})", n, header));
    rows.push_back(std::move(f));
  }
  return rows;
}

std::vector<double> ReadNpy(const std::string& path, std::vector<size_t>& shape) {
  RequireFile(path, "an NPY array written by drnsim run");
  const std::string data = ReadFile(path);
  auto bad = [&](const std::string& got) -> void {
    ThrowInputError(path, 0, "", got, "an NPY file (little-endian float64 or float32, C order)");
  };
  if (data.size() < 10 || data.compare(0, 6, "\x93NUMPY") != 0) bad("no NPY magic");
  const int major = static_cast<unsigned char>(data[6]);
  size_t header_len = 0, start = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(data[8]) | static_cast<unsigned char>(data[9]) << 8;
    start = 10;
  } else if (major == 2 || major == 3) {
    if (data.size() < 12) bad("a truncated header");
    for (int i = 0; i < 4; ++i)
      header_len |= static_cast<size_t>(static_cast<unsigned char>(data[8 + i])) << (8 * i);
    start = 12;
  } else {
    bad(fmt::format("NPY version {}", major));
  }
  if (start + header_len > data.size()) bad("a truncated header");
  const std::string h = data.substr(start, header_len);
  size_t item = 0;
  if (h.find("'descr': '<f8'") != std::string::npos)
    item = 8;
  else if (h.find("'descr': '<f4'") != std::string::npos)
    item = 4;
  else
    bad("dtype other than '<f8' or '<f4'");
  if (h.find("'fortran_order': False") == std::string::npos) bad("Fortran order");
  const size_t a = h.find("'shape': ("), b = h.find(')', a);
  if (a == std::string::npos || b == std::string::npos) bad("no shape");
  shape.clear();
  std::stringstream ss(h.substr(a + 10, b - a - 10));
  for (std::string f; std::getline(ss, f, ',');) {
    f.erase(0, f.find_first_not_of(' '));
    if (f.empty()) continue;
    char* end = nullptr;
    unsigned long long v = std::strtoull(f.c_str(), &end, 10);
    if (end == f.c_str()) bad("shape '" + h.substr(a + 10, b - a - 10) + "'");
    shape.push_back(static_cast<size_t>(v));
  }
  size_t count = 1;
  for (size_t s : shape) count *= s;
  const size_t offset = start + header_len;
  if (data.size() - offset != count * item)
    bad(fmt::format("{} data bytes for shape ({})", data.size() - offset, fmt::join(shape, ", ")));
  std::vector<double> out(count);
  for (size_t i = 0; i < count; ++i) {
    if (item == 8) {
      std::memcpy(&out[i], data.data() + offset + 8 * i, 8);
    } else {
      float f;
      std::memcpy(&f, data.data() + offset + 4 * i, 4);
      out[i] = f;
    }
  }
  return out;
}

RunData ReadRunDir(const std::string& dir, const ViewOptions& options) {
  if (!fs::is_directory(dir))
    ThrowInputError(dir, 0, "", "no such directory", "a directory written by drnsim run");
  RunData d;
  d.dir = dir;
  const std::string config_path = PathIn(dir, "config.yaml");
  RequireFile(config_path, "the resolved config written by drnsim run");
  d.config = mission::LoadMissionConfig(config_path, {});
  d.scene = d.config.scene;
  if (d.scene.empty())
    ThrowInputError(config_path, 0, "scene", "nothing", "the scene the run was made on");
  d.uavs = d.config.uavs;
  d.steps = d.config.steps;

  // Only the last episode of run 0 is recorded (RunArtifacts); say what exists.
  if (options.run != -1 && options.run != 0)
    ThrowInputError(
        "--run", 0, "", fmt::format("{}", options.run),
        fmt::format("0: only run 0 of the {} runs in {} is recorded", d.config.mc_runs, dir));
  if (options.episode != -1 && options.episode != d.config.episodes)
    ThrowInputError("--episode", 0, "", fmt::format("{}", options.episode),
                    fmt::format("{}: only the last episode ({} of {}) of run 0 in {} is recorded",
                                d.config.episodes, d.config.episodes, d.config.episodes, dir));
  d.run = 0;
  d.episode = d.config.episodes;

  const std::string summary_path = PathIn(dir, "summary.json");
  nlohmann::json summary = ReadJson(summary_path);
  const std::pair<const char*, int> expect[] = {{"mc_runs", d.config.mc_runs},
                                                {"episodes", d.config.episodes},
                                                {"steps", d.config.steps},
                                                {"uavs", d.config.uavs}};
  for (const auto& [key, value] : expect)
    if (JsonInt(summary, summary_path, key) != value)
      ThrowInputError(summary_path, 0, key, summary[key].dump(),
                      fmt::format("{} (config.yaml)", value));

  d.model = grid::GridModel::Load(d.scene);
  const auto& g = d.model->grid();
  if (static_cast<size_t>(d.uavs) > d.model->uav_starts().size())
    ThrowInputError(config_path, 0, "uavs", fmt::format("{}", d.uavs),
                    fmt::format("at most the {} UAV starts of scene {}",
                                d.model->uav_starts().size(), d.scene));

  ReadTrajectories(dir, d);
  ReadScans(dir, d);
  ReadFlight(dir, d);
  for (int i = 0; i < d.uavs; ++i)
    d.maps.push_back(
        ReadMap(dir, fmt::format("belief_uav{}", i), fmt::format("UAV {} belief", i), g));
  d.maps.push_back(ReadMap(dir, "belief_team", "team map", g));
  d.maps.push_back(ReadMap(dir, "ground_truth", "ground truth", g));
  ReadCurves(dir, d);
  ReadRunRecord(dir, d);
  return d;
}

}  // namespace drnsim::viewer
