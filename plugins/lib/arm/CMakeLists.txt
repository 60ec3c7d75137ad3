# ssg::arm: the KUKA LBR iiwa 7 R800 with the Soft ScoopGripper (thesis section 3.3.2,
# appendix A.2): URDF, kinematics, IK, pre-grasp poses, FCL collision model, OMPL
# planner and time parameterization. Plain C++: no DDS. Eigen is in the public headers;
# urdfdom, FCL and OMPL are not (one private TU each, pimpl), so including ssg/arm does
# not pull Boost.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)

set(SSG_ARM_URDF_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/urdf/iiwa7_ssg.urdf)
# The tools find it at <exe>/../share/ssg/urdf, in the build tree as when installed.
configure_file(${SSG_ARM_URDF_SOURCE} ${PROJECT_BINARY_DIR}/share/ssg/urdf/iiwa7_ssg.urdf COPYONLY)
install(FILES ${SSG_ARM_URDF_SOURCE} DESTINATION ${CMAKE_INSTALL_DATADIR}/ssg/urdf)

add_library(ssg_arm STATIC
  src/robot_model.cc
  src/gripper_geometry.cc
  src/inverse_kinematics.cc
  src/pre_grasp.cc
  src/scene.cc
  src/grasp_planning.cc
  src/collision_world.cc
  src/motion_planner.cc
  src/time_parameterization.cc)
add_library(ssg::arm ALIAS ssg_arm)
target_include_directories(ssg_arm PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(ssg_arm SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_compile_features(ssg_arm PUBLIC cxx_std_17)
target_compile_options(ssg_arm PRIVATE -Wall -Wextra)
target_compile_definitions(ssg_arm PRIVATE SSG_ARM_SOURCE_URDF="${SSG_ARM_URDF_SOURCE}")
target_link_libraries(ssg_arm PUBLIC Eigen3::Eigen ssg::param_fields
  PRIVATE urdfdom::urdfdom_model fcl ${OMPL_LIBRARIES})
# Linked into the planner plugin's .so.
set_target_properties(ssg_arm PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The gripper's collision shapes take the hand model's numbers when it is built
# (gripper_geometry.cc is the one place that reads them).
if(TARGET ssg_hand)
  target_link_libraries(ssg_arm PUBLIC ssg::hand)
  target_compile_definitions(ssg_arm PRIVATE SSG_ARM_HAVE_HAND)
endif()

# Domain commands: `ssg plan`, `ssg ik`, `ssg fk` exec these from build/bin.
foreach(tool plan ik fk)
  ssg_add_tool(${tool} SOURCE tools/ssg_${tool}.cc
    LIBRARIES ssg::arm CLI11::CLI11 nlohmann_json::nlohmann_json)
endforeach()
if(TARGET ssg_hand)
  target_compile_definitions(ssg-plan PRIVATE SSG_ARM_HAVE_HAND)
endif()

if(SSG_BUILD_TESTS)
  add_subdirectory(test)
endif()
