ssg_add_plugin(object_logger SOURCES object_logger.cc LIBRARIES ssg::msgs Eigen3::Eigen)
