#include "drnsim/mission/mission_config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "drnsim/core/version.h"
#include "drnsim/core/yaml_reader.h"

namespace drnsim::mission {
namespace {

// How an override names itself in messages: "--set radar.range_m=abc".
std::string OverrideLabel(const std::string& text) { return "--set " + text; }

// Applies "a.b.c=value" to the YAML tree, creating mappings on the way. Returns the key.
std::string ApplyOverride(YAML::Node& root, const std::string& text) {
  size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    ThrowInputError("--set", 0, "", fmt::format("'{}'", text), "key=value (e.g. xi=0.3)");
  std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  if (parts.empty() || key.back() == '.' ||
      std::find(parts.begin(), parts.end(), "") != parts.end())
    ThrowInputError(OverrideLabel(text), 0, "", fmt::format("the key '{}'", key),
                    "a dotted key of non-empty names (e.g. radar.range_m)");
  YAML::Node value_node;
  bool is_yaml = true;
  try {
    value_node = YAML::Load(value);
  } catch (const YAML::Exception&) {
    value_node = YAML::Node(value);
    is_yaml = false;
  }
  // A value that is YAML gets the checks of a file (duplicate keys, UTF-8, size).
  if (is_yaml) value_node = ParseYaml(value, OverrideLabel(text));
  // "xi=", "xi=#x" or "xi=~" read as YAML null, which every reader takes for "key absent":
  // the default would be used without a word.
  if (value_node.IsNull())
    ThrowInputError(OverrideLabel(text), 0, key,
                    value.empty() ? std::string("an empty value")
                                  : fmt::format("'{}', which reads as YAML null", value),
                    "a value (leave the --set out to keep the default)");
  // yaml-cpp nodes are handles: walk down by reassigning copies of the children.
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node child = chain.back()[parts[i]];
    if (!child.IsDefined() || child.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child = chain.back()[parts[i]];
    }
    if (!child.IsMap())
      ThrowInputError(OverrideLabel(text), 0, key,
                      fmt::format("a path through '{}', which is not a mapping", parts[i]),
                      "a dotted path through mappings");
    chain.push_back(child);
  }
  chain.back()[parts.back()] = value_node;
  return key;
}

// Sizes that the run allocates from: caps far above any real mission, below what would
// exhaust memory (docs/config.md, "Limits").
constexpr int kMaxMcRuns = 1'000'000;
constexpr int kMaxEpisodes = 10'000'000;
constexpr int kMaxSteps = 1'000'000;
constexpr int kMaxUavs = 64;
// Every run keeps k̂ per episode, and the IS of each recorded episode per step, until the
// result files are written; the recorded episode keeps every UAV's scan per step.
constexpr int64_t kMaxRunEpisodes = 100'000'000;      // mc_runs × episodes
constexpr int64_t kMaxRecordedIsSteps = 100'000'000;  // mc_runs × recorded episodes × steps
constexpr int64_t kMaxEpisodeUavSteps = 1'000'000;    // uavs × steps

}  // namespace

const char* ToString(Mode m) { return params::NameOf(kModeNames, m); }
const char* ToString(Arrival a) { return params::NameOf(kArrivalNames, a); }
const char* ToString(HeldCell h) { return params::NameOf(kHeldCellNames, h); }
const char* ToString(FoundTargetUpdate u) { return params::NameOf(kFoundTargetUpdateNames, u); }
const char* ToString(Assignment a) { return params::NameOf(kAssignmentNames, a); }
const char* ToString(IsEpisodes e) { return params::NameOf(kIsEpisodesNames, e); }

