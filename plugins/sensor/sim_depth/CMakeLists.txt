ssg_add_plugin(sim_depth SOURCES sim_depth_camera.cc LIBRARIES ssg::msgs ssg::perception)
if(SSG_BUILD_TESTS)
  add_subdirectory(test)
endif()
