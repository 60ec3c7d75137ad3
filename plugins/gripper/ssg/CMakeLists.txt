ssg_add_plugin(gripper_ssg
  SOURCES ssg_gripper_component.cc topic_servo_backend.cc
  LIBRARIES ssg::gripper ssg::msgs)

if(SSG_BUILD_TESTS)
  add_executable(gripper_ssg_plugin_test test/ssg_gripper_component_test.cc)
  target_link_libraries(gripper_ssg_plugin_test PRIVATE
    ssg::framework ssg::msgs ssg::gripper ssg::test_support GTest::gtest_main)
  target_compile_definitions(gripper_ssg_plugin_test PRIVATE
    SSG_GRIPPER_PLUGIN="$<TARGET_FILE:ssg_plugin_gripper_ssg>")
  add_dependencies(gripper_ssg_plugin_test ssg_plugin_gripper_ssg)
  gtest_discover_tests(gripper_ssg_plugin_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
endif()