std::vector<params::Field> Fields(MissionConfig& c) {
  using params::Bool, params::Double, params::Enum, params::Int;
  auto& mp = c.mapping;
  // The order is config.yaml's; a value's check may rely on the keys before it only through
  // the checks after reading (ReadMissionConfig). The learning and mapping keys come from
  // those modules' lists.
  std::vector<params::Field> out = {
      params::String("scene", c.scene)
          .Doc("the scene to run when the command line names none: a file (relative to this "
               "config's folder) or a built-in name (looked up in `$DRNSIM_DATA_DIR`, the "
               "install prefix, the source tree: docs/scene-format.md, \"Built-in scenes\")"),
      Int("mc_runs", c.mc_runs)
          .In(1, kMaxMcRuns)
          .Doc("N_MC, independent Monte Carlo runs ([§7](model.md#s7))"),
      Int("episodes", c.episodes).In(1, kMaxEpisodes).Doc("N_ep (Table II)"),
      Int("steps", c.steps).In(1, kMaxSteps).Doc("K, steps per episode (Table II)"),
      Int("uavs", c.uavs).In(1, kMaxUavs).Doc("M: the first M UAV starts of the scene"),
      params::Uint("seed", c.seed)
          .In(0, 9.007199254740992e15)  // 2^53: every integer up to it is a double
          .Expect("a non-negative integer")
          .Allowed("integer in [0, 2^53]")
          .Doc("run r draws only from streams keyed by (seed, r, UAV, purpose)"),
      Int("threads", c.threads)
          .In(0, kMaxThreads)
          .Expect(fmt::format("0 (all cores) to {}", kMaxThreads))
          .NotWritten()
          .Doc("worker threads, 0 = all cores; results never depend on it, so config.yaml "
               "does not hold it"),
      Enum("radar_cache", c.radar_cache, kRadarCacheFillNames)
          .NotWritten()
          .Doc("grid mode: trace each (cell, heading) entry of the radar cache on its first use "
               "(`lazy`) or all of them before the runs (`eager`); results never depend on it "
               "(docs/performance.md, \"World build\")"),
      Bool("disk_cache", c.disk_cache)
          .Words("on", "off")
          .NotWritten()
          .Doc("`drnsim run`: keep the traced radar cache entries on disk across runs "
               "(`$DRNSIM_CACHE_DIR`, else `$XDG_CACHE_HOME/drnsim`, else `~/.cache/drnsim`); "
               "`--no-cache` = off"),
      Double("disk_cache_max_gib", c.disk_cache_max_gib)
          .In(0, 1e6)
          .Unit("GiB")
          .NotWritten()
          .Doc("bound of the disk cache folder: least recently used files are deleted beyond it"),
      Enum("mode", c.mode, kModeNames)
          .Doc("`grid` (moves and cached sensing on the grid) or `flight` (UAVs as Bullet rigid "
               "bodies, sensing at the true pose; docs/flight.md)"),
      Int("flight.trajectory_every", c.flight_trajectory_every)
          .AtLeast(1)
          .Doc("flight mode: keep every n-th physics step in `flight_trajectory.csv` (1 = the "
               "physics rate)"),
  };
  auto append = [&out](std::vector<params::Field> more) {
    for (auto& f : more) out.push_back(std::move(f));
  };
  append(learning::Fields(c.cooperation));
  append(learning::Fields(c.q));
  append({
      Double("eta", c.reward.eta).AtLeast(0).Doc("η, weight of the detection reward (eq. 9)"),
      params::Shorthand("xi", {"xi1", "xi2"})
          .AtLeast(0)
          .Doc("ξ: sets both `xi1` and `xi2` (which, given too, override it)"),
      Double("xi1", c.reward.xi1).AtLeast(0).Doc("ξ1, weight of the coverage reward (eq. 12)"),
      Double("xi2", c.reward.xi2).AtLeast(0).Doc("ξ2, weight of the mapping reward (eq. 13)"),
      Enum("arrival", c.arrival, kArrivalNames)
          .Doc("`continue` (literal eq. 25: success when all UAVs at once see SNR ≥ ζ) or "
               "`hover` (a UAV at SNR ≥ ζ hovers; success when the last arrives) "
               "([§5](model.md#s5-arrival))"),
      Enum("held_cell", c.held_cell, kHeldCellNames)
          .Doc("a move refused because another UAV holds the cell or was granted it: `reselect` "
               "(the UAV selects again, ε-greedily, among its open moves, no penalty) or `stay` "
               "(the literal rule) **[choice]** ([§5](model.md#s5-conflicts))"),
      Enum("detection_reward", c.detection_reward, sensing::kDetectionRewardModeNames)
          .Doc("r_d normalised in dB **[choice]**, or `linear` "
               "([§3](model.md#s3-detection-reward))"),
      Enum("is_episodes", c.is_episodes, kIsEpisodesNames)
          .Doc("episodes whose IS is recorded at every step (IS costs a distance transform per "
               "UAV and step)"),
      Enum("assignment", c.assignment, kAssignmentNames)
          .Doc("several targets ([§6](model.md#s6)): MAB-UCB (eqs. 18–22), `max_rssi` (eq. 23) "
               "or `random`"),
      Int("assign_every", c.assign_every)
          .AtLeast(1)
          .Doc("steps between assignment instants (k = 1, 21, 41, …)"),
      Int("assign_until", c.assign_until)
          .AtLeast(0)
          .Expect("0 (K/2) or a step number")
          .Allowed("0 (= K/2) or a step")
          .Doc("the last step that may be an assignment instant; 0 = K/2"),
      Enum("found_target_update", c.found_target_update, kFoundTargetUpdateNames)
          .Doc("several targets: the Q update of a UAV whose assigned target was found in the "
               "step, `terminal` (that task's episode ended) or `bootstrap` (eq. 8) **[choice]** "
               "([§6](model.md#s6-tasks))"),
  });
  append(params::Prefixed("mab.", learning::Fields(c.mab)));
  append({
      Double("radar.range_m", c.radar_range_m)
          .AboveTo(0, kMaxRadarRange_m)
          .Expect(fmt::format("a positive range in metres, at most {}", kMaxRadarRange_m))
          .Doc("RR = c·T_f/2; 3.75 is the paper's short-range variant. Sets T_f = 2·RR/c, "
               "overriding the scene's `radar.frame_s`"),
      Bool("radar.noise", c.radar_noise)
          .Words("on", "off")
          .Doc("`off`: the noiseless radar (deterministic scans, cached per cell and heading)"),
  });
  // The mapping keys a config sets, with the mapping module's ranges; r_free is bounded like
  // the radar's range here and may be the word `radar` (derived from the radar).
  const auto mapping = params::Prefixed("mapping.", mapping::Fields(mp));
  append({
      params::Pick(mapping, "mapping.no_return"),
      params::Pick(mapping, "mapping.reward_norm"),
      params::Pick(mapping, "mapping.free_range_m")
          .AboveTo(0, kMaxRadarRange_m)
          .WordFlag("radar", c.free_range_from_radar)
          .Expect(fmt::format("a positive range in metres up to {}, or radar", kMaxRadarRange_m))
          .Doc("r_free; `radar`: the largest range at which a default-material wall at normal "
               "incidence is detected with probability ≥ 0.99"),
      params::Pick(mapping, "mapping.hit_offset_cells"),
      params::Pick(mapping, "mapping.p_free"),
      params::Pick(mapping, "mapping.p_occupied"),
      params::Pick(mapping, "mapping.p_min"),
      params::Pick(mapping, "mapping.p_max"),
  });
  return out;
}

