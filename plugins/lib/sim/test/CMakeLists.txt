ssg_add_gtests(sim DIR .
  TESTS world physics closure_tracking scoop_under_box
  LIBRARIES ssg::sim mujoco::mujoco
  DEFINITIONS SSG_SIM_TEST_CATALOG="${PROJECT_SOURCE_DIR}/data/objects/thesis.yaml"
              SSG_SIM_TEST_SCENE="${PROJECT_SOURCE_DIR}/data/scenes/three_objects.yaml")
foreach(t world physics closure_tracking scoop_under_box)
  target_include_directories(sim_${t}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
endforeach()
