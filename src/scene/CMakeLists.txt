# scene: scene files (strict YAML) → SceneSpec; assimp import and plan extrusion → TriangleSoup.
drnsim_add_module(scene
  SOURCES triangle_soup.cc scene_spec.cc flight_params.cc scene_file.cc mesh_import.cc plan_extrude.cc mesh_export.cc
          geometry_report.cc sdf_import.cc
  DEPS drnsim::core Eigen3::Eigen  # Eigen/Core in the headers
  # sdformat12: SDF worlds (sdf_import.cc only; no public header includes it).
  PRIVATE_DEPS assimp::assimp fmt::fmt sdformat12::sdformat12)

# Where built-in scene names resolve by default (scene::DataDirs, docs/scene-format.md "Built-in
# scenes"): the same scene code links one of two one-function libraries. The build tree's
# (tests, the build tree's drnsim) names the source tree; the installed one, which drnsim::scene
# links in a consumer of the package, names <prefix>/share/drnsim. Static libraries are copied,
# not relinked, by `cmake --install`, so the difference has to live in a library of its own.
file(RELATIVE_PATH _exe_to_data ${CMAKE_INSTALL_FULL_BINDIR} ${DRNSIM_INSTALL_FULL_DATADIR})
foreach(_variant build install)
  if(_variant STREQUAL build)
    set(_lib drnsim_scene_data_build)
    set(_dir ${PROJECT_SOURCE_DIR})
    set(_origin "the source tree")
  else()
    set(_lib drnsim_scene_data)
    set(_dir ${DRNSIM_INSTALL_FULL_DATADIR})
    set(_origin "the install prefix")
  endif()
  add_library(${_lib} STATIC data_dir_default.cc)
  target_compile_definitions(${_lib} PRIVATE DRNSIM_COMPILED_DATA_DIR="${_dir}"
                             DRNSIM_COMPILED_DATA_DIR_ORIGIN="${_origin}"
                             DRNSIM_EXECUTABLE_TO_DATA_DIR="${_exe_to_data}")
  target_link_libraries(${_lib} PRIVATE $<BUILD_INTERFACE:drnsim_warnings>)
  set_target_properties(${_lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python extension
endforeach()
set_target_properties(drnsim_scene_data PROPERTIES EXPORT_NAME scene_data)
install(TARGETS drnsim_scene_data EXPORT drnsimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
target_link_libraries(drnsim_scene PRIVATE $<BUILD_INTERFACE:drnsim_scene_data_build>
                      $<INSTALL_INTERFACE:drnsim::scene_data>)
