# Message types, generated from IDL by Cyclone's idlc (C API).
# ssg/core.idl is framework-only (Header, Clock, Blob) and is compiled into
# ssg::framework; ssg/msgs.idl is the grasping pipeline's message set (ssg::msgs).
set(SSG_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen CACHE INTERNAL "")
set(SSG_IDL_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
find_program(SSG_IDLC idlc REQUIRED)

function(ssg_idl_generate out_var)
  set(outputs)
  foreach(rel ${ARGN})
    get_filename_component(dir ${rel} DIRECTORY)
    get_filename_component(stem ${rel} NAME_WE)
    set(c ${SSG_IDL_GEN_DIR}/${dir}/${stem}.c)
    set(h ${SSG_IDL_GEN_DIR}/${dir}/${stem}.h)
    add_custom_command(OUTPUT ${c} ${h}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${SSG_IDL_GEN_DIR}
      COMMAND ${SSG_IDLC} -I ${SSG_IDL_SOURCE_DIR} -b ${SSG_IDL_SOURCE_DIR}
              -o ${SSG_IDL_GEN_DIR} ${SSG_IDL_SOURCE_DIR}/${rel}
      DEPENDS ${SSG_IDL_SOURCE_DIR}/${rel}
      COMMENT "idlc ${rel}"
      VERBATIM)
    list(APPEND outputs ${c} ${h})
  endforeach()
  set(${out_var} ${outputs} PARENT_SCOPE)
endfunction()

# ssg/core.idl is generated in framework/CMakeLists.txt (custom command outputs are
# only buildable by targets of the directory that declares them).
ssg_idl_generate(msgs_sources ssg/msgs.idl)

add_library(ssg_msgs SHARED ${msgs_sources} src/msgs_json.cc src/msgs_types.cc)
add_library(ssg::msgs ALIAS ssg_msgs)
target_include_directories(ssg_msgs PUBLIC
  $<BUILD_INTERFACE:${SSG_IDL_GEN_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ssg_msgs PUBLIC ssg::framework PRIVATE nlohmann_json::nlohmann_json)
target_compile_features(ssg_msgs PUBLIC cxx_std_17)
set_target_properties(ssg_msgs PROPERTIES EXPORT_NAME msgs OUTPUT_NAME ssg_msgs)

install(TARGETS ssg_msgs EXPORT ssgTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ssg/core.idl ssg/msgs.idl DESTINATION ${CMAKE_INSTALL_DATADIR}/ssg/idl/ssg)
install(FILES ${SSG_IDL_GEN_DIR}/ssg/core.h ${SSG_IDL_GEN_DIR}/ssg/msgs.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ssg)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
