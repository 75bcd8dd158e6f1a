#include "drnsim/experiment/run_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "drnsim/grid/reachability.h"

namespace drnsim::experiment {
namespace {

std::vector<grid::CellId> FlyingStarts(const mission::MissionWorld& world,
                                       const mission::MissionConfig& config) {
  std::vector<grid::CellId> starts;
  const auto& all = world.model->uav_starts();
  for (size_t i = 0; i < all.size() && i < static_cast<size_t>(config.uavs); ++i)
    starts.push_back(all[i].cell);
  return starts;
}

}  // namespace

std::vector<std::string> PreRunWarnings(const mission::MissionWorld& world,
                                        const mission::MissionConfig& config) {
  std::vector<std::string> out;
  const std::vector<grid::CellId> starts = FlyingStarts(world, config);
  const std::vector<int32_t> steps =
      grid::MoveDistances(world.grid(), *world.traversability, starts);
  // A UAV meets the success rule within success_distance_m of the target (docs/model.md §7), so
  // it may stop that many cells short of it: only a target beyond K plus those cells is hopeless.
  const int32_t short_of = static_cast<int32_t>(
      std::floor(world.model->spec().radio.success_distance_m / world.grid().cell_m()));
  for (const auto& t : world.model->targets()) {
    const int32_t d = steps[static_cast<size_t>(t.cell)];
    if (d - short_of > config.steps)
      out.push_back(fmt::format(
          "target '{}' is {} moves from the nearest flying UAV's start: even stopping {} cells "
          "short of it (radio.success_distance_m), more than the K = {} steps of an episode; no "
          "episode can find it (raise `steps`)",
          t.name, d, short_of, config.steps));
  }
  return out;
}

RunReport MakeRunReport(const MonteCarloResult& mc, const mission::MissionWorld& world,
                        const mission::MissionConfig& config) {
  RunReport rep;
  const auto& targets = world.model->targets();
  const int T = static_cast<int>(targets.size());
  const int E = config.episodes;
  rep.episodes = static_cast<int>(mc.runs.size()) * E;
  int64_t visited = 0, refused = 0, uav_steps = 0;
  std::vector<int64_t> found(static_cast<size_t>(T), 0), decoded(static_cast<size_t>(T), 0);
  bool decoded_known = true;  // false when an older record lacks the counter
  for (const auto& r : mc.runs) {
    decoded_known = decoded_known && static_cast<int>(r.target_decoded_episodes.size()) == T;
    for (int e = 0; e < E; ++e) {
      const bool success = r.khat[static_cast<size_t>(e)] >= 0;
      rep.successful_episodes += success;
      for (int t = 0; t < T; ++t)
        found[static_cast<size_t>(t)] +=
            T > 1 ? r.found_step[static_cast<size_t>(e) * T + t] >= 0 : success;
    }
    for (int t = 0; t < T && t < static_cast<int>(r.target_decoded_episodes.size()); ++t)
      decoded[static_cast<size_t>(t)] += r.target_decoded_episodes[static_cast<size_t>(t)];
    visited += r.cells_visited;
    refused += r.refused_moves;
    uav_steps += r.uav_steps;
  }
  const double n_ep = std::max(rep.episodes, 1);
  for (int t = 0; t < T; ++t)
    rep.targets.push_back({targets[static_cast<size_t>(t)].name,
                           static_cast<double>(found[static_cast<size_t>(t)]) / n_ep,
                           static_cast<double>(decoded[static_cast<size_t>(t)]) / n_ep});

  const std::vector<uint8_t> flown = mission::FlownRegions(world, config.uavs);
  for (size_t k = 0; k < flown.size(); ++k)
    rep.reachable_free_cells += flown[k] ? world.reachability.component_size[k] : 0;
  rep.mean_cells_visited =
      mc.runs.empty() ? 0.0 : static_cast<double>(visited) / static_cast<double>(mc.runs.size());
  rep.visited_reachable_fraction =
      rep.reachable_free_cells > 0 ? rep.mean_cells_visited / rep.reachable_free_cells : 0.0;
  rep.refused_fraction =
      uav_steps > 0 ? static_cast<double>(refused) / static_cast<double>(uav_steps) : 0.0;

  if (rep.episodes > 0) {
    for (const auto& t : rep.targets) {
      if (decoded_known && t.decoded_fraction == 0)
        rep.warnings.push_back(fmt::format(
            "target '{}' was never decoded in any of the {} episodes: no UAV came within radio "
            "range of it (its SNR never reached the decode threshold)",
            t.name, rep.episodes));
    }
    if (T > 1 && rep.successful_episodes == 0 &&
        std::all_of(rep.targets.begin(), rep.targets.end(),
                    [](const TargetOutcome& t) { return t.found_fraction > 0; }))
      rep.warnings.push_back(
          "every target was found in some episode, but never all of them in one: success needs "
          "all targets found within K steps");
  }
  if (rep.refused_fraction > 0.5)
    rep.warnings.push_back(fmt::format(
        "{:.0f} % of the UAV-steps were moves refused because another UAV held the cell (the UAVs "
        "block each other; held_cell: reselect lets a refused UAV choose again)",
        100 * rep.refused_fraction));
  return rep;
}

std::string RunReportText(const RunReport& report, const MonteCarloResult& mc) {
  std::string out;
  for (const auto& t : report.targets)
    out += fmt::format("target {:<10} found in {:5.1f} % of episodes, decoded in {:5.1f} %\n",
                       t.name, 100 * t.found_fraction, 100 * t.decoded_fraction);
  out +=
      fmt::format("coverage   {:.0f} of the {} reachable free cells visited per run ({:.1f} %)\n",
                  report.mean_cells_visited, report.reachable_free_cells,
                  100 * report.visited_reachable_fraction);
  if (report.successful_episodes > 0)
    out += fmt::format("mean k_hat {:.2f} steps over the {} of {} episodes that succeeded\n",
                       mc.sr.mean_khat, report.successful_episodes, report.episodes);
  else
    out += fmt::format("no episode succeeded in {} (mean k_hat undefined)\n",
                       report.episodes == 1 ? std::string("the one episode")
                                            : fmt::format("{} episodes", report.episodes));
  return out;
}

}  // namespace drnsim::experiment
