# viewer: the run-directory reader and site writer (GoogleTest), and the page itself in
# headless Chromium (page_test.mjs, playwright-core from src/viewer/web/node_modules).
drnsim_add_test(viewer_test
  SOURCES run_dir_test.cc
  DEPS drnsim::viewer fmt::fmt nlohmann_json::nlohmann_json)
add_dependencies(viewer_test drnsim)  # the suite makes its run directory with drnsim run

find_program(DRNSIM_CHROMIUM NAMES chromium chromium-browser PATHS /usr/bin)
if(NOT DRNSIM_CHROMIUM)
  message(FATAL_ERROR "drnsim viewer tests: no chromium (Debian's package; bash tools/setup.sh installs it)")
endif()
set(_page ${DRNSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/page_test.mjs)
set(_page_args --drnsim $<TARGET_FILE:drnsim> --work ${CMAKE_CURRENT_BINARY_DIR}/page
               --chromium ${DRNSIM_CHROMIUM} --web ${PROJECT_SOURCE_DIR}/src/viewer/web)
add_test(NAME viewer_page_fixture COMMAND ${_page} fixture ${_page_args})
set_tests_properties(viewer_page_fixture PROPERTIES FIXTURES_SETUP viewer_small_run TIMEOUT 120
                     ENVIRONMENT "${DRNSIM_TEST_CACHE_ENV}")
foreach(case grid flight errors)
  add_test(NAME viewer_page_${case} COMMAND ${_page} ${case} ${_page_args})
  set_tests_properties(viewer_page_${case} PROPERTIES FIXTURES_REQUIRED viewer_small_run
                       TIMEOUT 300)
endforeach()
