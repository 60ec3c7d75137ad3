ssg_add_plugin(relay SOURCES relay.cc)