namespace {

MissionConfig ReadMissionConfig(YamlMap& m) {
  MissionConfig c;
  // drnsim_version is written into config.yaml; informative only.
  params::Read(m, Fields(c), {"drnsim_version"});

  // Checks across keys, once every value is in range.
  if (int64_t{c.mc_runs} * c.episodes > kMaxRunEpisodes)
    m.Fail(m.Has("episodes") ? "episodes" : "mc_runs",
           fmt::format("{} runs of {} episodes", c.mc_runs, c.episodes),
           fmt::format("mc_runs · episodes <= {}", kMaxRunEpisodes));
  if (int64_t{c.uavs} * c.steps > kMaxEpisodeUavSteps)
    m.Fail(m.Has("steps") ? "steps" : "uavs", fmt::format("{} UAVs for {} steps", c.uavs, c.steps),
           fmt::format("uavs · steps <= {} (UAV-steps of one episode)", kMaxEpisodeUavSteps));
  {
    const int64_t recorded = c.is_episodes == IsEpisodes::kAll    ? c.episodes
                             : c.is_episodes == IsEpisodes::kNone ? 0
                                                                  : std::min(c.episodes, 3);
    if (int64_t{c.mc_runs} * recorded * c.steps > kMaxRecordedIsSteps)
      m.Fail(m.Has("is_episodes") ? "is_episodes" : "steps",
             fmt::format("{} runs x {} recorded episodes x {} steps of IS", c.mc_runs, recorded,
                         c.steps),
             fmt::format("at most {} recorded IS steps (fewer is_episodes, runs or steps)",
                         kMaxRecordedIsSteps));
  }
  c.q.Validate();
  c.reward.Validate();
  c.cooperation.Validate();
  c.mapping.Validate();
  c.mab.Validate();
  return c;
}

}  // namespace

MissionConfig LoadMissionConfig(const std::string& path,
                                const std::vector<std::string>& overrides) {
  YAML::Node root(YAML::NodeType::Map);
  if (!path.empty()) root = YamlMap::LoadFile(path).node();
  std::vector<std::pair<std::string, std::string>> origins;  // key, label
  for (const auto& o : overrides) origins.emplace_back(ApplyOverride(root, o), OverrideLabel(o));
  YamlMap m(root, path.empty() ? std::string("<defaults>") : path, "");
  // A later override of the same key replaces the earlier one, and its label too.
  for (const auto& [key, label] : origins) m.SetOrigin(key, label);
  try {
    return ReadMissionConfig(m);
  } catch (const InputError& e) {
    // The validators of learning/ and mapping/ know the key but not where its value came
    // from: re-raise at the key's line, or as its override.
    if (!e.parts() || !e.parts()->file.empty()) throw;
    const auto& p = *e.parts();
    m.FailPath(p.key, p.got, p.expected);
  }
}

std::string MissionConfigYaml(const MissionConfig& c, const std::string& scene) {
  MissionConfig resolved = c;
  resolved.scene = scene;
  return fmt::format("# drnsim {} — fully resolved mission config\ndrnsim_version: {}\n", Version(),
                     Version()) +
         params::WriteYaml(Fields(resolved));
}

}  // namespace drnsim::mission
