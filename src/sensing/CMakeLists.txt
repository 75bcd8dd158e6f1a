# sensing: target radios (eqs. 1–3: RSSI, SNR, decode, LOS/NLOS through geometry) and the
# 140 GHz radar (App. A: range–angle matrix, noise, scan vector), with caches over the grid.
drnsim_add_module(sensing
  SOURCES radio.cc los_cache.cc radar_array.cc radar.cc radar_cache.cc radar_validation.cc
          radar_noise.cc radar_wall.cc
  DEPS drnsim::grid TBB::tbb)
