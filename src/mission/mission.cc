#include "drnsim/mission/mission.h"

#include <cmath>

#include "drnsim/core/error.h"
#include "drnsim/core/random.h"
#include "drnsim/grid/move_resolution.h"
#include "drnsim/learning/epsilon.h"
#include "drnsim/learning/policy.h"
#include "drnsim/learning/q_learning.h"
#include "drnsim/mapping/image_similarity.h"

namespace drnsim::mission {
namespace {

using grid::Action;
using grid::CellId;

bool RecordIs(const MissionConfig& c, int episode) {
  switch (c.is_episodes) {
    case IsEpisodes::kAll:
      return true;
    case IsEpisodes::kNone:
      return false;
    default:
      return episode <= 2 || episode == c.episodes;
  }
}

// The axis heading nearest to `deg` (grid mode: headings are move directions, spec §1).
Action NearestAxisAction(double deg) {
  double d = std::fmod(std::fmod(deg, 360.0) + 360.0, 360.0);
  int k = static_cast<int>(std::lround(d / 90.0)) % 4;  // 0: +x, 1: +y, 2: −x, 3: −y
  static constexpr Action kByQuarter[4] = {Action::kRight, Action::kUp, Action::kLeft,
                                           Action::kDown};
  return kByQuarter[k];
}

// Per-UAV state of a run, allocated once before the loops.
struct UavState {
  CellId cell = grid::kNoCell;
  Action heading = Action::kRight;
  bool hovering = false;
  RandomStream explore;
  RandomStream shadowing;
  RandomStream radar_noise;
  mapping::OccupancyBelief belief;
  sensing::ScanVector scan;
  std::vector<double> energy_j;
  sensing::RadarScratch scratch;
};

}  // namespace

RunResult RunMission(const MissionWorld& world, const MissionConfig& config, int run,
                     RunArtifacts* artifacts) {
  const auto& g = world.grid();
  const auto& model = *world.model;
  const int M = config.uavs;
  const int K = config.steps;
  const int T = 1;  // one target: task 0 (several targets: issue 7)
  const int target = 0;
  const int num_states = g.num_cells();
  const auto& radio_params = model.spec().radio;
  const auto& radio_c = world.radio[target];
  const double target_power = model.targets()[target].power_dbm;
  const learning::EpsilonSchedule eps = config.Epsilon();
  const uint64_t run_key = static_cast<uint64_t>(run);

  std::vector<UavState> uavs;
  uavs.reserve(static_cast<size_t>(M));
  for (int i = 0; i < M; ++i) {
    const uint64_t u = static_cast<uint64_t>(i);
    uavs.push_back(
        UavState{grid::kNoCell, Action::kRight, false,
                 RandomStream(config.seed, {run_key, u, uint64_t(StreamPurpose::kExploration)}),
                 RandomStream(config.seed, {run_key, u, uint64_t(StreamPurpose::kShadowing)}),
                 RandomStream(config.seed, {run_key, u, uint64_t(StreamPurpose::kRadarNoise)}),
                 mapping::OccupancyBelief(g, world.radar, world.mapping), sensing::ScanVector{},
                 std::vector<double>(world.radar_model->matrix_size()), sensing::RadarScratch{}});
    uavs.back().scan.range_m.assign(static_cast<size_t>(world.radar.num_beams),
                                    sensing::ScanVector::kNoReturn);
  }

  learning::TeamQTables q = learning::TeamQTables::For(config.cooperation.scheme, M, T, num_states);
  const bool distributed = learning::IsDistributed(config.cooperation.scheme);
  learning::QSharing sharing;
  if (distributed) sharing = learning::QSharing(config.cooperation, M, T, num_states);
  learning::NeighbourMask neighbours(M, true);
  const bool ranged = std::isfinite(config.cooperation.comm_range_m) || config.cooperation.los_only;

  mapping::ImageSimilarityEvaluator is_eval(g);
  std::vector<double> team_log_odds(static_cast<size_t>(g.num_cells()));
  std::vector<const mapping::OccupancyBelief*> belief_ptrs;
  for (auto& u : uavs) belief_ptrs.push_back(&u.belief);

  std::vector<CellId> current(static_cast<size_t>(M)), desired(static_cast<size_t>(M));
  std::vector<int> action(static_cast<size_t>(M));
  std::vector<CellId> prev(static_cast<size_t>(M));
  std::vector<double> reward(static_cast<size_t>(M));
  std::vector<uint8_t> arrived(static_cast<size_t>(M));
  std::vector<learning::RowKey> keys(static_cast<size_t>(M));
  grid::ResolvedMoves moves;
  moves.cells.reserve(static_cast<size_t>(M));
  moves.outcomes.reserve(static_cast<size_t>(M));

  RunResult result;
  result.run = run;
  result.khat.assign(static_cast<size_t>(config.episodes), -1);

  for (int e = 1; e <= config.episodes; ++e) {
    const bool last = e == config.episodes;
    const bool record_is = RecordIs(config, e);
    if (record_is) result.is_episodes.push_back(e);
    // Resets (spec §5): positions and beliefs per episode; Q-tables are kept.
    for (int i = 0; i < M; ++i) {
      auto& u = uavs[static_cast<size_t>(i)];
      u.cell = model.uav_starts()[static_cast<size_t>(i)].cell;
      u.heading = NearestAxisAction(model.uav_starts()[static_cast<size_t>(i)].heading_deg);
      u.hovering = false;
      u.belief.Reset();
    }
    if (artifacts && last) {
      artifacts->trajectories.assign(static_cast<size_t>(M), {});
      artifacts->rewards.assign(static_cast<size_t>(M), {});
      artifacts->scans.assign(static_cast<size_t>(M), {});
      for (int i = 0; i < M; ++i)
        artifacts->trajectories[static_cast<size_t>(i)].push_back(
            uavs[static_cast<size_t>(i)].cell);
    }

    for (int k = 1; k <= K; ++k) {
      const double epsilon = learning::Epsilon(eps, e, k);
      // 1. Actions: ε-greedy; a blocked move costs −1 for (s, a) with s' = s, then the UAV
      //    selects again among the open moves in the same step (spec §5).
      for (int i = 0; i < M; ++i) {
        auto& u = uavs[static_cast<size_t>(i)];
        const size_t si = static_cast<size_t>(i);
        current[si] = u.cell;
        prev[si] = u.cell;
        action[si] = learning::kNoAction;
        desired[si] = u.cell;
        if (u.hovering) continue;
        learning::QTable& table = q.table(i);
        int a = learning::EpsilonGreedyAction(table, target, u.cell, learning::kAllActions, epsilon,
                                              u.explore);
        if (world.traversability->IsBlocked(u.cell, static_cast<Action>(a))) {
          ++result.obstacle_hits;
          learning::QLearningUpdate(table, config.q, target, u.cell, a,
                                    config.reward.obstacle_penalty, u.cell);
          learning::ActionMask open = 0;
          for (int b = 0; b < grid::kNumActions; ++b)
            if (!world.traversability->IsBlocked(u.cell, static_cast<Action>(b)))
              open |= learning::ActionBit(b);
          a = learning::EpsilonGreedyAction(table, target, u.cell, open, epsilon, u.explore);
        }
        action[si] = a;
        if (a != learning::kNoAction) desired[si] = g.Neighbour(u.cell, static_cast<Action>(a));
      }
      // 2. Simultaneous moves; a move into a cell another UAV holds is refused without a
      //    penalty (spec §5, grid/move_resolution.h).
      grid::ResolveMoves(current, desired, moves);
      for (int i = 0; i < M; ++i) {
        auto& u = uavs[static_cast<size_t>(i)];
        const size_t si = static_cast<size_t>(i);
        if (moves.refused(si)) {
          ++result.refused_moves;
          action[si] = learning::kNoAction;  // no Q update for a move that did not happen
        }
        if (moves.outcomes[si] == grid::MoveOutcome::kMoved) {
          u.cell = moves.cells[si];
          u.heading = static_cast<Action>(action[si]);  // heading = last executed move (§1)
        }
      }
      // 3. Sensing and rewards (eqs. 9–13), 4. local Q updates in UAV index order (eq. 8,
      //    eq. 14 for CC's shared table).
      bool all_arrived = true;
      for (int i = 0; i < M; ++i) {
        auto& u = uavs[static_cast<size_t>(i)];
        const size_t si = static_cast<size_t>(i);
        const int heading_index = sensing::AxisHeadingOfAction(u.heading);
        if (config.radar_noise) {
          world.radar_cache->NoisyScan(u.cell, sensing::AxisHeadingDeg(heading_index),
                                       u.radar_noise, u.scratch, u.energy_j);
          sensing::ComputeScanVector(world.radar, u.energy_j, u.scan);
        } else {
          u.scan.range_m = world.NoiselessScan(u.cell, heading_index).range_m;
        }
        const mapping::ScanUpdate su =
            u.belief.Update(*world.footprints, u.cell, u.heading, u.scan);
        const sensing::RadioMeasurement meas = sensing::Measure(
            radio_params, target_power, world.los->at(target, u.cell), u.shadowing);
        const double r_d = sensing::DetectionReward(meas, radio_c, config.detection_reward);
        const bool at_target = meas.snr_db >= radio_c.zeta_db;
        reward[si] =
            learning::CombineReward(config.reward, r_d, su.coverage_reward, su.mapping_reward);
        if (!u.hovering && action[si] != learning::kNoAction) {
          const bool terminal = config.arrival == Arrival::kHover && at_target;
          if (terminal)
            learning::QLearningTerminalUpdate(q.table(i), config.q, target, prev[si], action[si],
                                              reward[si]);
          else
            learning::QLearningUpdate(q.table(i), config.q, target, prev[si], action[si],
                                      reward[si], u.cell);
        }
        if (config.arrival == Arrival::kHover) {
          if (at_target) u.hovering = true;
          all_arrived = all_arrived && u.hovering;
        } else {
          all_arrived = all_arrived && at_target;
        }
        keys[si] = learning::RowKey{target, prev[si]};
        ++result.uav_steps;
        if (artifacts && last) {
          artifacts->trajectories[si].push_back(u.cell);
          artifacts->rewards[si].push_back(reward[si]);
          artifacts->scans[si].push_back({u.cell, u.heading, u.scan.range_m});
        }
      }
      // 5. Cooperation after the local updates (Fig. 2, eqs. 15–17).
      if (distributed) {
        if (ranged) {
          for (int i = 0; i < M; ++i)
            for (int j = 0; j < M; ++j) {
              if (i == j) continue;
              const Eigen::Vector3d a = g.Centre_m(uavs[static_cast<size_t>(i)].cell);
              const Eigen::Vector3d b = g.Centre_m(uavs[static_cast<size_t>(j)].cell);
              bool heard = (a - b).norm() <= config.cooperation.comm_range_m;
              if (heard && config.cooperation.los_only && (a - b).norm() > 0) {
                geometry::Ray ray;
                ray.origin = a.cast<float>();
                ray.direction = (b - a).normalized().cast<float>();
                ray.t_near_m = 1e-4f;
                ray.t_far_m = static_cast<float>((b - a).norm()) - 1e-4f;
                heard = !model.rays().Occluded(ray);
              }
              neighbours.Set(i, j, heard);
            }
        }
        sharing.AfterStep(k, q, neighbours, keys);
      }
      // 6. Success (eqs. 24–25): the first step that meets the arrival rule.
      if (all_arrived && result.khat[static_cast<size_t>(e - 1)] < 0)
        result.khat[static_cast<size_t>(e - 1)] = k;
      if (record_is) {
        double sum = 0;
        for (auto& u : uavs) sum += is_eval.EvaluateLogOdds(u.belief.log_odds()).total();
        result.is_mean_uav.push_back(sum / M);
        mapping::FuseTeamLogOdds(belief_ptrs, team_log_odds);
        result.is_team.push_back(is_eval.EvaluateLogOdds(team_log_odds).total());
      }
    }
  }
  if (artifacts) {
    artifacts->q = q;
    artifacts->belief_probability.clear();
    for (auto& u : uavs) artifacts->belief_probability.push_back(u.belief.Probabilities());
    artifacts->team_probability.assign(static_cast<size_t>(g.num_cells()), 0.0);
    mapping::FuseTeamProbabilities(belief_ptrs, artifacts->team_probability);
  }
  return result;
}

}  // namespace drnsim::mission
