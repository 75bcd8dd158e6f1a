# Google Benchmark suite; figures and commands in docs/performance.md.
add_executable(drnsim_bench_geometry bench_geometry.cc)
target_link_libraries(drnsim_bench_geometry PRIVATE drnsim::geometry drnsim::scene Embree::Embree
                      benchmark::benchmark drnsim_warnings)
target_compile_definitions(drnsim_bench_geometry PRIVATE DRNSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Mapping: belief updates, Reset, team fusion + IS, footprint cache, OctoMap (docs/performance.md).
add_executable(drnsim_bench_mapping bench_mapping.cc)
target_link_libraries(drnsim_bench_mapping PRIVATE drnsim::mapping benchmark::benchmark
                      drnsim_warnings)

# Sensing (radar): traced scans vs bare Embree on the same rays, cached noisy scans, noise draw,
# cache build (docs/performance.md, "Sensing (radar)").
add_executable(drnsim_bench_sensing bench_sensing.cc)
target_link_libraries(drnsim_bench_sensing PRIVATE drnsim::sensing benchmark::benchmark
                      drnsim_warnings)
target_compile_definitions(drnsim_bench_sensing PRIVATE DRNSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
