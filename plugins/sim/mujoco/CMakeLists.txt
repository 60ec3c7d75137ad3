# The snapshot caster is a small static library of its own so that the tests and the
# benchmark can use it: the plugin exports its entry symbol only.
find_package(mujoco REQUIRED)
add_library(ssg_sim_snapshot_caster STATIC mujoco_snapshot_caster.cc)
add_library(ssg::sim_snapshot_caster ALIAS ssg_sim_snapshot_caster)
target_include_directories(ssg_sim_snapshot_caster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(ssg_sim_snapshot_caster PUBLIC cxx_std_17)
target_compile_options(ssg_sim_snapshot_caster PRIVATE -Wall -Wextra)
target_link_libraries(ssg_sim_snapshot_caster PUBLIC ssg::perception PRIVATE mujoco::mujoco)
set_target_properties(ssg_sim_snapshot_caster PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

ssg_add_plugin(sim_mujoco
  SOURCES mujoco_sim.cc
  LIBRARIES ssg::sim ssg::sim_snapshot_caster ssg::msgs ssg::perception ssg::arm ssg::hand)
if(SSG_BUILD_TESTS)
  add_subdirectory(test)
endif()
