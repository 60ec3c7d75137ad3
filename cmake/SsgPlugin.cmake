# ssg_add_plugin(<name> SOURCES <files...> [LIBRARIES <targets...>] [NO_INSTALL]
#                [OUTPUT_DIRECTORY <dir>])
#
# Builds a scoopgrasp plugin: always a SHARED library named ssg_plugin_<name>, with
# hidden visibility so that only the SSG_REGISTER_PLUGINS entry symbol is exported,
# placed where the plugin loader looks (<build>/lib/ssg/plugins) and installed to
# <prefix>/lib/ssg/plugins. Used in-tree and, through find_package(ssg), out of tree.
function(ssg_add_plugin name)
  cmake_parse_arguments(arg "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT arg_OUTPUT_DIRECTORY)
    set(arg_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib/ssg/plugins")
  endif()
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "ssg_add_plugin(${name}): SOURCES is required")
  endif()
  set(target ssg_plugin_${name})
  if(TARGET ${target})
    message(FATAL_ERROR "ssg_add_plugin(${name}): a plugin named '${name}' already exists")
  endif()
  add_library(${target} SHARED ${arg_SOURCES})
  target_link_libraries(${target} PRIVATE ssg::framework ${arg_LIBRARIES})
  target_compile_features(${target} PRIVATE cxx_std_17)
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/../.."
    LIBRARY_OUTPUT_DIRECTORY "${arg_OUTPUT_DIRECTORY}")
  if(NOT arg_NO_INSTALL)
    if(NOT DEFINED SSG_PLUGIN_INSTALL_DIR)
      set(SSG_PLUGIN_INSTALL_DIR lib/ssg/plugins)
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION ${SSG_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
