# grid: the navigation grid at the flight altitude — ground truth m_j, free cells, neighbours.
drnsim_add_module(grid
  SOURCES box_triangle.cc navigation_grid.cc grid_model.cc map_export.cc traversability.cc
          move_resolution.cc reachability.cc
  DEPS drnsim::scene drnsim::geometry drnsim::physics
  PRIVATE_DEPS fmt::fmt)
