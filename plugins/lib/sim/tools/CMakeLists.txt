# `ssg sim` (git-style: ssg dispatches to ssg-sim). At -O1 like the other tools: the
# work is in ssg::sim and MuJoCo, the tool itself is CLI11 and JSON.
add_executable(ssg-sim ssg_sim.cc)
target_link_libraries(ssg-sim PRIVATE ssg::sim ssg::perception CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_compile_options(ssg-sim PRIVATE -O1)
install(TARGETS ssg-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(SSG_BUILD_TESTS)
  # JSON keys, the default layout, --view and --mjcf; every bad argument exits 2.
  add_test(NAME sim_cli
    COMMAND ${CMAKE_COMMAND}
      -DSIM=$<TARGET_FILE:ssg-sim>
      -DOBJECTS=${PROJECT_SOURCE_DIR}/data/objects/thesis.yaml
      -DSCENE_FILE=${PROJECT_SOURCE_DIR}/data/scenes/three_objects.yaml
      -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/sim_cli_test
      -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.cmake)
  set_tests_properties(sim_cli PROPERTIES TIMEOUT 120 LABELS sim)
endif()
