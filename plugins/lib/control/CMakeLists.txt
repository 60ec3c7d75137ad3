# ssg::control: the control laws of thesis section 3.3.3 (force schedule, external
# wrench compensation, hybrid force-velocity law, damped least squares, safety monitor).
# Plain C++ and Eigen: no DDS, no arm model. The controller plugin feeds it.
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(ssg_control STATIC
  src/force_schedule.cc
  src/wrench_compensation.cc
  src/hybrid_force_velocity.cc
  src/damped_least_squares.cc
  src/safety_monitor.cc)
add_library(ssg::control ALIAS ssg_control)
target_include_directories(ssg_control PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(ssg_control PUBLIC cxx_std_17)
target_compile_options(ssg_control PRIVATE -Wall -Wextra)
set_target_properties(ssg_control PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ssg_control PUBLIC Eigen3::Eigen ssg::param_fields)

if(SSG_BUILD_TESTS)
  foreach(t force_schedule wrench_compensation hybrid_force_velocity damped_least_squares
            safety_monitor)
    add_executable(control_${t}_test test/${t}_test.cc)
    target_link_libraries(control_${t}_test PRIVATE ssg::control GTest::gtest_main)
    target_compile_options(control_${t}_test PRIVATE -Wall -Wextra)
    gtest_discover_tests(control_${t}_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
  endforeach()
endif()
