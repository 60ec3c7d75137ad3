add_executable(ompl_planner_plugin_test ompl_planner_plugin_test.cc)
target_link_libraries(ompl_planner_plugin_test PRIVATE ssg::framework ssg::msgs ssg::arm
  ssg::test_support GTest::gtest_main)
target_compile_definitions(ompl_planner_plugin_test PRIVATE
  SSG_OMPL_PLUGIN="$<TARGET_FILE:ssg_plugin_ompl>")
add_dependencies(ompl_planner_plugin_test ssg_plugin_ompl)
gtest_discover_tests(ompl_planner_plugin_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
