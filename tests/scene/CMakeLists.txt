drnsim_add_test(scene_test
  SOURCES scene_file_test.cc scene_params_test.cc mesh_import_test.cc plan_extrude_test.cc
  DEPS drnsim::scene assimp::assimp fmt::fmt)
drnsim_add_test(scene_gltf_test
  SOURCES gltf_export_test.cc
  DEPS drnsim::scene assimp::assimp)
# Gazebo SDF worlds (geometry.sdf_world); writes its worlds under the test's temporary folder.
drnsim_add_test(scene_sdf_test
  SOURCES sdf_import_test.cc import_report_test.cc
  DEPS drnsim::scene fmt::fmt)
