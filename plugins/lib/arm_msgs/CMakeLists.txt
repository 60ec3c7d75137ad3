# ssg::arm_msgs: ssg::arm's trajectories as ssg::msgs messages, for the plugins that
# send them (planner, task). A bridge between a plain library and the message types;
# the arm library itself stays free of them.
ssg_add_library(arm_msgs SOURCES src/joint_trajectory_msg.cc
  PUBLIC ssg::arm ssg::msgs
  PRIVATE ssg::framework)
