# Gripper plugins (PluginKind::kGripper): thin components around ssg::gripper.
add_subdirectory(ssg)
