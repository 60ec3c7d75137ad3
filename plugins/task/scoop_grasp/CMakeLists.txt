ssg_add_plugin(task_scoop_grasp SOURCES scoop_grasp_component.cc LIBRARIES ssg::msgs ssg::task ssg::arm_msgs)
# ssg::task and ssg::arm are static: keep their symbols inside the .so.
target_link_options(ssg_plugin_task_scoop_grasp PRIVATE -Wl,--exclude-libs,ALL)
if(SSG_BUILD_TESTS)
  add_executable(task_scoop_grasp_plugin_test test/scoop_grasp_component_test.cc)
  target_link_libraries(task_scoop_grasp_plugin_test PRIVATE
    ssg::framework ssg::msgs ssg::test_support GTest::gtest_main)
  target_compile_definitions(task_scoop_grasp_plugin_test PRIVATE
    SSG_TASK_PLUGIN="$<TARGET_FILE:ssg_plugin_task_scoop_grasp>")
  add_dependencies(task_scoop_grasp_plugin_test ssg_plugin_task_scoop_grasp)
  gtest_discover_tests(task_scoop_grasp_plugin_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

  # The component from its sources, without transport (ComponentHarness).
  add_executable(task_scoop_grasp_joint_states_test test/scoop_grasp_joint_states_test.cc
    scoop_grasp_component.cc)
  target_include_directories(task_scoop_grasp_joint_states_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(task_scoop_grasp_joint_states_test PRIVATE
    ssg::task ssg::arm_msgs ssg::framework ssg::msgs ssg::test_support GTest::gtest_main)
  gtest_discover_tests(task_scoop_grasp_joint_states_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
endif()
