add_subdirectory(ompl)
