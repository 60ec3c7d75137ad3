# ssg::arm_msgs: ssg::arm's trajectories as ssg::msgs messages, for the plugins that
# send them (planner, task). A bridge between a plain library and the message types;
# the arm library itself stays free of them.
add_library(ssg_arm_msgs STATIC src/joint_trajectory_msg.cc)
add_library(ssg::arm_msgs ALIAS ssg_arm_msgs)
target_include_directories(ssg_arm_msgs PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_options(ssg_arm_msgs PRIVATE -Wall -Wextra)
target_link_libraries(ssg_arm_msgs PUBLIC ssg::arm ssg::msgs PRIVATE ssg::framework)
set_target_properties(ssg_arm_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
