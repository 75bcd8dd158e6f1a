// Occupancy rasters over the navigation grid as ROS map_server maps (PGM + YAML) and PNG
// images: the ground truth here, the beliefs later (mapping module).
#pragma once

#include <span>
#include <string>

#include "drnsim/core/io.h"
#include "drnsim/grid/navigation_grid.h"

namespace drnsim::grid {

/// Pixel value of an occupancy probability in a map_server PGM (negate = 0): 0 = occupied,
/// 254 = free, 205 = unknown (NaN), linear in between (p = (255 − v)/255).
uint8_t RosMapPixel(double occupancy_probability);

/// Gray image of per-cell probabilities, one pixel per cell, top row = highest y.
Image8 OccupancyImage(const NavigationGrid& grid, std::span<const double> probability);

/// Writes PREFIX.pgm and PREFIX.yaml (resolution = Δ, origin = the grid's lower-left corner).
void WriteRosMap(const std::string& prefix, const NavigationGrid& grid,
                 std::span<const double> probability);

/// The ground truth m_j as probabilities (1 occupied, 0 free).
std::vector<double> GroundTruthProbability(const NavigationGrid& grid);

/// A PNG for people: `scale` pixels per cell, grid lines, optional markers (UAV starts blue,
/// targets red).
struct MapMarker {
  CellId cell;
  uint8_t r, g, b;
};
void WriteMapPng(const std::string& path, const NavigationGrid& grid,
                 std::span<const double> probability, std::span<const MapMarker> markers,
                 int scale = 0 /* 0 = automatic, about 600 px */);

}  // namespace drnsim::grid
