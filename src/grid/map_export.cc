#include "drnsim/grid/map_export.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "drnsim/core/error.h"

namespace drnsim::grid {

uint8_t RosMapPixel(double p) {
  if (std::isnan(p)) return 205;
  p = std::clamp(p, 0.0, 1.0);
  return static_cast<uint8_t>(std::lround(254.0 * (1.0 - p)));
}

Image8 OccupancyImage(const NavigationGrid& grid, std::span<const double> probability) {
  DRNSIM_DEMAND(probability.size() == static_cast<size_t>(grid.num_cells()));
  Image8 img;
  img.width = grid.width();
  img.height = grid.height();
  img.channels = 1;
  img.pixels.resize(static_cast<size_t>(img.width) * img.height);
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x)
      img.at(x, grid.height() - 1 - y) = RosMapPixel(probability[grid.Id(x, y)]);
  return img;
}

void WriteRosMap(const std::string& prefix, const NavigationGrid& grid,
                 std::span<const double> probability) {
  WritePgm(prefix + ".pgm", OccupancyImage(grid, probability));
  std::string name = prefix.substr(prefix.find_last_of('/') + 1);
  WriteFileAtomic(prefix + ".yaml",
                  fmt::format("image: {}.pgm\nresolution: {}\norigin: [{}, {}, 0.0]\nnegate: 0\n"
                              "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
                              name, grid.cell_m(), grid.origin_m().x(), grid.origin_m().y()));
}

std::vector<double> GroundTruthProbability(const NavigationGrid& grid) {
  std::vector<double> p(static_cast<size_t>(grid.num_cells()));
  for (CellId c = 0; c < grid.num_cells(); ++c) p[c] = grid.occupied(c) ? 1.0 : 0.0;
  return p;
}

void WriteMapPng(const std::string& path, const NavigationGrid& grid,
                 std::span<const double> probability, std::span<const MapMarker> markers,
                 int scale) {
  Image8 gray = OccupancyImage(grid, probability);
  if (scale <= 0) scale = std::max(1, 600 / std::max(grid.width(), grid.height()));
  Image8 img;
  img.width = gray.width * scale;
  img.height = gray.height * scale;
  img.channels = 3;
  img.pixels.assign(static_cast<size_t>(img.width) * img.height * 3, 0);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      uint8_t v = gray.at(x / scale, y / scale);
      bool line = scale >= 6 && (x % scale == 0 || y % scale == 0);
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = line ? static_cast<uint8_t>(v * 0.85) : v;
    }
  }
  for (const auto& m : markers) {
    Eigen::Vector2i xy = grid.Coords(m.cell);
    int cx = xy.x() * scale + scale / 2, cy = (grid.height() - 1 - xy.y()) * scale + scale / 2;
    int rad = std::max(1, scale * 35 / 100);
    for (int dy = -rad; dy <= rad; ++dy)
      for (int dx = -rad; dx <= rad; ++dx)
        if (dx * dx + dy * dy <= rad * rad) {
          int px = cx + dx, py = cy + dy;
          if (px < 0 || py < 0 || px >= img.width || py >= img.height) continue;
          img.at(px, py, 0) = m.r;
          img.at(px, py, 1) = m.g;
          img.at(px, py, 2) = m.b;
        }
  }
  WritePng(path, img);
}

}  // namespace drnsim::grid
