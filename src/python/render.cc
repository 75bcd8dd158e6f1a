#include "render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "drnsim/grid/map_export.h"
#include "drnsim/mapping/occupancy_belief.h"

namespace drnsim::python {
namespace {

constexpr int kGapPx = 4;
constexpr std::array<std::array<uint8_t, 3>, 8> kUavColours = {{{31, 119, 180},
                                                                {255, 127, 14},
                                                                {44, 160, 44},
                                                                {148, 103, 189},
                                                                {23, 190, 207},
                                                                {227, 119, 194},
                                                                {140, 86, 75},
                                                                {188, 189, 34}}};
constexpr std::array<uint8_t, 3> kTargetColour = {214, 39, 40};
constexpr std::array<uint8_t, 3> kFoundColour = {0, 200, 0};

// One panel: the gray map of `probability` at `scale` px per cell with grid lines, into `img`
// at horizontal offset x0.
void DrawMap(Image8& img, int x0, const grid::NavigationGrid& g,
             const std::vector<double>& probability, int scale) {
  const Image8 gray = grid::OccupancyImage(g, probability);
  for (int y = 0; y < gray.height * scale; ++y)
    for (int x = 0; x < gray.width * scale; ++x) {
      const uint8_t v = gray.at(x / scale, y / scale);
      const bool line = scale >= 6 && (x % scale == 0 || y % scale == 0);
      for (int c = 0; c < 3; ++c) img.at(x0 + x, y, c) = line ? static_cast<uint8_t>(v * 0.85) : v;
    }
}

// The pixel centre of a cell in a panel at x0.
Eigen::Vector2i CellCentre(const grid::NavigationGrid& g, grid::CellId cell, int x0, int scale) {
  const Eigen::Vector2i xy = g.Coords(cell);
  return {x0 + xy.x() * scale + scale / 2, (g.height() - 1 - xy.y()) * scale + scale / 2};
}

void Put(Image8& img, int x0, int x1, int px, int py, const std::array<uint8_t, 3>& rgb) {
  if (px < x0 || px >= x1 || py < 0 || py >= img.height) return;
  for (int c = 0; c < 3; ++c) img.at(px, py, c) = rgb[static_cast<size_t>(c)];
}

void Disc(Image8& img, int x0, int x1, Eigen::Vector2i c, int rad,
          const std::array<uint8_t, 3>& rgb) {
  for (int dy = -rad; dy <= rad; ++dy)
    for (int dx = -rad; dx <= rad; ++dx)
      if (dx * dx + dy * dy <= rad * rad) Put(img, x0, x1, c.x() + dx, c.y() + dy, rgb);
}

// A square outline two pixels thick (one when the cells are small).
void Square(Image8& img, int x0, int x1, Eigen::Vector2i c, int half,
            const std::array<uint8_t, 3>& rgb) {
  const int thick = half >= 4 ? 2 : 1;
  for (int dy = -half; dy <= half; ++dy)
    for (int dx = -half; dx <= half; ++dx)
      if (std::max(std::abs(dx), std::abs(dy)) > half - thick)
        Put(img, x0, x1, c.x() + dx, c.y() + dy, rgb);
}

// The heading as a short line from the UAV's centre (a white tick).
void Heading(Image8& img, int x0, int x1, Eigen::Vector2i c, double yaw_deg, int len) {
  const double a = yaw_deg * 3.14159265358979323846 / 180.0;
  for (int s = 0; s <= len; ++s)
    Put(img, x0, x1, c.x() + static_cast<int>(std::lround(s * std::cos(a))),
        c.y() - static_cast<int>(std::lround(s * std::sin(a))), {255, 255, 255});
}

}  // namespace

RenderLayout RenderLayoutFor(const EnvCore& env, int scale) {
  const grid::NavigationGrid& g = env.grid();
  RenderLayout l;
  l.scale = scale > 0 ? scale : std::max(2, 240 / std::max(g.width(), g.height()));
  l.panel_w = g.width() * l.scale;
  l.panel_h = g.height() * l.scale;
  l.gap = kGapPx;
  l.panels = 2 + env.num_uavs();
  return l;
}

Image8 RenderEnv(const EnvCore& env, int scale) {
  const grid::NavigationGrid& g = env.grid();
  const RenderLayout l = RenderLayoutFor(env, scale);
  const int M = env.num_uavs();
  Image8 img;
  img.width = l.panels * l.panel_w + (l.panels - 1) * l.gap;
  img.height = l.panel_h;
  img.channels = 3;
  img.pixels.assign(static_cast<size_t>(img.width) * img.height * 3, 255);

  // Before the first reset: the scene's starts on the ground truth, the prior elsewhere.
  const bool started = env.started();
  const auto& model = *env.world().model;
  std::vector<grid::CellId> cells(static_cast<size_t>(M));
  std::vector<double> yaw(static_cast<size_t>(M));
  for (int i = 0; i < M; ++i) {
    cells[static_cast<size_t>(i)] =
        started ? env.mission().cell(i) : model.uav_starts()[static_cast<size_t>(i)].cell;
    yaw[static_cast<size_t>(i)] =
        started ? env.mission().yaw_deg(i) : model.uav_starts()[static_cast<size_t>(i)].heading_deg;
  }
  const size_t T = static_cast<size_t>(env.num_targets());
  std::unique_ptr<bool[]> found(new bool[T]());
  if (started) env.CopyFound(found.get());

  std::vector<std::vector<double>> maps;
  maps.push_back(grid::GroundTruthProbability(g));
  const std::vector<double> unknown(static_cast<size_t>(g.num_cells()),
                                    std::numeric_limits<double>::quiet_NaN());
  if (started) {
    std::vector<const mapping::OccupancyBelief*> beliefs;
    for (int i = 0; i < M; ++i) beliefs.push_back(&env.mission().belief(i));
    maps.push_back(mapping::FuseTeamProbabilities(beliefs, /*never_updated_as_nan=*/true));
    for (int i = 0; i < M; ++i)
      maps.push_back(beliefs[static_cast<size_t>(i)]->Probabilities(true));
  } else {
    for (int p = 1; p < l.panels; ++p) maps.push_back(unknown);
  }

  const int rad = std::max(1, l.scale * 35 / 100);
  for (int p = 0; p < l.panels; ++p) {
    const int x0 = p * (l.panel_w + l.gap), x1 = x0 + l.panel_w;
    DrawMap(img, x0, g, maps[static_cast<size_t>(p)], l.scale);
    for (size_t t = 0; t < T; ++t)
      Square(img, x0, x1, CellCentre(g, model.targets()[t].cell, x0, l.scale),
             std::max(1, l.scale * 45 / 100), found[t] ? kFoundColour : kTargetColour);
    for (int i = 0; i < M; ++i) {
      if (p >= 2 && p - 2 != i) continue;  // a UAV's panel shows that UAV only
      const Eigen::Vector2i c = CellCentre(g, cells[static_cast<size_t>(i)], x0, l.scale);
      Disc(img, x0, x1, c, rad, kUavColours[static_cast<size_t>(i) % kUavColours.size()]);
      if (rad >= 3) Heading(img, x0, x1, c, yaw[static_cast<size_t>(i)], rad);
    }
  }
  return img;
}

}  // namespace drnsim::python
