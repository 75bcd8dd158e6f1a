# Google Benchmark suite; figures and commands in docs/performance.md.
add_executable(drnsim_bench_geometry bench_geometry.cc)
target_link_libraries(drnsim_bench_geometry PRIVATE drnsim::geometry drnsim::scene Embree::Embree
                      benchmark::benchmark drnsim_warnings)
target_compile_definitions(drnsim_bench_geometry PRIVATE DRNSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
