# Shared libraries of the plugins: math and models with no transport in them.
add_subdirectory(hand)
add_subdirectory(perception)
add_subdirectory(arm)
add_subdirectory(arm_msgs)
add_subdirectory(control)
add_subdirectory(gripper)
add_subdirectory(sim)
add_subdirectory(task)
