cmake_minimum_required(VERSION 3.25)
project(drnsim VERSION 0.1.0 LANGUAGES CXX)

# drnsim — dynamic radar network simulator.
# Module graph (one library per folder of src/, dependencies one-way; docs/architecture.md):
#   core → scene → {geometry, physics} → grid → sensing → mapping → learning → mission
#        → experiment → {sweep (MPI), viewer, python} → cli

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DRNSIM_WERROR "Treat warnings in project code as errors" ON)
option(DRNSIM_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(DRNSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DRNSIM_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(DRNSIM_BUILD_PYTHON "Build the Python module drnsim (pybind11 + NumPy, docs/python.md)" ON)
option(DRNSIM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; docs/fuzzing.md)" OFF)

# ---- third-party (Debian 12 packages; see docs/dependencies.md) --------------------------
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(yaml-cpp 0.7 CONFIG REQUIRED)
find_package(fmt 9 CONFIG REQUIRED)
find_package(spdlog 1.10 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(CLI11 2 CONFIG REQUIRED)
find_package(TBB 2021 CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(assimp 5.2 CONFIG REQUIRED)
# Gazebo SDF worlds (geometry.sdf_world, docs/scene-format.md): Debian's libsdformat-dev.
find_package(sdformat12 REQUIRED)
find_package(octomap CONFIG REQUIRED)
find_package(Bullet MODULE REQUIRED)
find_package(PNG 1.6 REQUIRED)
# Parameter sweeps across processes and nodes (drnsim sweep, docs/scale-out.md): Debian's OpenMPI.
find_package(MPI REQUIRED COMPONENTS CXX)

# Bullet's Debian config is broken; wrap the module's variables in a target. Only the build
# tree uses it: an installed drnsim::physics links drnsim::bullet, which drnsimConfig.cmake
# makes from the same module's variables on the consumer's machine (no paths of this one).
add_library(drnsim_bullet INTERFACE)
target_include_directories(drnsim_bullet SYSTEM INTERFACE ${BULLET_INCLUDE_DIRS})
target_link_libraries(drnsim_bullet INTERFACE ${BULLET_LIBRARIES})
add_library(Bullet::Bullet ALIAS drnsim_bullet)

# Embree's imported target lacks SYSTEM; re-export its headers as system headers (build tree
# only: an installed drnsim::geometry links embree and TBB::tbb themselves).
get_target_property(_embree_inc embree INTERFACE_INCLUDE_DIRECTORIES)
add_library(drnsim_embree INTERFACE)
target_link_libraries(drnsim_embree INTERFACE embree TBB::tbb)
if(_embree_inc)
  target_include_directories(drnsim_embree SYSTEM INTERFACE ${_embree_inc})
endif()
add_library(Embree::Embree ALIAS drnsim_embree)

# ---- project-wide flags ------------------------------------------------------------------
add_library(drnsim_warnings INTERFACE)
target_compile_options(drnsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${DRNSIM_WERROR}>:-Werror>)
if(DRNSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  # GCC 12 reports -Wmaybe-uninitialized false positives inside libstdc++ (std::regex,
  # std::function) when instrumenting; the release build keeps the warning as an error.
  target_compile_options(drnsim_warnings INTERFACE -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DRNSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DRNSIM_FUZZ needs clang's libFuzzer: use the fuzz preset (clang++)")
  endif()
  # Every library gets libFuzzer's coverage hooks and the sanitizers; only the fuzz targets
  # link libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- the installed package (docs/architecture.md "The installed package") -----------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(DRNSIM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/drnsim)
# Scenes and assets: <prefix>/share/drnsim/{scenes,assets} (docs/scene-format.md).
set(DRNSIM_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/drnsim)
set(DRNSIM_INSTALL_FULL_DATADIR ${CMAKE_INSTALL_FULL_DATADIR}/drnsim)

# drnsim_add_module(NAME SOURCES ... DEPS ... PRIVATE_DEPS ...): one library per src/ folder,
# installed as drnsim::NAME with its headers. DEPS are what its public headers include (the
# consumer compiles against them); PRIVATE_DEPS only what its sources use — a static library
# still exports them as link-only dependencies, which drnsimConfig.cmake finds.
function(drnsim_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(drnsim_${name} ${M_SOURCES})
  add_library(drnsim::${name} ALIAS drnsim_${name})
  target_include_directories(drnsim_${name} PUBLIC
                             $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(drnsim_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS}
                        $<BUILD_INTERFACE:drnsim_warnings>)
  # The sanitizers' runtimes: a consumer of instrumented static libraries must link them.
  if(DRNSIM_SANITIZE OR DRNSIM_FUZZ)
    target_link_options(drnsim_${name} INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
  endif()
  set_target_properties(drnsim_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS drnsim_${name} EXPORT drnsimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(src/core)
add_subdirectory(src/scene)
add_subdirectory(src/geometry)
add_subdirectory(src/physics)
add_subdirectory(src/grid)
add_subdirectory(src/sensing)
add_subdirectory(src/mapping)
add_subdirectory(src/learning)
add_subdirectory(src/mission)
add_subdirectory(src/experiment)
if(DRNSIM_BUILD_PYTHON)
  add_subdirectory(src/python)  # finds Python3 (/usr/bin/python3) and pybind11 itself
endif()
# The fuzz build (DRNSIM_FUZZ) needs the readers' libraries only: no viewer bundle, no drnsim.
if(NOT DRNSIM_FUZZ)
  add_subdirectory(src/viewer)
endif()
add_subdirectory(src/sweep)
if(NOT DRNSIM_FUZZ)
  add_subdirectory(src/cli)
endif()

# ---- install: scenes and assets, the package config (docs/architecture.md) ----------------
install(DIRECTORY scenes assets DESTINATION ${DRNSIM_INSTALL_DATADIR})
install(EXPORT drnsimTargets NAMESPACE drnsim:: DESTINATION ${DRNSIM_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/drnsimConfig.cmake.in ${PROJECT_BINARY_DIR}/drnsimConfig.cmake
                              INSTALL_DESTINATION ${DRNSIM_INSTALL_CMAKEDIR}
                              PATH_VARS DRNSIM_INSTALL_DATADIR)
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/drnsimConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/drnsimConfig.cmake ${PROJECT_BINARY_DIR}/drnsimConfigVersion.cmake
        DESTINATION ${DRNSIM_INSTALL_CMAKEDIR})

if(DRNSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()
if(DRNSIM_BUILD_BENCH)
  find_package(benchmark 1.7 CONFIG REQUIRED)
  add_subdirectory(bench)
endif()
if(DRNSIM_FUZZ)
  add_subdirectory(tests/fuzz)  # libFuzzer targets of the input readers (docs/fuzzing.md)
endif()
