#include "drnsim/grid/grid_model.h"

#include <fmt/format.h>

#include "drnsim/core/error.h"

namespace drnsim::grid {

CellId ResolvePlacement(const scene::Placement& at, const NavigationGrid& grid,
                        const std::string& what) {
  const auto& ref = at.ref;
  const std::string grid_desc =
      fmt::format("a free cell of the {} x {} grid (cells 0..{}, 0..{})", grid.width(),
                  grid.height(), grid.width() - 1, grid.height() - 1);
  CellId id = kNoCell;
  std::string shown;
  if (at.cell) {
    shown = fmt::format("cell [{}, {}]", at.cell->x(), at.cell->y());
    id = grid.Id(at.cell->x(), at.cell->y());
  } else {
    DRNSIM_DEMAND(at.position_m.has_value());
    shown = fmt::format("position [{:.3f}, {:.3f}] m", at.position_m->x(), at.position_m->y());
    id = grid.CellAt(at.position_m->x(), at.position_m->y());
  }
  if (id == kNoCell)
    ThrowInputError(ref.file, ref.line, ref.key,
                    fmt::format("{} (a {} outside the grid)", shown, what), grid_desc);
  if (grid.occupied(id)) {
    Eigen::Vector2i c = grid.Coords(id);
    ThrowInputError(ref.file, ref.line, ref.key,
                    fmt::format("{} (a {} inside a wall: cell [{}, {}] is occupied)", shown, what,
                                c.x(), c.y()),
                    grid_desc);
  }
  return id;
}

std::shared_ptr<const GridModel> GridModel::Load(const std::string& path_or_name) {
  return FromScene(scene::LoadScene(path_or_name));
}

std::shared_ptr<const GridModel> GridModel::FromScene(scene::Scene scene) {
  std::shared_ptr<GridModel> m(new GridModel());
  m->scene_ = std::move(scene);
  const auto& spec = m->scene_.spec;
  m->grid_.emplace(NavigationGrid::Build(m->scene_.soup, spec.grid, spec.uav_radius_m));
  m->rays_ = std::make_unique<geometry::RayScene>(m->scene_.soup);

  for (size_t i = 0; i < spec.uavs.size(); ++i) {
    const auto& u = spec.uavs[i];
    if (u.at.position_m && u.at.z_given &&
        std::abs(u.at.position_m->z() - spec.grid.altitude_m) > 1e-9)
      ThrowInputError(u.at.ref.file, u.at.ref.line, u.at.ref.key,
                      fmt::format("z = {} m", u.at.position_m->z()),
                      fmt::format("the flight altitude grid.altitude_m = {} m (or no z)",
                                  spec.grid.altitude_m));
    CellId c = ResolvePlacement(u.at, *m->grid_, "UAV start");
    for (size_t j = 0; j < i; ++j) {
      if (m->uav_starts_[j].cell == c) {
        Eigen::Vector2i xy = m->grid_->Coords(c);
        ThrowInputError(
            u.at.ref.file, u.at.ref.line, u.at.ref.key,
            fmt::format("cell [{}, {}], already the start of UAV {}", xy.x(), xy.y(), j),
            "one UAV per cell");
      }
    }
    m->uav_starts_.push_back({c, u.heading_deg});
  }
  for (const auto& t : spec.targets) {
    TargetPlacement p;
    p.name = t.name;
    p.power_dbm = t.power_dbm;
    p.cell = ResolvePlacement(t.at, *m->grid_, "target");
    if (t.at.cell) {
      p.position_m = m->grid_->Centre_m(p.cell);
    } else {
      p.position_m = *t.at.position_m;
      if (!t.at.z_given) p.position_m.z() = spec.grid.altitude_m;
    }
    m->targets_.push_back(p);
  }
  return m;
}

}  // namespace drnsim::grid
