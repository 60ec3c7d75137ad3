add_subdirectory(mujoco)
