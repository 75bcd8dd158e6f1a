drnsim_add_test(geometry_test
  SOURCES ray_scene_test.cc
  DEPS drnsim::geometry)
