# sensing: target radios (eqs. 1–3: RSSI, SNR, decode, LOS/NLOS through geometry) and the
# 140 GHz radar (App. A: range–angle matrix, noise, scan vector), with caches over the grid.
drnsim_add_module(sensing
  SOURCES radio.cc los_cache.cc radar_array.cc radar.cc radar_cache.cc radar_cache_file.cc radar_sensor.cc radar_validation.cc
          radar_noise.cc radar_wall.cc
  DEPS drnsim::grid
  PRIVATE_DEPS fmt::fmt TBB::tbb)
# The traced scan (flight mode's hot loop, docs/performance.md "Flight-mode missions") gains
# ≈ 15 % from -O3 over the presets' -O2: loop unrolling and vectorisation of the per-packet
# deposit. No -ffast-math: the order of every floating-point sum is kept, so the bits are the
# same as at -O2 (tests/sensing/radar_packet_test.cc, and the grid caches built from it).
set_source_files_properties(radar.cc PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O3>")
