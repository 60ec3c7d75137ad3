ssg_add_plugin(trial_recorder SOURCES trial_recorder.cc LIBRARIES ssg::msgs Eigen3::Eigen)
