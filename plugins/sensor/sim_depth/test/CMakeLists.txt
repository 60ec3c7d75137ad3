add_executable(sim_depth_test sim_depth_test.cc)
target_link_libraries(sim_depth_test PRIVATE ssg::framework ssg::msgs ssg::perception ssg::test_support GTest::gtest_main)
target_compile_definitions(sim_depth_test PRIVATE
  SSG_SIM_DEPTH_PLUGIN="$<TARGET_FILE:ssg_plugin_sim_depth>"
  SSG_THESIS_OBJECTS="${PROJECT_SOURCE_DIR}/data/objects/thesis.yaml"
  SSG_SCENES_DIR="${PROJECT_SOURCE_DIR}/data/scenes")
add_dependencies(sim_depth_test ssg_plugin_sim_depth)
gtest_discover_tests(sim_depth_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS perception)
