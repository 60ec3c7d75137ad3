add_executable(pcd_replay_test pcd_replay_test.cc)
target_link_libraries(pcd_replay_test PRIVATE ssg::framework ssg::msgs ssg::perception ssg::test_support GTest::gtest_main)
target_compile_definitions(pcd_replay_test PRIVATE
  SSG_PCD_REPLAY_PLUGIN="$<TARGET_FILE:ssg_plugin_pcd_replay>")
add_dependencies(pcd_replay_test ssg_plugin_pcd_replay)
gtest_discover_tests(pcd_replay_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS perception)
