ssg_add_plugin(sequence_checker SOURCES sequence_checker.cc LIBRARIES ssg::msgs Eigen3::Eigen)
