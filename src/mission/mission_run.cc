#include "drnsim/mission/mission_run.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "drnsim/core/error.h"
#include "drnsim/core/random.h"
#include "drnsim/grid/move_resolution.h"
#include "drnsim/learning/epsilon.h"
#include "drnsim/learning/policy.h"
#include "drnsim/learning/q_learning.h"
#include "drnsim/mapping/beam_footprint.h"
#include "drnsim/mapping/image_similarity.h"
#include "drnsim/mission/flight_stepper.h"
#include "drnsim/mission/task_assignment.h"
#include "drnsim/sensing/radar_noise.h"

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

// The axis heading nearest to `deg` (grid mode: headings are move directions, docs/model.md §1).
Action NearestAxisAction(double deg) {
  double d = std::fmod(std::fmod(deg, 360.0) + 360.0, 360.0);
  int k = static_cast<int>(std::lround(d / 90.0)) % 4;  // 0: +x, 1: +y, 2: −x, 3: −y
  static constexpr Action kByQuarter[4] = {Action::kRight, Action::kUp, Action::kLeft,
                                           Action::kDown};
  return kByQuarter[k];
}

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Per-UAV state of a run, allocated once before the loops.
struct UavState {
  CellId cell = grid::kNoCell;
  Action heading = Action::kRight;
  bool hovering = false;
  RandomStream explore;
  RandomStream shadowing;
  RandomStream radar_noise;
  mapping::OccupancyBelief belief;
  std::unique_ptr<sensing::SensorState> sensed;  // the sensor's memory: last scan, raw data
  mapping::BeamFootprints footprints;            // flight mode: the footprints of the true pose
};

}  // namespace

struct MissionRun::Impl {
  const MissionWorld& world;
  const MissionConfig& config;
  RunArtifacts* artifacts;
  const grid::NavigationGrid& g;
  const grid::GridModel& model;
  const int M, K, T;
  const bool multi;
  const int num_tasks;
  const bool flight_mode;
  const learning::EpsilonSchedule eps;
  std::vector<UavState> uavs;
  learning::TeamQTables q;
  bool distributed;
  learning::QSharing sharing;
  learning::NeighbourMask neighbours;
  bool ranged;
  mapping::ImageSimilarityEvaluator is_eval;
  std::vector<double> team_log_odds;
  std::vector<const mapping::OccupancyBelief*> belief_ptrs;
  // This step, per UAV: cells before the move and wanted, the action, the reward, arrival (SNR ≥ ζ
  // of the one target), the Q row updated, an outside action refused by a wall.
  std::vector<CellId> current, desired, prev;
  std::vector<int> action;
  std::vector<double> reward;
  std::vector<uint8_t> arrived;
  std::vector<learning::RowKey> keys;
  std::vector<uint8_t> blocked;
  RunResult result;
  // The targets this episode (docs/model.md §6.1) and the last measurement of each by each UAV.
  std::vector<uint8_t> found;                 // per target: 0, 1 found, 2 found during this step
  std::vector<uint8_t> decoded;               // [uav][t]
  std::vector<uint8_t> decoded_this_episode;  // [t]: some UAV decoded t in this episode
  std::vector<uint8_t> visited;               // [cell]: some UAV stood there in this run
  std::vector<double> rssi;                   // [uav][t], dBm
  std::vector<double> r_d_of;                 // [uav][t], the detection reward η r_d
  TaskAssignment assignment;                  // 0. (docs/model.md §6)
  grid::ResolvedMoves moves;
  int e = 0;  // episode, 1-based
  int k = 0;  // steps taken in this episode
  bool record_is = false;
  bool last = false;
  bool finished = false;
  // Flight mode (2.): the run's Bullet world over the MissionWorld's building; null in grid mode.
  std::unique_ptr<FlightStepper> flight;
  std::vector<CellId> flight_cells;  // the cells Fly reads and updates

