# ssg.controller.hybrid_force_velocity: the arm controller (thesis section 3.3.3): the
# ports of ssg::control_arm's phase machine.
ssg_add_plugin(controller_hybrid_force_velocity
  SOURCES hybrid_force_velocity_component.cc
  LIBRARIES ssg::msgs ssg::control_arm)
target_compile_options(ssg_plugin_controller_hybrid_force_velocity PRIVATE -Wall -Wextra)
# ssg::arm and ssg::control are static: keep their symbols inside the .so, so that only
# the plugin entry point is exported (another plugin linking them cannot clash).
target_link_options(ssg_plugin_controller_hybrid_force_velocity PRIVATE -Wl,--exclude-libs,ALL)

if(SSG_BUILD_TESTS)
  add_subdirectory(test)
endif()
