# libFuzzer targets of the input readers (docs/fuzzing.md), built by the fuzz preset
# (DRNSIM_FUZZ=ON: clang, every library with -fsanitize=fuzzer-no-link,address,undefined).
# Run them with tools/fuzz.sh; the binaries land in build/fuzz/fuzz/.
function(drnsim_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE DRNSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${F_DEPS} drnsim_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

drnsim_add_fuzzer(fuzz_scene_file SOURCES fuzz_scene_file.cc DEPS drnsim::scene)
drnsim_add_fuzzer(fuzz_sdf_world SOURCES fuzz_sdf_world.cc DEPS drnsim::scene)
drnsim_add_fuzzer(fuzz_mission_config SOURCES fuzz_mission_config.cc DEPS drnsim::mission)
drnsim_add_fuzzer(fuzz_sweep_spec SOURCES fuzz_sweep_spec.cc DEPS drnsim::sweep)
