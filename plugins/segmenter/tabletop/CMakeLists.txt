ssg_add_plugin(tabletop SOURCES tabletop_segmenter_component.cc LIBRARIES ssg::msgs ssg::perception)
if(SSG_BUILD_TESTS)
  add_subdirectory(test)
endif()
