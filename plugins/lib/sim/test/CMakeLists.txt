foreach(t world physics closure_tracking scoop_under_box)
  add_executable(sim_${t}_test ${t}_test.cc)
  # The tests read MuJoCo's state through World::raw_model()/raw_data().
  target_link_libraries(sim_${t}_test PRIVATE ssg::sim mujoco::mujoco GTest::gtest_main)
  target_compile_options(sim_${t}_test PRIVATE -Wall -Wextra)
  target_compile_definitions(sim_${t}_test PRIVATE
    SSG_SIM_TEST_CATALOG="${PROJECT_SOURCE_DIR}/data/objects/thesis.yaml"
    SSG_SIM_TEST_SCENE="${PROJECT_SOURCE_DIR}/data/scenes/three_objects.yaml")
  target_include_directories(sim_${t}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
  gtest_discover_tests(sim_${t}_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
endforeach()
