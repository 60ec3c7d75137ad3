# ssg::sim: the cell in MuJoCo 2.2.2 (Debian's libmujoco-dev): the iiwa with its wrist
# F/T sensor, the Soft ScoopGripper, the table and the objects (docs/sim.md). Plain
# C++: no DDS (the plugin ssg.sim.mujoco wraps it). mujoco.h stays out of the public
# header.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(mujoco REQUIRED)

set(_ssg_sim_sources
  src/world.cc
  src/mjcf_builder.cc
  src/tendon_servo.cc
  src/mujoco_ray_caster.cc
  src/box_box_guard.cc
  src/closure_tracking.cc)
# Offscreen rendering (World::RenderRgb) and PNG output come with their own sources.
set(_ssg_sim_render OFF)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/render.cc AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/png.cc)
  set(_ssg_sim_render ON)
  list(APPEND _ssg_sim_sources src/render.cc src/png.cc)
endif()

ssg_add_library(sim SOURCES ${_ssg_sim_sources}
  PUBLIC Eigen3::Eigen ssg::arm ssg::hand ssg::perception ssg::gripper
  PRIVATE mujoco::mujoco)
if(_ssg_sim_render)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  find_package(PNG REQUIRED)
  target_link_libraries(ssg_sim PRIVATE OpenGL::EGL OpenGL::OpenGL PNG::PNG)
endif()

if(SSG_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()
