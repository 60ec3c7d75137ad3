# ssg/msgs/views.h (the typed views of message sequences) needs Eigen.
find_package(Eigen3 REQUIRED NO_MODULE)
add_subdirectory(sequence_source)
add_subdirectory(sequence_checker)
add_subdirectory(relay)
add_subdirectory(object_logger)
add_subdirectory(trial_recorder)
