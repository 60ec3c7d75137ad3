# ssg::gripper: the Soft ScoopGripper's hand control of thesis section 3.3.4 (the
# Fig. 3.20 state machine) over an abstract motor backend. Plain C++: no DDS.
add_library(ssg_gripper STATIC
  src/motor_backend.cc
  src/ideal_servo_backend.cc
  src/gripper_state_machine.cc)
add_library(ssg::gripper ALIAS ssg_gripper)
target_include_directories(ssg_gripper PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(ssg_gripper PUBLIC cxx_std_17)
target_compile_options(ssg_gripper PRIVATE -Wall -Wextra)
set_target_properties(ssg_gripper PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ssg_gripper PUBLIC ssg::param_fields)

if(SSG_BUILD_TESTS)
  foreach(t ideal_servo_backend gripper_state_machine)
    add_executable(gripper_${t}_test test/${t}_test.cc)
    target_link_libraries(gripper_${t}_test PRIVATE ssg::gripper GTest::gtest_main)
    target_compile_options(gripper_${t}_test PRIVATE -Wall -Wextra)
    gtest_discover_tests(gripper_${t}_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
  endforeach()
endif()
