ssg_add_plugin(pcd_replay SOURCES pcd_replay.cc LIBRARIES ssg::msgs ssg::perception)
if(SSG_BUILD_TESTS)
  add_subdirectory(test)
endif()
