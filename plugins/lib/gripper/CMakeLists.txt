# ssg::gripper: the Soft ScoopGripper's hand control of thesis section 3.3.4 (the
# Fig. 3.20 state machine) over an abstract motor backend. Plain C++: no DDS.
ssg_add_library(gripper
  SOURCES src/motor_backend.cc src/ideal_servo_backend.cc src/gripper_state_machine.cc
  PUBLIC ssg::param_fields)

if(SSG_BUILD_TESTS)
  ssg_add_gtests(gripper TESTS ideal_servo_backend gripper_state_machine LIBRARIES ssg::gripper)
endif()
