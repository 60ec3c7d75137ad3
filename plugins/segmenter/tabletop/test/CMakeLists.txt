# arm_robot_shapes.cc is compiled in again: the plugin exports nothing but its entry point.
add_executable(tabletop_plugin_test tabletop_plugin_test.cc self_filter_plugin_test.cc
  arm_robot_shapes_test.cc ../arm_robot_shapes.cc)
target_include_directories(tabletop_plugin_test PRIVATE ..)
target_link_libraries(tabletop_plugin_test PRIVATE ssg::framework ssg::msgs ssg::perception ssg::arm ssg::test_support GTest::gtest_main)
target_compile_definitions(tabletop_plugin_test PRIVATE
  SSG_TABLETOP_PLUGIN="$<TARGET_FILE:ssg_plugin_tabletop>"
  SSG_SIM_DEPTH_PLUGIN="$<TARGET_FILE:ssg_plugin_sim_depth>"
  SSG_THESIS_OBJECTS="${PROJECT_SOURCE_DIR}/data/objects/thesis.yaml"
  SSG_SCENES_DIR="${PROJECT_SOURCE_DIR}/data/scenes")
add_dependencies(tabletop_plugin_test ssg_plugin_tabletop ssg_plugin_sim_depth)
gtest_discover_tests(tabletop_plugin_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS perception)
