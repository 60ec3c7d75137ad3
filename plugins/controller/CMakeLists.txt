# Controller plugins (PluginKind::kController): thin components around ssg::control.
add_subdirectory(hybrid_force_velocity)
