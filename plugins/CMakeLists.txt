add_subdirectory(util)
add_subdirectory(lib)
add_subdirectory(sensor)
add_subdirectory(segmenter)
