#include "drnsim/mapping/map_files.h"

#include <vector>

#include "drnsim/core/error.h"

namespace drnsim::mapping {

void WriteProbabilityMaps(const std::string& prefix, const grid::NavigationGrid& grid,
                          std::span<const double> probability,
                          std::span<const grid::MapMarker> markers) {
  grid::WriteRosMap(prefix, grid, probability);
  grid::WriteMapPng(prefix + ".png", grid, probability, markers);
}

void WriteGroundTruthMaps(const std::string& prefix, const grid::NavigationGrid& grid,
                          std::span<const grid::MapMarker> markers) {
  WriteProbabilityMaps(prefix, grid, grid::GroundTruthProbability(grid), markers);
}

void WriteBeliefMaps(const std::string& prefix, const OccupancyBelief& belief,
                     std::span<const grid::MapMarker> markers) {
  WriteProbabilityMaps(prefix, belief.grid(), belief.Probabilities(/*never_updated_as_nan=*/true),
                       markers);
}

void WriteTeamMaps(const std::string& prefix, std::span<const OccupancyBelief* const> beliefs,
                   std::span<const grid::MapMarker> markers) {
  DRNSIM_DEMAND(!beliefs.empty());
  WriteProbabilityMaps(prefix, beliefs[0]->grid(),
                       FuseTeamProbabilities(beliefs, /*never_updated_as_nan=*/true), markers);
}

}  // namespace drnsim::mapping
