# ssg::arm gives the self-filter the arm's links and gripper at the current joint state;
# ssg::perception stays free of it (the plugin converts the shapes).
ssg_add_plugin(tabletop SOURCES tabletop_segmenter_component.cc arm_robot_shapes.cc
  LIBRARIES ssg::msgs ssg::perception ssg::arm)
# ssg::arm is static: keep its symbols inside the .so, so that only the plugin entry
# point is exported (the planner plugin links it too; the two cannot clash).
target_link_options(ssg_plugin_tabletop PRIVATE -Wl,--exclude-libs,ALL)
if(SSG_BUILD_TESTS)
  add_subdirectory(test)
endif()
