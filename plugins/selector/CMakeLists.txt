# Configuration selectors (PluginKind::kConfigSelector): thin plugins around ssg::hand.
add_subdirectory(thesis)
add_subdirectory(closure_signature)
