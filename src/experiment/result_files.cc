#include "drnsim/experiment/result_files.h"

#include "drnsim/experiment/run_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "drnsim/core/npy.h"
#include "drnsim/core/version.h"
#include "drnsim/grid/map_export.h"
#include "drnsim/mapping/mapping_params.h"
#include "drnsim/mapping/octo_map.h"

namespace drnsim::experiment {
namespace fs = std::filesystem;

ArtifactSums WriteRunArtifacts(const std::string& dir, const mission::MissionWorld& world,
                               const mission::MissionConfig& config,
                               const mission::RunArtifacts& a) {
  const auto& g = world.grid();
  std::vector<std::string> names;  // every file written, relative to dir
  auto path = [&](const std::string& name) {
    names.push_back(name);
    return (fs::path(dir) / name).string();
  };
  const int M = static_cast<int>(a.trajectories.size());
  // Trajectories of the last episode (run 0).
  std::string csv = "uav,step,cell_x,cell_y,x_m,y_m,reward\n";
  for (int i = 0; i < M; ++i) {
    const auto& tr = a.trajectories[static_cast<size_t>(i)];
    for (size_t k = 0; k < tr.size(); ++k) {
      Eigen::Vector2i c = g.Coords(tr[k]);
      Eigen::Vector3d p = g.Centre_m(tr[k]);
      double r = k == 0 ? 0.0 : a.rewards[static_cast<size_t>(i)][k - 1];
      csv += fmt::format("{},{},{},{},{:.4f},{:.4f},{:.9g}\n", i, k, c.x(), c.y(), p.x(), p.y(), r);
    }
  }
  WriteFileAtomic(path("trajectories.csv"), csv);

  // The radar's scans of the same episode (docs/viewer.md): scans.npy (M, K, beams), the
  // detected range in metres per beam at steps 1..K (−1: no return, ScanVector::kNoReturn),
  // and scan_headings.npy (M, K), the heading in degrees (0 = +x, 90 = +y) of each scan.
  if (M > 0 && !a.scans[0].empty()) {
    const size_t K = a.scans[0].size();
    const size_t B = static_cast<size_t>(world.scan_geometry.num_beams);
    std::vector<double> ranges, headings;
    ranges.reserve(static_cast<size_t>(M) * K * B);
    headings.reserve(static_cast<size_t>(M) * K);
    for (const auto& per_uav : a.scans) {
      DRNSIM_DEMAND(per_uav.size() == K);
      for (const auto& s : per_uav) {
        DRNSIM_DEMAND(s.range_m.size() == B);
        ranges.insert(ranges.end(), s.range_m.begin(), s.range_m.end());
        headings.push_back(mapping::HeadingYawRad(s.heading) * 180.0 / std::numbers::pi);
      }
    }
    WriteNpy(path("scans.npy"), ranges, {static_cast<size_t>(M), K, B});
    WriteNpy(path("scan_headings.npy"), headings, {static_cast<size_t>(M), K});
  }

  // Flight mode (docs/flight.md): the last episode's poses at the physics rate, when each
  // mission step ended, and every collision of run 0.
  if (config.mode == mission::Mode::kFlight) {
    std::string f = "t_s,uav,x_m,y_m,z_m,yaw_deg\n";
    for (const auto& s : a.flight_samples)
      f += fmt::format("{:.6f},{},{:.6f},{:.6f},{:.6f},{:.4f}\n", s.t_s, s.uav, s.position_m.x(),
                       s.position_m.y(), s.position_m.z(), s.yaw_deg);
    WriteFileAtomic(path("flight_trajectory.csv"), f);
    std::string st = "step,t_s\n";
    for (size_t k = 0; k < a.flight_step_end_s.size(); ++k)
      st += fmt::format("{},{:.6f}\n", k + 1, a.flight_step_end_s[k]);
    WriteFileAtomic(path("flight_steps.csv"), st);
    std::string col = "episode,step,t_s,uav,other,x_m,y_m,z_m,impulse_ns\n";
    for (const auto& c : a.collisions)
      col += fmt::format("{},{},{:.6f},{},{},{:.6f},{:.6f},{:.6f},{:.9g}\n", c.episode, c.step,
                         c.t_s, c.uav, c.other, c.position_m.x(), c.position_m.y(),
                         c.position_m.z(), c.impulse_ns);
    WriteFileAtomic(path("collisions.csv"), col);
  }

  // Final Q-tables: (tasks, height, width, actions) so that q[0, y, x, a] is cell (x, y).
  for (int t = 0; t < a.q.num_tables(); ++t) {
    const auto& table = a.q.table(a.q.shared() ? 0 : t);
    std::string name = a.q.shared() ? "q_shared.npy" : fmt::format("q_uav{}.npy", t);
    WriteNpy(path(name), table.values(),
             {static_cast<size_t>(table.num_tasks()), static_cast<size_t>(g.height()),
              static_cast<size_t>(g.width()), 4});
  }

  // Beliefs at the end of the last episode, the fused team map and the ground truth.
  std::vector<grid::MapMarker> markers;
  for (int i = 0; i < M; ++i)
    markers.push_back({a.trajectories[static_cast<size_t>(i)].back(), 40, 90, 230});
  for (const auto& t : world.model->targets()) markers.push_back({t.cell, 220, 40, 40});
  // A ROS map is PREFIX.pgm + PREFIX.yaml (grid/map_export.h), and a PNG beside it.
  auto map_files = [&](const std::string& stem, const std::vector<double>& probability) {
    path(stem + ".pgm");
    path(stem + ".yaml");
    grid::WriteRosMap((fs::path(dir) / stem).string(), g, probability);
    grid::WriteMapPng(path(stem + ".png"), g, probability, markers);
  };
  for (int i = 0; i < M; ++i)
    map_files(fmt::format("belief_uav{}", i), a.belief_probability[static_cast<size_t>(i)]);
  map_files("belief_team", a.team_probability);
  map_files("ground_truth", grid::GroundTruthProbability(g));

  // OctoMap of the last episode's scans, per UAV and for the team.
  mapping::OctoMapper octo(g, world.scan_geometry, world.mapping, M);
  sensing::ScanVector scan;
  for (int i = 0; i < M; ++i)
    for (const auto& s : a.scans[static_cast<size_t>(i)]) {
      scan.range_m = s.range_m;
      octo.Insert(i, mapping::PoseAtCell(g, s.cell, s.heading), scan);
    }
  for (int i = 0; i < M; ++i) octo.WriteUavBt(i, path(fmt::format("octomap_uav{}.bt", i)));
  octo.WriteTeamBt(path("octomap_team.bt"));

  // The checksums of what is on disk now, read back (every writer above is atomic).
  ArtifactSums sums;
  for (const auto& name : names) sums[name] = Fnv1a64Hex(ReadFile((fs::path(dir) / name).string()));
  return sums;
}

bool ArtifactsIntact(const std::string& dir, const ArtifactSums& sums) {
  std::error_code ec;
  for (const auto& [name, sum] : sums) {
    const fs::path p = fs::path(dir) / name;
    if (!fs::is_regular_file(p, ec) || Fnv1a64Hex(ReadFile(p.string())) != sum) return false;
  }
  return true;
}

void WriteMonteCarloOutputs(const std::string& dir, const mission::MissionWorld& world,
                            const mission::MissionConfig& config, const MonteCarloResult& mc,
                            const std::string& scene_name) {
  const auto& sr = mc.sr;
  std::string csv =
      "episode,sr_cumulative,sr_cumulative_lo,sr_cumulative_hi,sr_per_episode,"
      "sr_per_episode_lo,sr_per_episode_hi,success_fraction\n";
  for (size_t e = 0; e < sr.cumulative.size(); ++e)
    csv += fmt::format("{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", e + 1,
                       sr.cumulative[e].mean, sr.cumulative[e].lo, sr.cumulative[e].hi,
                       sr.per_episode[e].mean, sr.per_episode[e].lo, sr.per_episode[e].hi,
                       sr.success_fraction[e]);
  WriteFileAtomic((fs::path(dir) / "sr.csv").string(), csv);

  // IS per step of the recorded episodes, mean and 95 % CI over runs.
  std::string is =
      "episode,step,is_mean_uav,is_mean_uav_lo,is_mean_uav_hi,is_team,is_team_lo,"
      "is_team_hi\n";
  if (!mc.runs.empty()) {
    const auto& eps = mc.runs[0].is_episodes;
    const size_t K = static_cast<size_t>(config.steps);
    std::vector<double> a(mc.runs.size()), b(mc.runs.size());
    for (size_t ei = 0; ei < eps.size(); ++ei)
      for (size_t k = 0; k < K; ++k) {
        for (size_t r = 0; r < mc.runs.size(); ++r) {
          a[r] = mc.runs[r].is_mean_uav[ei * K + k];
          b[r] = mc.runs[r].is_team[ei * K + k];
        }
        auto ma = mission::MeanWithCi(a, false), mb = mission::MeanWithCi(b, false);
        is += fmt::format("{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", eps[ei], k + 1,
                          ma.mean, ma.lo, ma.hi, mb.mean, mb.lo, mb.hi);
      }
  }
  WriteFileAtomic((fs::path(dir) / "is.csv").string(), is);

  nlohmann::json j;
  j["drnsim_version"] = Version();
  j["scene"] = scene_name;
  j["mc_runs"] = config.mc_runs;
  j["episodes"] = config.episodes;
  j["steps"] = config.steps;
  j["uavs"] = config.uavs;
  j["seed"] = config.seed;
  j["cooperation"] = std::string(learning::ToString(config.cooperation.scheme));
  std::vector<double> cum, per, lo, hi;
  for (const auto& c : sr.cumulative) {
    cum.push_back(c.mean);
    lo.push_back(c.lo);
    hi.push_back(c.hi);
  }
  for (const auto& c : sr.per_episode) per.push_back(c.mean);
  j["sr_by_episode"] = cum;  // the default reading (docs/model.md §7)
  j["sr_by_episode_lo"] = lo;
  j["sr_by_episode_hi"] = hi;
  j["sr_per_episode_by_episode"] = per;
  j["success_fraction_by_episode"] = sr.success_fraction;
  j["mean_khat"] =
      std::isnan(sr.mean_khat) ? nlohmann::json(nullptr) : nlohmann::json(sr.mean_khat);
  int64_t hits = 0, refused = 0;
  for (const auto& r : mc.runs) {
    hits += r.obstacle_hits;
    refused += r.refused_moves;
  }
  // Several targets (docs/model.md §6): mean found step per target and episode over the runs that
  // found it, the fraction of runs that found it, and how often two UAVs shared a target.
  if (!mc.runs.empty() && mc.runs[0].num_targets > 1) {
    const int T = mc.runs[0].num_targets;
    nlohmann::json targets = nlohmann::json::array();
    for (int t = 0; t < T; ++t) {
      std::vector<nlohmann::json> mean_step;
      std::vector<double> found_fraction;
      for (int e = 0; e < config.episodes; ++e) {
        double sum = 0;
        int n = 0;
        for (const auto& r : mc.runs) {
          int k = r.found_step[static_cast<size_t>(e) * T + t];
          if (k > 0) {
            sum += k;
            ++n;
          }
        }
        mean_step.push_back(n ? nlohmann::json(sum / n) : nlohmann::json(nullptr));
        found_fraction.push_back(double(n) / double(mc.runs.size()));
      }
      targets.push_back({{"name", world.model->targets()[static_cast<size_t>(t)].name},
                         {"mean_found_step_by_episode", mean_step},
                         {"found_fraction_by_episode", found_fraction}});
    }
    j["targets"] = targets;
    int64_t instants = 0, shared = 0;
    for (const auto& r : mc.runs) {
      instants += r.assign_instants;
      shared += r.shared_instants;
    }
    j["assignment"] = mission::ToString(config.assignment);
    j["assign_instants"] = instants;
    j["shared_target_fraction"] = instants ? double(shared) / double(instants) : 0.0;
  }
  {  // What the run tells about itself (run_report.h).
    const RunReport rep = MakeRunReport(mc, world, config);
    nlohmann::json targets = nlohmann::json::array();
    for (const auto& t : rep.targets)
      targets.push_back({{"name", t.name},
                         {"found_fraction", t.found_fraction},
                         {"decoded_fraction", t.decoded_fraction}});
    j["outcome"] = {{"targets", targets},
                    {"successful_episodes", rep.successful_episodes},
                    {"episodes", rep.episodes},
                    {"reachable_free_cells", rep.reachable_free_cells},
                    {"mean_cells_visited", rep.mean_cells_visited},
                    {"visited_reachable_fraction", rep.visited_reachable_fraction},
                    {"refused_fraction", rep.refused_fraction},
                    {"warnings", rep.warnings}};
  }
  j["mode"] = mission::ToString(config.mode);
  if (config.mode == mission::Mode::kFlight) {
    int64_t physics_steps = 0, timeouts = 0, wall = 0, uav = 0;
    double max_impulse = 0;
    for (const auto& r : mc.runs) {
      physics_steps += r.physics_steps;
      timeouts += r.flight_timeouts;
      wall += r.wall_collisions;
      uav += r.uav_collisions;
      max_impulse = std::max(max_impulse, r.max_impulse_ns);
    }
    const double simulated_s =
        static_cast<double>(physics_steps) / world.model->spec().flight.physics_rate_hz;
    const double fresh_cpu = mc.cpu_s;
    const double fresh_share =
        double(config.mc_runs - mc.runs_resumed) / std::max(1, config.mc_runs);
    j["flight"] = {
        {"physics_steps", physics_steps},
        {"simulated_s", simulated_s},
        {"real_time_factor_per_cpu_s", fresh_cpu > 0 ? simulated_s * fresh_share / fresh_cpu : 0.0},
        {"step_timeouts", timeouts},
        {"wall_collisions", wall},
        {"uav_collisions", uav},
        {"max_impulse_ns", max_impulse}};
  }
  j["obstacle_hits"] = hits;
  j["refused_moves"] = refused;
  j["uav_steps"] = mc.uav_steps;
  j["runs_resumed"] = mc.runs_resumed;
  j["wall_s"] = mc.wall_s;
  j["cpu_s"] = mc.cpu_s;
  j["world_build_s"] = world.build_s;
  j["world_build_wall_s"] = world.build_s;
  j["world_build_cpu_s"] = world.build_cpu_s;
  if (world.radar_cache) {
    // How the cache filled (docs/performance.md, "World build"): not a result, so
    // tools/compare_results.py ignores it.
    const auto& c = *world.radar_cache;
    j["radar_cache"] = {{"entries", c.num_entries()},
                        {"ready", c.num_ready()},
                        {"traced", c.num_traced()},
                        {"traced_in_build", world.radar_cache_traced_in_build},
                        {"from_disk", world.radar_cache_from_disk},
                        {"file", world.radar_cache_file.string()}};
  }
  j["free_range_m"] = world.mapping.free_range_m;
  const int64_t fresh =
      mc.uav_steps * (config.mc_runs - mc.runs_resumed) / std::max(1, config.mc_runs);
  j["uav_steps_per_s"] = mc.wall_s > 0 ? double(fresh) / mc.wall_s : 0.0;
  j["uav_steps_per_cpu_s"] = mc.cpu_s > 0 ? double(fresh) / mc.cpu_s : 0.0;
  WriteFileAtomic((fs::path(dir) / "summary.json").string(),
                  j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

namespace {
std::string Thousands(uint64_t n) {
  std::string d = std::to_string(n), out;
  for (size_t i = 0; i < d.size(); ++i) {
    if (i > 0 && (d.size() - i) % 3 == 0) out += ',';
    out += d[i];
  }
  return out;
}
}  // namespace

std::string WorldBuildLine(const mission::MissionWorld& world) {
  std::string line =
      fmt::format("world built in {:.1f} s ({:.1f} s CPU", world.build_s, world.build_cpu_s);
  if (world.radar_cache) {
    const auto& c = *world.radar_cache;
    const uint64_t traced = static_cast<uint64_t>(c.num_traced());
    const uint64_t in_runs = traced - std::min<uint64_t>(traced, world.radar_cache_traced_in_build);
    line += fmt::format("; radar cache {} of {} entries traced", Thousands(traced),
                        Thousands(c.num_entries()));
    if (in_runs > 0) line += fmt::format(" ({} during the runs)", Thousands(in_runs));
    if (!world.radar_cache_file.empty())
      line += fmt::format(", {} from disk", Thousands(world.radar_cache_from_disk));
  }
  return line + ")";
}

std::string SrTable(const MonteCarloResult& mc, const mission::MissionConfig& config) {
  std::string out = fmt::format("{:>8}  {:>26}  {:>26}  {:>8}\n", "episode",
                                "SR cumulative [95% CI]", "SR per episode [95% CI]", "P_e");
  std::vector<int> show;
  for (int e : {1, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100})
    if (e <= config.episodes) show.push_back(e);
  if (show.empty() || show.back() != config.episodes) show.push_back(config.episodes);
  for (int e : show) {
    const auto& c = mc.sr.cumulative[static_cast<size_t>(e - 1)];
    const auto& p = mc.sr.per_episode[static_cast<size_t>(e - 1)];
    out += fmt::format("{:>8}  {:>8.3f} [{:.3f}, {:.3f}]  {:>8.3f} [{:.3f}, {:.3f}]  {:>8.2f}\n", e,
                       c.mean, c.lo, c.hi, p.mean, p.lo, p.hi,
                       mc.sr.success_fraction[static_cast<size_t>(e - 1)]);
  }
  return out;
}

}  // namespace drnsim::experiment
