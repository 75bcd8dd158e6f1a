drnsim_add_test(sensing_radio_test
  SOURCES radio_test.cc los_cache_test.cc
  DEPS drnsim::sensing TBB::tbb)
drnsim_add_test(sensing_radar_test
  SOURCES radar_test.cc radar_noise_test.cc radar_cache_test.cc radar_validation_test.cc
          radar_packet_test.cc radar_sensor_test.cc radar_cache_file_test.cc
  DEPS drnsim::sensing drnsim_allocation_counter)
