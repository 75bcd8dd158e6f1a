#include "drnsim/mission/mission.h"

#include <cmath>

#include "drnsim/core/error.h"
#include "drnsim/core/random.h"
#include "drnsim/grid/move_resolution.h"
#include "drnsim/learning/assignment.h"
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
                     RunArtifacts* artifacts, const std::function<void()>& on_episode) {
  const auto& g = world.grid();
  const auto& model = *world.model;
  const int M = config.uavs;
  const int K = config.steps;
  // One target: one task, always assigned (spec §5). Several targets (spec §6): Q-tables are
  // indexed by the assigned target, plus one task for the unassigned UAVs that only map.
  const int T = static_cast<int>(model.targets().size());
  const bool multi = T > 1;
  const int num_tasks = multi ? T + 1 : 1;
  const int unassigned = multi ? T : 0;
  const int num_states = g.num_cells();
  const auto& radio_params = model.spec().radio;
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

  learning::TeamQTables q =
      learning::TeamQTables::For(config.cooperation.scheme, M, num_tasks, num_states);
  const bool distributed = learning::IsDistributed(config.cooperation.scheme);
  learning::QSharing sharing;
  if (distributed) sharing = learning::QSharing(config.cooperation, M, num_tasks, num_states);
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
  RunResult result;
  // Task assignment state (spec §6).
  std::vector<int> task(static_cast<size_t>(M), 0);             // this step's task per UAV
  std::vector<uint8_t> found(static_cast<size_t>(T), 0);        // per target, this episode
  std::vector<uint8_t> decoded(static_cast<size_t>(M) * T, 0);  // last measurement, [uav][t]
  std::vector<double> rssi(static_cast<size_t>(M) * T, 0.0);
  std::vector<double> r_d_of(static_cast<size_t>(M) * T, 0.0);
  std::vector<int> available;
  available.reserve(static_cast<size_t>(T));
  learning::TaskBandits bandits;
  if (multi && config.assignment == Assignment::kMab)
    bandits = learning::TaskBandits(M, T, config.mab);
  RandomStream assign_rng(config.seed, {run_key, uint64_t(StreamPurpose::kAssignment)});
  int arm = -1;                    // the arm in play (MAB)
  std::vector<int> arm_available;  // the available set the arm belongs to
  double arm_reward_sum = 0;
  int arm_reward_steps = 0;
  auto close_arm = [&] {
    if (arm >= 0 && arm_reward_steps > 0)
      bandits.Update(arm_available, arm, arm_reward_sum / arm_reward_steps);  // eq. 21
    arm = -1;
    arm_reward_sum = 0;
    arm_reward_steps = 0;
  };
  // Measures every unfound target from every UAV (shadowing drawn per measurement, in target
  // order); marks targets found (SNR ≥ ζ by any UAV) at step k.
  auto measure_all = [&](int e, int k) {
    for (int i = 0; i < M; ++i) {
      auto& u = uavs[static_cast<size_t>(i)];
      for (int t = 0; t < T; ++t) {
        const size_t it = static_cast<size_t>(i) * T + t;
        decoded[it] = 0;
        r_d_of[it] = 0;
        if (multi && found[static_cast<size_t>(t)]) continue;
        const auto meas =
            sensing::Measure(radio_params, model.targets()[static_cast<size_t>(t)].power_dbm,
                             world.los->at(t, u.cell), u.shadowing);
        decoded[it] = meas.decoded;
        rssi[it] = meas.rss_dbm;
        r_d_of[it] = sensing::DetectionReward(meas, world.radio[static_cast<size_t>(t)],
                                              config.detection_reward);
        const bool at = meas.snr_db >= world.radio[static_cast<size_t>(t)].zeta_db;
        arrived[static_cast<size_t>(i)] = (T == 1) ? at : arrived[static_cast<size_t>(i)];
        if (multi && at && k > 0 && !found[static_cast<size_t>(t)]) {
          found[static_cast<size_t>(t)] = 2;  // found during this step (settled below)
          result.found_step[static_cast<size_t>(e - 1) * T + t] = k;
        }
      }
    }
  };
  // An assignment instant (spec §6): random, max-RSSI (eq. 23) or the UCB bandit (eqs. 18–22).
  auto assign = [&](bool new_play) {
    available.clear();
    for (int t = 0; t < T; ++t) {
      if (found[static_cast<size_t>(t)]) continue;
      for (int i = 0; i < M; ++i)
        if (decoded[static_cast<size_t>(i) * T + t]) {
          available.push_back(t);
          break;
        }
    }
    if (config.assignment == Assignment::kMab) {
      if (new_play) close_arm();
      if (available.empty()) {
        for (auto& x : task) x = unassigned;
        return;
      }
      arm = bandits.Select(available, assign_rng);
      arm_available = available;
      const auto& a = bandits.Arms(available)[static_cast<size_t>(arm)];
      for (int i = 0; i < M; ++i) {
        int t = a.target_of_uav[static_cast<size_t>(i)];
        task[static_cast<size_t>(i)] = t < 0 ? unassigned : t;
      }
      return;
    }
    for (int i = 0; i < M; ++i) {
      std::span<const uint8_t> dec(decoded.data() + static_cast<size_t>(i) * T,
                                   static_cast<size_t>(T));
      std::span<const double> rs(rssi.data() + static_cast<size_t>(i) * T, static_cast<size_t>(T));
      int t = config.assignment == Assignment::kRandom
                  ? learning::AssignRandomTarget(dec, found, assign_rng)
                  : learning::AssignMaxRssiTarget(rs, dec, found);
      task[static_cast<size_t>(i)] = t < 0 ? unassigned : t;
    }
  };
  grid::ResolvedMoves moves;
  moves.cells.reserve(static_cast<size_t>(M));
  moves.outcomes.reserve(static_cast<size_t>(M));

  result.run = run;
  result.khat.assign(static_cast<size_t>(config.episodes), -1);
  result.num_targets = T;
  if (multi) result.found_step.assign(static_cast<size_t>(config.episodes) * T, -1);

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
    if (multi) {
      std::fill(found.begin(), found.end(), 0);
      if (config.assignment == Assignment::kMab) {
        close_arm();
        if (!config.mab.persist) bandits.Reset();
      }
      measure_all(e, 0);  // what the UAVs hear at their starts, for the first instant
      std::fill(task.begin(), task.end(), unassigned);
    }
    if (artifacts && last) {
      artifacts->trajectories.assign(static_cast<size_t>(M), {});
      artifacts->rewards.assign(static_cast<size_t>(M), {});
      artifacts->tasks.assign(static_cast<size_t>(M), {});
      artifacts->scans.assign(static_cast<size_t>(M), {});
      for (int i = 0; i < M; ++i)
        artifacts->trajectories[static_cast<size_t>(i)].push_back(
            uavs[static_cast<size_t>(i)].cell);
    }

    for (int k = 1; k <= K; ++k) {
      const double epsilon = learning::Epsilon(eps, e, k);
      if (multi) {
        const bool instant = k <= config.AssignUntil() && (k - 1) % config.assign_every == 0;
        const bool per_step = config.assignment == Assignment::kMab &&
                              config.mab.schedule == learning::MabSchedule::kPerStep;
        if (instant) {
          ++result.assign_instants;
          assign(true);
          bool shared = false;
          for (int i = 0; i < M; ++i)
            for (int j = 0; j < i; ++j)
              shared = shared || (task[static_cast<size_t>(i)] != unassigned &&
                                  task[static_cast<size_t>(i)] == task[static_cast<size_t>(j)]);
          result.shared_instants += shared;
        } else if (per_step) {
          // Literal schedule (spec §6 option): for τ steps after an instant the team plays
          // one arm per step; then the arm eq. 20 picks holds until the next instant.
          int since = (k - 1) % config.assign_every;
          if (k <= config.AssignUntil() + config.assign_every && since <= config.mab.training_steps)
            assign(true);
        }
      }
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
        const int target = task[si];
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
      std::fill(arrived.begin(), arrived.end(), 0);
      measure_all(e, k);
      double team_r_d = 0;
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
        const int target = task[si];
        // η r_d of the assigned target; an unassigned UAV only maps (spec §6).
        const double r_d =
            multi && target == unassigned ? 0.0 : r_d_of[si * static_cast<size_t>(T) + target];
        team_r_d += r_d;
        const bool at_target = arrived[si] != 0;
        reward[si] =
            learning::CombineReward(config.reward, r_d, su.coverage_reward, su.mapping_reward);
        if (!u.hovering && action[si] != learning::kNoAction) {
          const bool terminal = !multi && config.arrival == Arrival::kHover && at_target;
          if (terminal)
            learning::QLearningTerminalUpdate(q.table(i), config.q, target, prev[si], action[si],
                                              reward[si]);
          else
            learning::QLearningUpdate(q.table(i), config.q, target, prev[si], action[si],
                                      reward[si], u.cell);
        }
        if (multi) {
          // success with several targets: every target found (eq. 25), checked below
        } else if (config.arrival == Arrival::kHover) {
          if (at_target) u.hovering = true;
          all_arrived = all_arrived && u.hovering;
        } else {
          all_arrived = all_arrived && at_target;
        }
        keys[si] = learning::RowKey{target, prev[si]};  // the row this step updated
        ++result.uav_steps;
        if (artifacts && last) {
          artifacts->trajectories[si].push_back(u.cell);
          artifacts->rewards[si].push_back(reward[si]);
          artifacts->tasks[si].push_back(target);
          artifacts->scans[si].push_back({u.cell, u.heading, u.scan.range_m});
        }
      }
      if (multi) {
        arm_reward_sum += team_r_d / M;  // eq. 21: the mean r_d over UAVs
        ++arm_reward_steps;
        all_arrived = true;
        for (int t = 0; t < T; ++t) {
          if (found[static_cast<size_t>(t)] == 2) found[static_cast<size_t>(t)] = 1;
          all_arrived = all_arrived && found[static_cast<size_t>(t)];
        }
        // A UAV whose target is found is unassigned until the next instant.
        for (int i = 0; i < M; ++i)
          if (task[static_cast<size_t>(i)] != unassigned &&
              found[static_cast<size_t>(task[static_cast<size_t>(i)])])
            task[static_cast<size_t>(i)] = unassigned;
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
    if (on_episode) on_episode();
  }
  if (multi && config.assignment == Assignment::kMab) close_arm();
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
