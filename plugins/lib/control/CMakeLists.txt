# ssg::control: the control laws of thesis section 3.3.3 (force schedule, external
# wrench compensation, hybrid force-velocity law, damped least squares, safety monitor).
# Plain C++ and Eigen: no DDS, no arm model. ssg::control_arm (below) runs them on the
# arm for the controller plugin.
find_package(Eigen3 REQUIRED NO_MODULE)

ssg_add_library(control
  SOURCES src/force_schedule.cc src/wrench_compensation.cc src/hybrid_force_velocity.cc
          src/damped_least_squares.cc src/safety_monitor.cc
  PUBLIC Eigen3::Eigen ssg::param_fields)

# ssg::control_arm: the arm controller's phase machine (trajectories and the grasp of
# section 3.3.3) on the iiwa's model, the trajectory follower and the F/T sensor's tool
# read from the URDF. A target of its own so that the laws above stay free of any arm
# model; it links ssg::arm the way ssg::task does (ssg/control/arm_controller.h says
# why it is not an injected kinematics interface). Still no DDS: the plugin
# ssg.controller.hybrid_force_velocity wires it to the bus.
find_package(urdfdom REQUIRED)
ssg_add_library(control_arm
  SOURCES src/arm_controller.cc src/trajectory_follower.cc src/sensor_tool.cc
  PUBLIC ssg::control ssg::arm
  PRIVATE fmt::fmt urdfdom::urdfdom_model)

if(SSG_BUILD_TESTS)
  ssg_add_gtests(control
    TESTS force_schedule wrench_compensation hybrid_force_velocity damped_least_squares
          safety_monitor
    LIBRARIES ssg::control)

  # The phase machine, the follower and the sensor's tool, without DDS: a fake arm in
  # plain C++ (test/fake_arm_plant.h, also the plugin test's arm).
  add_library(ssg_control_fake_arm INTERFACE)
  add_library(ssg::control_fake_arm ALIAS ssg_control_fake_arm)
  target_include_directories(ssg_control_fake_arm INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(ssg_control_fake_arm INTERFACE ssg::control_arm)
  ssg_add_gtests(control
    TESTS arm_controller trajectory_follower sensor_tool
    LIBRARIES ssg::control_arm ssg::control_fake_arm fmt::fmt
    DEFINITIONS SSG_CONTROL_TEST_URDF="${PROJECT_SOURCE_DIR}/plugins/lib/arm/urdf/iiwa7_ssg.urdf")
endif()
