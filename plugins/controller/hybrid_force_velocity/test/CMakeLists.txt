# The plugin loaded from its real .so, driven over DDS on a private domain. The phase
# machine's own tests, without DDS, are plugins/lib/control/test/arm_controller_test.cc.
add_executable(controller_hfv_plugin_test hybrid_force_velocity_component_test.cc)
target_link_libraries(controller_hfv_plugin_test PRIVATE
  ssg::framework ssg::msgs ssg::control_fake_arm ssg::test_support GTest::gtest_main)
target_compile_options(controller_hfv_plugin_test PRIVATE -Wall -Wextra)
target_compile_definitions(controller_hfv_plugin_test PRIVATE
  SSG_CONTROLLER_PLUGIN="$<TARGET_FILE:ssg_plugin_controller_hybrid_force_velocity>"
  SSG_CONTROL_TEST_URDF="${PROJECT_SOURCE_DIR}/plugins/lib/arm/urdf/iiwa7_ssg.urdf")
add_dependencies(controller_hfv_plugin_test ssg_plugin_controller_hybrid_force_velocity)
gtest_discover_tests(controller_hfv_plugin_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
