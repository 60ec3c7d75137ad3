ssg_add_plugin(ompl SOURCES ompl_planner.cc LIBRARIES ssg::msgs ssg::arm ssg::arm_msgs)
# ssg::arm is static: keep its symbols inside the .so, so that only the plugin entry
# point is exported (a second plugin linking it cannot clash).
target_link_options(ssg_plugin_ompl PRIVATE -Wl,--exclude-libs,ALL)
if(SSG_BUILD_TESTS)
  add_subdirectory(test)
endif()
