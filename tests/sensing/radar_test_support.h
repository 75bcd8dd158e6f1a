// Shared pieces of the radar tests: one default fan for the binary (its gain table takes tens
// of ms to build), free-space and wall scenes, a small plan scene with a grid.
#pragma once

#include <memory>
#include <string>

#include "drnsim/geometry/ray_scene.h"
#include "drnsim/grid/grid_model.h"
#include "drnsim/scene/scene_file.h"
#include "drnsim/sensing/radar.h"
#include "drnsim/sensing/radar_array.h"
#include "drnsim/sensing/radar_validation.h"

namespace drnsim::sensing::test {

/// The fan of the default RadarParams and RadarFanParams, built once.
inline const std::shared_ptr<const RadarFan>& DefaultFan() {
  static const auto fan = std::make_shared<const RadarFan>(scene::RadarParams{});
  return fan;
}

inline const geometry::RayScene& FreeSpace() {
  static const geometry::RayScene scene(FreeSpaceSoup());
  return scene;
}

/// Noiseless matrix of point scatterers in free space, radar at the origin looking along +x.
inline RangeAngleMatrix ScatterersScan(std::vector<scene::PointScatterer> s,
                                       const std::shared_ptr<const RadarFan>& fan = DefaultFan()) {
  return RadarModel(fan, FreeSpace(), {0.3}, std::move(s)).Scan(Eigen::Vector3d::Zero(), 0.0);
}

/// A 4 m × 3 m room (plan cells of 0.5 m, walls one cell thick, floor and ceiling), with a
/// pillar, as a GridModel.
inline std::shared_ptr<const grid::GridModel> SmallRoom() {
  static const auto model = [] {
    const std::string yaml = R"(name: small-room
geometry:
  plans:
    - ascii: |
        ##########
        #........#
        #...#....#
        #........#
        #........#
        ##########
      cell_m: 0.5
      wall_height_m: 3.0
grid:
  cell_m: 0.5
  altitude_m: 1.5
uav:
  radius_m: 0.2
materials:
  default: {reflectivity: 0.3}
  wall: {reflectivity: 0.5}
)";
    scene::Scene s;
    s.spec = scene::ParseSceneString(yaml, "small-room.yaml", ".");
    s.soup = scene::BuildGeometry(s.spec);
    return grid::GridModel::FromScene(std::move(s));
  }();
  return model;
}

}  // namespace drnsim::sensing::test
