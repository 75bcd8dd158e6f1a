# scene: scene files (strict YAML) → SceneSpec; assimp import and plan extrusion → TriangleSoup.
drnsim_add_module(scene
  SOURCES triangle_soup.cc scene_spec.cc flight_params.cc scene_file.cc mesh_import.cc plan_extrude.cc mesh_export.cc
  DEPS drnsim::core assimp::assimp)
target_compile_definitions(drnsim_scene PRIVATE DRNSIM_DATA_DIR="${PROJECT_SOURCE_DIR}")
