#include "drnsim/mission/mission.h"

#include "drnsim/mission/mission_run.h"

namespace drnsim::mission {

RunResult RunMission(const MissionWorld& world, const MissionConfig& config, int run,
                     RunArtifacts* artifacts, const std::function<void()>& on_episode) {
  MissionRun mission(world, config, run, artifacts);
  for (int e = 1; e <= config.episodes; ++e) {
    mission.BeginEpisode();
    for (int k = 1; k <= config.steps; ++k) mission.Step();
    if (on_episode) on_episode();
  }
  mission.Finish();
  return mission.TakeResult();
}

}  // namespace drnsim::mission
