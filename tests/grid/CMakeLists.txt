drnsim_add_test(grid_test
  SOURCES
    box_triangle_test.cc
    navigation_grid_test.cc
    traversability_test.cc
    move_resolution_test.cc
    reachability_test.cc
    grid_model_test.cc
  DEPS drnsim::grid)
