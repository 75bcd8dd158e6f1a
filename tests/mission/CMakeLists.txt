drnsim_add_test(mission_test
  SOURCES success_rate_test.cc mission_config_test.cc mission_config_fields_test.cc mission_test.cc
          multi_target_test.cc flight_mission_test.cc task_assignment_test.cc
          flight_stepper_test.cc sensing_seam_test.cc target_reachability_test.cc
          world_cache_test.cc held_cell_test.cc
  DEPS drnsim::mission drnsim::experiment)
# Its own binary: the counting global operator new (tests/support/allocation_counter.h).
drnsim_add_test(mission_allocation_test
  SOURCES step_allocation_test.cc
  DEPS drnsim::mission drnsim_allocation_counter Bullet::Bullet)
