include(GoogleTest)
# Every test that runs drnsim keeps its radar cache files (docs/performance.md, "World build")
# in the build tree, never in the user's cache folder.
set(DRNSIM_TEST_CACHE_ENV "DRNSIM_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache")
# drnsim_add_test(NAME SOURCES ... DEPS ...): one GoogleTest binary, tests registered with CTest.
function(drnsim_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} drnsim_test_support GTest::gtest_main GTest::gmock
                        drnsim_warnings)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TEST_PREFIX "${name}."
                       DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${DRNSIM_TEST_CACHE_ENV}")
endfunction()

add_library(drnsim_test_support INTERFACE)
target_include_directories(drnsim_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(drnsim_test_support INTERFACE DRNSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           DRNSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")

# The counting global operator new of the allocation tests (support/allocation_counter.h): an
# object library, so that its objects are linked into a test binary whether or not a symbol pulls
# them, and only into the binaries that list it.
add_library(drnsim_allocation_counter OBJECT support/allocation_counter.cc)
target_link_libraries(drnsim_allocation_counter PUBLIC drnsim_test_support PRIVATE drnsim_warnings)

add_subdirectory(support)

add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(geometry)
add_subdirectory(physics)
add_subdirectory(grid)
add_subdirectory(sensing)
add_subdirectory(mapping)
add_subdirectory(learning)
add_subdirectory(cli)
add_subdirectory(mission)
add_subdirectory(experiment)
add_subdirectory(viewer)
add_subdirectory(sweep)
add_subdirectory(install)  # cmake --install, the installed drnsim, a consumer project
if(DRNSIM_BUILD_PYTHON)
  add_subdirectory(python)  # pytest, the package drnsim (docs/python.md)
endif()
