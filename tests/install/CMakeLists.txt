# The installed package (docs/architecture.md, "The installed package"): `cmake --install` of
# this build into a temporary prefix (fixture install.prefix), then the installed drnsim from
# another folder (install.run, install.unknown, install.env, install.relocated) and a project of
# its own that finds the package and links drnsim::mission (install.consumer). Each step's
# checks: install_test.cmake. Label `install`.
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_args -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${_work} -DBUILD_DRNSIM=$<TARGET_FILE:drnsim>
          -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCXX=${CMAKE_CXX_COMPILER}
          -DCONFIGURED_PREFIX=${CMAKE_INSTALL_PREFIX} -DBINDIR=${CMAKE_INSTALL_BINDIR}
          -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
          -DDATADIR=${DRNSIM_INSTALL_DATADIR})
foreach(step prefix run unknown env relocated consumer)
  add_test(NAME install.${step}
           COMMAND ${CMAKE_COMMAND} -DSTEP=${step} ${_args}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(install.${step} PROPERTIES LABELS install TIMEOUT 300)
  set_property(TEST install.${step} APPEND PROPERTY ENVIRONMENT "${DRNSIM_TEST_CACHE_ENV}")
  if(step STREQUAL "prefix")
    set_tests_properties(install.${step} PROPERTIES FIXTURES_SETUP drnsim_install_prefix)
  elseif(step STREQUAL "run")
    # The consumer compares its mission with this run's.
    set_tests_properties(install.${step} PROPERTIES FIXTURES_REQUIRED drnsim_install_prefix
                         FIXTURES_SETUP drnsim_install_run)
  elseif(step STREQUAL "consumer")
    set_tests_properties(install.${step} PROPERTIES
                         FIXTURES_REQUIRED "drnsim_install_prefix;drnsim_install_run")
  else()
    set_tests_properties(install.${step} PROPERTIES FIXTURES_REQUIRED drnsim_install_prefix)
  endif()
endforeach()