  Impl(const MissionWorld& w, const MissionConfig& c, int run, RunArtifacts* a)
      : world(w),
        config(c),
        artifacts(a),
        g(w.grid()),
        model(*w.model),
        M(c.uavs),
        K(c.steps),
        T(static_cast<int>(w.model->targets().size())),
        multi(T > 1),
        num_tasks(multi ? T + 1 : 1),
        flight_mode(c.mode == Mode::kFlight),
        eps(c.Epsilon()),
        q(learning::TeamQTables::For(c.cooperation.scheme, M, num_tasks, g.num_cells())),
        distributed(learning::IsDistributed(c.cooperation.scheme)),
        neighbours(M, true),
        ranged(std::isfinite(c.cooperation.comm_range_m) || c.cooperation.los_only),
        is_eval(g),
        team_log_odds(static_cast<size_t>(g.num_cells())),
        current(static_cast<size_t>(M)),
        desired(static_cast<size_t>(M)),
        prev(static_cast<size_t>(M)),
        action(static_cast<size_t>(M)),
        reward(static_cast<size_t>(M)),
        arrived(static_cast<size_t>(M)),
        keys(static_cast<size_t>(M)),
        blocked(static_cast<size_t>(M), 0),
        found(static_cast<size_t>(T), 0),
        decoded(static_cast<size_t>(M) * T, 0),
        rssi(static_cast<size_t>(M) * T, 0.0),
        r_d_of(static_cast<size_t>(M) * T, 0.0),
        assignment(AssignmentParamsOf(c), M, T,
                   RandomStream(c.seed, {static_cast<uint64_t>(run),
                                         uint64_t(StreamPurpose::kAssignment)})) {
    // A world built for other world parameters lacks what this config reads (a flight world
    // has no radar cache, a noisy one no cached marks): a caller's bug, caught here.
    DRNSIM_DEMAND(WorldServes(world.params, config));
    DRNSIM_DEMAND(static_cast<int>(model.uav_starts().size()) >= M);
    DRNSIM_DEMAND(flight_mode || world.radar_cache != nullptr);
    DRNSIM_DEMAND(!flight_mode || world.flight_building != nullptr);
    const uint64_t run_key = static_cast<uint64_t>(run);
    uavs.reserve(static_cast<size_t>(M));
    for (int i = 0; i < M; ++i) {
      const uint64_t u = static_cast<uint64_t>(i);
      uavs.push_back(
          UavState{grid::kNoCell, Action::kRight, false,
                   RandomStream(c.seed, {run_key, u, uint64_t(StreamPurpose::kExploration)}),
                   RandomStream(c.seed, {run_key, u, uint64_t(StreamPurpose::kShadowing)}),
                   RandomStream(c.seed, {run_key, u, uint64_t(StreamPurpose::kRadarNoise)}),
                   mapping::OccupancyBelief(g, world.scan_geometry, world.mapping),
                   world.sensor->NewState(), mapping::BeamFootprints{}});
    }
    if (distributed) {
      sharing = learning::QSharing(c.cooperation, M, num_tasks, g.num_cells());
      sharing.EnableWriteTracking();  // every Q write below calls NoteWritten
    }
    for (auto& u : uavs) belief_ptrs.push_back(&u.belief);
    moves.cells.reserve(static_cast<size_t>(M));
    moves.outcomes.reserve(static_cast<size_t>(M));
    result.run = run;
    result.khat.assign(static_cast<size_t>(c.episodes), -1);
    result.num_targets = T;
    result.target_decoded_episodes.assign(static_cast<size_t>(T), 0);
    decoded_this_episode.assign(static_cast<size_t>(T), 0);
    visited.assign(static_cast<size_t>(g.num_cells()), 0);
    if (multi) result.found_step.assign(static_cast<size_t>(c.episodes) * T, -1);
    // The IS series grow by one value per step of a recorded episode: room for all of them now,
    // so that the step loop never allocates (docs/architecture.md, "Model vs state").
    size_t is_records = 0;
    for (int ep = 1; ep <= c.episodes; ++ep) is_records += RecordIs(c, ep) ? 1 : 0;
    result.is_episodes.reserve(is_records);
    result.is_mean_uav.reserve(is_records * static_cast<size_t>(K));
    result.is_team.reserve(is_records * static_cast<size_t>(K));
    if (flight_mode) {
      flight = std::make_unique<FlightStepper>(model, *world.flight_building, M,
                                               c.flight_trajectory_every);
      flight_cells.resize(static_cast<size_t>(M));
    }
    if (artifacts) {
      artifacts->collisions.clear();
      artifacts->flight_samples.clear();
      artifacts->flight_step_end_s.clear();
    }
  }

