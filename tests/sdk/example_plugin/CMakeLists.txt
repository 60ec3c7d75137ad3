# An out-of-tree plugin, built against an installed scoopgrasp: what a lab writes
# for its own hardware. See docs/plugins.md.
cmake_minimum_required(VERSION 3.22)
project(lab_plugins LANGUAGES C CXX)
find_package(ssg REQUIRED)
ssg_add_plugin(lab_counter SOURCES lab_counter.cc)
