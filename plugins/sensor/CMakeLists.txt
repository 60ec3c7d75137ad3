add_subdirectory(sim_depth)
add_subdirectory(pcd_replay)
