// drnsim.ParallelEnv.render(): one RGB image of the environment, side by side panels of
// `scale` pixels per cell, top row = highest y (as grid::WriteMapPng draws maps):
//   1. the ground truth m_j with every UAV and every target;
//   2. the fused team belief (mapping::FuseTeamProbabilities) with every UAV and target;
//   3. one panel per UAV: its own belief, its own marker and the targets.
// Grays are grid::OccupancyImage's (white free, black occupied, 205 never observed); UAVs are
// discs in the palette below (uav0 blue, uav1 orange, …), targets red squares (green once found).
#pragma once

#include <cstdint>

#include "drnsim/core/io.h"
#include "env_core.h"

namespace drnsim::python {

/// 0 = automatic: about 240 pixels per panel side.
Image8 RenderEnv(const EnvCore& env, int scale = 0);

/// Panel geometry, for callers that want to crop a panel: width of one panel in pixels and the
/// gap between panels.
struct RenderLayout {
  int scale = 0;
  int panel_w = 0, panel_h = 0, gap = 0, panels = 0;
};
RenderLayout RenderLayoutFor(const EnvCore& env, int scale = 0);

}  // namespace drnsim::python