  // ---- Sensing: radio SNR, radar scans, mapping update (docs/model.md §3–4) -----------------
  // Kept apart from the rest of the step so that the sensing model can be swapped as a whole.

  // The link from UAV i to target t: cached per (cell, target) in grid mode, traced from the
  // true position in flight mode.
  sensing::LinkGeometry Link(int i, int t) const {
    const auto& u = uavs[static_cast<size_t>(i)];
    if (!flight_mode) return world.los->at(t, u.cell);
    return world.links->Trace(flight->Position(i),
                              model.targets()[static_cast<size_t>(t)].position_m);
  }

  // Measures every unfound target from every UAV (shadowing drawn per measurement, in target
  // order); marks targets found (SNR ≥ ζ by any UAV) at step k.
  void MeasureTargets() {
    const auto& radio_params = model.spec().radio;
    for (int i = 0; i < M; ++i) {
      auto& u = uavs[static_cast<size_t>(i)];
      for (int t = 0; t < T; ++t) {
        const size_t it = static_cast<size_t>(i) * T + t;
        decoded[it] = 0;
        r_d_of[it] = 0;
        if (multi && found[static_cast<size_t>(t)]) continue;
        const auto meas =
            sensing::Measure(radio_params, model.targets()[static_cast<size_t>(t)].power_dbm,
                             Link(i, t), u.shadowing);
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
  }

  // The radar scan and the belief update of UAV i (grid mode: cached; flight mode: at the true
  // pose, with the same functions); returns the mapping rewards.
  mapping::ScanUpdate ScanAndMap(int i) {
    auto& u = uavs[static_cast<size_t>(i)];
    RandomStream* noise = config.radar_noise ? &u.radar_noise : nullptr;
    if (flight_mode) {
      const Eigen::Vector3d p = flight->Position(i);
      const double yaw_rad = flight->Yaw(i);
      world.sensor->Measure(sensing::SensorPose::Free(p, yaw_rad * kDegPerRad), noise, *u.sensed);
      const mapping::UavPose pose{p.head<2>(), yaw_rad};
      const CellId at =
          mapping::ComputeBeamFootprints(g, pose, world.scan_geometry, world.mapping, u.footprints);
      if (at == grid::kNoCell) return {};
      return u.belief.Update(u.footprints, at, u.sensed->scan);
    }
    const int heading_index = sensing::AxisHeadingOfAction(u.heading);
    if (noise != nullptr) {
      world.sensor->Measure(sensing::SensorPose::Lattice(g, u.cell, heading_index), noise,
                            *u.sensed);
      return u.belief.Update(*world.footprints, u.cell, u.heading, u.sensed->scan);
    }
    // Noiseless: the scan and its map update are fixed per (cell, heading), both cached.
    u.sensed->scan.range_m = world.NoiselessScan(u.cell, heading_index).range_m;
    return u.belief.ApplyMarks(world.NoiselessMarks(u.cell, heading_index));
  }

  // ---- The step's parts, in the order of mission_run.h ---------------------------------------

  void BeginEpisode() {
    DRNSIM_DEMAND(!finished && e < config.episodes);
    ++e;
    k = 0;
    last = e == config.episodes;
    record_is = RecordIs(config, e);
    if (record_is) result.is_episodes.push_back(e);
    // Resets (docs/model.md §5): positions and beliefs per episode; Q-tables are kept.
    for (int i = 0; i < M; ++i) {
      auto& u = uavs[static_cast<size_t>(i)];
      const auto& start = model.uav_starts()[static_cast<size_t>(i)];
      u.cell = start.cell;
      u.heading = NearestAxisAction(start.heading_deg);
      u.hovering = false;
      u.belief.Reset();
    }
    if (flight_mode) flight->BeginEpisode();
    std::fill(decoded_this_episode.begin(), decoded_this_episode.end(), 0);
    for (const auto& u : uavs) NoteVisited(u.cell);
    if (multi) {
      std::fill(found.begin(), found.end(), 0);
      assignment.BeginEpisode();
      MeasureTargets();  // what the UAVs hear at their starts, for the first instant
    }
    if (artifacts && last) {
      artifacts->trajectories.assign(static_cast<size_t>(M), {});
      artifacts->rewards.assign(static_cast<size_t>(M), {});
      artifacts->tasks.assign(static_cast<size_t>(M), {});
      artifacts->scans.assign(static_cast<size_t>(M), {});
      for (int i = 0; i < M; ++i)
        artifacts->trajectories[static_cast<size_t>(i)].push_back(
            uavs[static_cast<size_t>(i)].cell);
      if (flight_mode) flight->RecordSamples(*artifacts);
    }
  }

  // 0. Several targets: the assignment instants of docs/model.md §6.
  void AssignTasks() {
    const TaskAssignment::Outcome o = assignment.AssignAt(k, {decoded, rssi, found});
    result.assign_instants += o.instant;
    result.shared_instants += o.shared;
  }

  void ResetStepState(int i) {
    const size_t si = static_cast<size_t>(i);
    current[si] = uavs[si].cell;
    prev[si] = uavs[si].cell;
    action[si] = learning::kNoAction;
    desired[si] = uavs[si].cell;
    blocked[si] = 0;
  }

  // 1. Actions, own learners: ε-greedy; a blocked move costs −1 for (s, a) with s' = s, then
  //    the UAV selects again among the open moves in the same step (docs/model.md §5).
  void LearnedActions() {
    const double epsilon = learning::Epsilon(eps, e, k);
    for (int i = 0; i < M; ++i) {
      auto& u = uavs[static_cast<size_t>(i)];
      const size_t si = static_cast<size_t>(i);
      ResetStepState(i);
      if (u.hovering) continue;
      learning::QTable& table = q.table(i);
      const int target = assignment.task(i);
      int a = learning::EpsilonGreedyAction(table, target, u.cell, learning::kAllActions, epsilon,
                                            u.explore);
      if (world.traversability->IsBlocked(u.cell, static_cast<Action>(a))) {
        ++result.obstacle_hits;
        learning::QLearningUpdate(table, config.q, target, u.cell, a,
                                  config.reward.obstacle_penalty, u.cell);
        if (distributed) sharing.NoteWritten({target, u.cell});
        learning::ActionMask open = 0;
        for (int b = 0; b < grid::kNumActions; ++b)
          if (!world.traversability->IsBlocked(u.cell, static_cast<Action>(b)))
            open |= learning::ActionBit(b);
        a = learning::EpsilonGreedyAction(table, target, u.cell, open, epsilon, u.explore);
      }
      action[si] = a;
      if (a != learning::kNoAction) desired[si] = g.Neighbour(u.cell, static_cast<Action>(a));
    }
  }

  // 1'. Actions from outside; a blocked move leaves the UAV where it is (its reward is the
  //     obstacle penalty, set after sensing).
  void OutsideActions(std::span<const int> actions) {
    if (static_cast<int>(actions.size()) != M)
      ThrowInputError("actions", 0, "", fmt::format("{} actions", actions.size()),
                      fmt::format("one action per UAV ({})", M));
    for (int i = 0; i < M; ++i)
      if (actions[static_cast<size_t>(i)] < 0 ||
          actions[static_cast<size_t>(i)] >= grid::kNumActions)
        ThrowInputError("actions", 0, fmt::format("uav{}", i),
                        fmt::format("{}", actions[static_cast<size_t>(i)]),
                        "an action in 0..3 (0 right, 1 left, 2 up, 3 down)");
    for (int i = 0; i < M; ++i) {
      auto& u = uavs[static_cast<size_t>(i)];
      const size_t si = static_cast<size_t>(i);
      ResetStepState(i);
      if (u.hovering) continue;
      const int a = actions[si];
      if (world.traversability->IsBlocked(u.cell, static_cast<Action>(a))) {
        ++result.obstacle_hits;
        blocked[si] = 1;
        continue;
      }
      action[si] = a;
      desired[si] = g.Neighbour(u.cell, static_cast<Action>(a));
    }
  }

  // 2. Simultaneous moves; a move into a cell another UAV holds is refused without a penalty
  //    (docs/model.md §5.5, grid/move_resolution.h); with `held_cell: reselect` and the UAVs'
  //    own learners the refused UAV then selects again among its open moves. Flight mode then
  //    flies the UAVs there.
  void Move(bool own_learners) {
    grid::ResolveMoves(current, desired, moves);
    if (own_learners && config.held_cell == HeldCell::kReselect) ReselectRefused();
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
    if (!flight_mode) return;
    for (int i = 0; i < M; ++i)
      flight_cells[static_cast<size_t>(i)] = uavs[static_cast<size_t>(i)].cell;
    flight->Fly(flight_cells, {&result, artifacts, last, e, k});
    for (int i = 0; i < M; ++i)
      uavs[static_cast<size_t>(i)].cell = flight_cells[static_cast<size_t>(i)];
  }

  // Whether `cell` is held by a UAV other than i at the start of the step, or is where another
  // UAV ends it as the moves stand (granted cells; a refused UAV ends on its held cell).
  bool TakenByOther(int i, CellId cell) const {
    for (int j = 0; j < M; ++j)
      if (j != i &&
          (current[static_cast<size_t>(j)] == cell || moves.cells[static_cast<size_t>(j)] == cell))
        return true;
    return false;
  }

  // `held_cell: reselect` (docs/model.md §5.5): each refused UAV, in index order, selects again
  // by its policy (ε-greedy on its Q row, the same ε, its own exploration stream, as after a
  // blocked move, §5.4, but without the −1) among its open moves: not blocked by geometry and
  // not into a cell taken by another UAV (TakenByOther); the new move is granted at once. With
  // no open move it stays (still refused). One pass is the fixed point, so no iteration is
  // needed (the bound is this one pass over the M UAVs): a re-selected move enters a cell that
  // nobody holds and nobody was granted, so it refuses no granted move and is not refused by a
  // second ResolveMoves; cells only become taken during the pass, never free (held cells stay
  // held, rule 1), so a UAV that found no open move would find none later either.
  void ReselectRefused() {
    const double epsilon = learning::Epsilon(eps, e, k);
    for (int i = 0; i < M; ++i) {
      const size_t si = static_cast<size_t>(i);
      if (!moves.refused(si)) continue;
      auto& u = uavs[si];
      learning::ActionMask open = 0;
      for (int b = 0; b < grid::kNumActions; ++b) {
        const auto move = static_cast<Action>(b);
        if (world.traversability->IsBlocked(u.cell, move)) continue;
        if (TakenByOther(i, g.Neighbour(u.cell, move))) continue;
        open |= learning::ActionBit(b);
      }
      const int a = learning::EpsilonGreedyAction(q.table(i), assignment.task(i), u.cell, open,
                                                  epsilon, u.explore);
      if (a == learning::kNoAction) continue;  // no open move: it stays, refused
      action[si] = a;
      desired[si] = g.Neighbour(u.cell, static_cast<Action>(a));
      moves.cells[si] = desired[si];
      moves.outcomes[si] = grid::MoveOutcome::kMoved;
    }
    // The claim above, checked: distinct end cells, no swaps (move_resolution.cc's rule 3).
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < i; ++j) {
        const size_t si = static_cast<size_t>(i), sj = static_cast<size_t>(j);
        DRNSIM_DEMAND(moves.cells[si] != moves.cells[sj]);
        DRNSIM_DEMAND(!(moves.cells[si] == current[sj] && moves.cells[sj] == current[si]));
      }
  }

  // 3. Sensing and rewards (eqs. 9–13): the RSSI of every unfound target, then per UAV its radar
  //    scan and belief update and its reward for the task it worked for.
  void SenseAndReward(bool outside_actions) {
    std::fill(arrived.begin(), arrived.end(), 0);
    MeasureTargets();
    for (int i = 0; i < M; ++i) {
      const size_t si = static_cast<size_t>(i);
      const mapping::ScanUpdate su = ScanAndMap(i);
      reward[si] = learning::CombineReward(config.reward, DetectionReward(i), su.coverage_reward,
                                           su.mapping_reward);
      if (outside_actions && blocked[si]) reward[si] = config.reward.obstacle_penalty;
    }
    if (artifacts && last) RecordStep();
  }

  // η r_d of UAV i's task; an unassigned UAV only maps (docs/model.md §6).
  double DetectionReward(int i) const {
    const int target = assignment.task(i);
    return multi && target == assignment.unassigned()
               ? 0.0
               : r_d_of[static_cast<size_t>(i) * static_cast<size_t>(T) +
                        static_cast<size_t>(target)];
  }

  // The last episode's record of this step, per UAV.
  void RecordStep() {
    for (int i = 0; i < M; ++i) {
      const size_t si = static_cast<size_t>(i);
      const auto& u = uavs[si];
      artifacts->trajectories[si].push_back(u.cell);
      artifacts->rewards[si].push_back(reward[si]);
      artifacts->tasks[si].push_back(assignment.task(i));
      artifacts->scans[si].push_back({u.cell, u.heading, u.sensed->scan.range_m});
    }
  }

  // 4. Learning, own learners: Q updates in UAV index order (eq. 8; eq. 14 for CC's shared
  //    table), then cooperation among the neighbours in range (Fig. 2, eqs. 15–17).
  void Learn() {
    for (int i = 0; i < M; ++i) {
      const auto& u = uavs[static_cast<size_t>(i)];
      const size_t si = static_cast<size_t>(i);
      const int target = assignment.task(i);
      keys[si] = learning::RowKey{target, prev[si]};  // the row this step updates
      if (u.hovering || action[si] == learning::kNoAction) continue;
      // Terminal: one target, a UAV that starts hovering (§5.7); several, a UAV whose assigned
      // target was found in this step: that task's episode ended (§6.1, found_target_update).
      const bool terminal = multi ? config.found_target_update == FoundTargetUpdate::kTerminal &&
                                        target != assignment.unassigned() &&
                                        found[static_cast<size_t>(target)] == 2
                                  : config.arrival == Arrival::kHover && arrived[si] != 0;
      if (terminal)
        learning::QLearningTerminalUpdate(q.table(i), config.q, target, prev[si], action[si],
                                          reward[si]);
      else
        learning::QLearningUpdate(q.table(i), config.q, target, prev[si], action[si], reward[si],
                                  u.cell);
      if (distributed) sharing.NoteWritten({target, prev[si]});
    }
    if (distributed) Cooperate();
  }

  void Cooperate() {
    if (ranged) {
      for (int i = 0; i < M; ++i)
        for (int j = 0; j < M; ++j) {
          if (i == j) continue;
          const Eigen::Vector3d a = PositionOf(i);
          const Eigen::Vector3d b = PositionOf(j);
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

  // 5. Success (eqs. 24–25) — one target: the arrival rule (a hovering UAV stays); several: every
  //    target found, after which the assignment releases the UAVs of found targets — and IS (eqs.
  //    27–28) when recorded.
  void SuccessAndIs() {
    NoteCoverage();
    bool all_arrived = true;
    if (multi) {
      double team_r_d = 0;
      for (int i = 0; i < M; ++i) team_r_d += DetectionReward(i);
      for (int t = 0; t < T; ++t) {
        if (found[static_cast<size_t>(t)] == 2) found[static_cast<size_t>(t)] = 1;
        all_arrived = all_arrived && found[static_cast<size_t>(t)];
      }
      assignment.AfterStep(team_r_d / M, found);  // eq. 21: the mean r_d over UAVs
    } else {
      for (int i = 0; i < M; ++i) {
        auto& u = uavs[static_cast<size_t>(i)];
        const bool at_target = arrived[static_cast<size_t>(i)] != 0;
        if (config.arrival == Arrival::kHover) {
          if (at_target) u.hovering = true;
          all_arrived = all_arrived && u.hovering;
        } else {
          all_arrived = all_arrived && at_target;
        }
      }
    }
    result.uav_steps += M;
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

  // What a failed run is explained by (RunResult::target_decoded_episodes, cells_visited).
  void NoteVisited(grid::CellId c) {
    auto& v = visited[static_cast<size_t>(c)];
    result.cells_visited += v == 0;
    v = 1;
  }
  void NoteCoverage() {
    for (const auto& u : uavs) NoteVisited(u.cell);
    for (int t = 0; t < T; ++t) {
      bool heard = multi && found[static_cast<size_t>(t)] != 0;
      for (int i = 0; i < M && !heard; ++i) heard = decoded[static_cast<size_t>(i) * T + t] != 0;
      auto& d = decoded_this_episode[static_cast<size_t>(t)];
      if (heard && !d) ++result.target_decoded_episodes[static_cast<size_t>(t)];
      d = d || heard;
    }
  }

  Eigen::Vector3d PositionOf(int i) const {
    return flight_mode ? flight->Position(i) : g.Centre_m(uavs[static_cast<size_t>(i)].cell);
  }

  void Finish() {
    DRNSIM_DEMAND(!finished);
    finished = true;
    assignment.Finish();
    if (artifacts) {
      artifacts->q = q;
      artifacts->belief_probability.clear();
      for (auto& u : uavs) artifacts->belief_probability.push_back(u.belief.Probabilities());
      artifacts->team_probability.assign(static_cast<size_t>(g.num_cells()), 0.0);
      mapping::FuseTeamProbabilities(belief_ptrs, artifacts->team_probability);
    }
  }

  const UavState& Uav(int i) const {
    if (i < 0 || i >= M)
      ThrowInputError("", 0, "uav", fmt::format("{}", i),
                      fmt::format("a UAV index in 0..{}", M - 1));
    return uavs[static_cast<size_t>(i)];
  }
  size_t UavTarget(int i, int t) const {
    Uav(i);
    if (t < 0 || t >= T)
      ThrowInputError("", 0, "target", fmt::format("{}", t),
                      fmt::format("a target index in 0..{}", T - 1));
    return static_cast<size_t>(i) * T + static_cast<size_t>(t);
  }
};

MissionRun::MissionRun(const MissionWorld& world, const MissionConfig& config, int run,
                       RunArtifacts* artifacts)
    : impl_(std::make_unique<Impl>(world, config, run, artifacts)) {}
MissionRun::~MissionRun() = default;

void MissionRun::BeginEpisode() { impl_->BeginEpisode(); }

// The numbered list of mission_run.h.
void MissionRun::Step() {
  Impl& m = *impl_;
  DRNSIM_DEMAND(m.e > 0 && m.k < m.K && !m.finished);
  ++m.k;
  m.AssignTasks();                              // 0.
  m.LearnedActions();                           // 1.
  m.Move(/*own_learners=*/true);                // 2.
  m.SenseAndReward(/*outside_actions=*/false);  // 3.
  m.Learn();                                    // 4.
  m.SuccessAndIs();                             // 5.
}

void MissionRun::Step(std::span<const int> actions) {
  Impl& m = *impl_;
  if (m.e == 0 || m.finished)
    ThrowInputError("", 0, "step", "a step outside an episode", "reset() before step()");
  if (m.k >= m.K)
    ThrowInputError("", 0, "step", fmt::format("a step after the episode's {} steps", m.K),
                    "reset() to start the next episode");
  m.OutsideActions(actions);  // validates before anything changes
  ++m.k;
  m.AssignTasks();                             // 0.
  m.Move(/*own_learners=*/false);              // 2. (no re-selection: the actions are given)
  m.SenseAndReward(/*outside_actions=*/true);  // 3. (no learning: 4. is the outside learner's)
  m.SuccessAndIs();                            // 5.
}

void MissionRun::Finish() { impl_->Finish(); }

int MissionRun::num_uavs() const { return impl_->M; }
int MissionRun::num_targets() const { return impl_->T; }
int MissionRun::episode() const { return impl_->e; }
int MissionRun::step() const { return impl_->k; }
bool MissionRun::episode_done() const { return impl_->k >= impl_->K; }
int MissionRun::khat() const {
  return impl_->e > 0 ? impl_->result.khat[static_cast<size_t>(impl_->e - 1)] : -1;
}
const RunResult& MissionRun::result() const { return impl_->result; }
learning::TeamQTables& MissionRun::q_tables() { return impl_->q; }
RunResult MissionRun::TakeResult() { return std::move(impl_->result); }

grid::CellId MissionRun::cell(int uav) const { return impl_->Uav(uav).cell; }
Eigen::Vector3d MissionRun::position_m(int uav) const {
  impl_->Uav(uav);
  return impl_->PositionOf(uav);
}
double MissionRun::yaw_deg(int uav) const {
  const auto& u = impl_->Uav(uav);
  if (impl_->flight_mode) return impl_->flight->Yaw(uav) * kDegPerRad;
  return sensing::AxisHeadingDeg(sensing::AxisHeadingOfAction(u.heading));
}
std::span<const double> MissionRun::range_angle_j(int uav) const {
  const auto& u = impl_->Uav(uav);
  const Impl& m = *impl_;
  if (!m.flight_mode && !m.config.radar_noise)  // noiseless grid mode reads the cache
    return m.world.radar_cache->Noiseless(u.cell, sensing::AxisHeadingOfAction(u.heading));
  return u.sensed->raw();
}
const sensing::ScanVector& MissionRun::scan(int uav) const { return impl_->Uav(uav).sensed->scan; }
const mapping::OccupancyBelief& MissionRun::belief(int uav) const { return impl_->Uav(uav).belief; }
double MissionRun::reward(int uav) const {
  impl_->Uav(uav);
  return impl_->reward[static_cast<size_t>(uav)];
}
bool MissionRun::hovering(int uav) const { return impl_->Uav(uav).hovering; }
int MissionRun::task(int uav) const {
  impl_->Uav(uav);
  return impl_->assignment.task(uav);
}
double MissionRun::rssi_dbm(int uav, int target) const {
  return impl_->rssi[impl_->UavTarget(uav, target)];
}
bool MissionRun::decoded(int uav, int target) const {
  return impl_->decoded[impl_->UavTarget(uav, target)] != 0;
}
bool MissionRun::found(int target) const {
  impl_->UavTarget(0, target);
  return impl_->found[static_cast<size_t>(target)] != 0;
}

}  // namespace drnsim::mission
