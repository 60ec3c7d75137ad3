add_subdirectory(tabletop)
