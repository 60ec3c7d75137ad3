# Pure tests of the plugin's own helpers (compiled in, no DDS).
add_executable(controller_hfv_helpers_test
  trajectory_follower_test.cc sensor_tool_test.cc
  ../trajectory_follower.cc ../sensor_tool.cc)
target_include_directories(controller_hfv_helpers_test PRIVATE ..)
target_link_libraries(controller_hfv_helpers_test PRIVATE
  ssg::control ssg::arm urdfdom::urdfdom_model fmt::fmt GTest::gtest_main)
target_compile_options(controller_hfv_helpers_test PRIVATE -Wall -Wextra)
target_compile_definitions(controller_hfv_helpers_test PRIVATE
  SSG_CONTROLLER_TEST_URDF="${PROJECT_SOURCE_DIR}/plugins/lib/arm/urdf/iiwa7_ssg.urdf")
gtest_discover_tests(controller_hfv_helpers_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# The plugin loaded from its real .so, driven over DDS on a private domain.
add_executable(controller_hfv_plugin_test hybrid_force_velocity_component_test.cc ../sensor_tool.cc)
target_include_directories(controller_hfv_plugin_test PRIVATE ..)
target_link_libraries(controller_hfv_plugin_test PRIVATE
  ssg::framework ssg::msgs ssg::control ssg::arm ssg::test_support urdfdom::urdfdom_model
  GTest::gtest_main)
target_compile_options(controller_hfv_plugin_test PRIVATE -Wall -Wextra)
target_compile_definitions(controller_hfv_plugin_test PRIVATE
  SSG_CONTROLLER_PLUGIN="$<TARGET_FILE:ssg_plugin_controller_hybrid_force_velocity>"
  SSG_CONTROLLER_TEST_URDF="${PROJECT_SOURCE_DIR}/plugins/lib/arm/urdf/iiwa7_ssg.urdf")
add_dependencies(controller_hfv_plugin_test ssg_plugin_controller_hybrid_force_velocity)
gtest_discover_tests(controller_hfv_plugin_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
