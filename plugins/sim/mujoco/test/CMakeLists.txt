add_executable(sim_mujoco_plugin_test mujoco_sim_test.cc)
target_link_libraries(sim_mujoco_plugin_test PRIVATE
  ssg::framework ssg::msgs ssg::perception ssg::test_support GTest::gtest_main)
target_compile_definitions(sim_mujoco_plugin_test PRIVATE
  SSG_SIM_PLUGIN="$<TARGET_FILE:ssg_plugin_sim_mujoco>"
  SSG_THESIS_OBJECTS="${PROJECT_SOURCE_DIR}/data/objects/thesis.yaml"
  SSG_SCENES_DIR="${PROJECT_SOURCE_DIR}/data/scenes")
add_dependencies(sim_mujoco_plugin_test ssg_plugin_sim_mujoco)
gtest_discover_tests(sim_mujoco_plugin_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS sim)

# The snapshot caster against mj_ray (links MuJoCo and the world directly).
add_executable(sim_mujoco_snapshot_caster_test mujoco_snapshot_caster_test.cc)
target_link_libraries(sim_mujoco_snapshot_caster_test PRIVATE
  ssg::sim_snapshot_caster ssg::sim mujoco::mujoco GTest::gtest_main)
target_compile_options(sim_mujoco_snapshot_caster_test PRIVATE -Wall -Wextra)
target_compile_definitions(sim_mujoco_snapshot_caster_test PRIVATE
  SSG_THESIS_OBJECTS="${PROJECT_SOURCE_DIR}/data/objects/thesis.yaml"
  SSG_THREE_OBJECTS="${PROJECT_SOURCE_DIR}/data/scenes/three_objects.yaml")
gtest_discover_tests(sim_mujoco_snapshot_caster_test DISCOVERY_TIMEOUT 30
  PROPERTIES TIMEOUT 60 LABELS sim)

# The shipped deployment: validates, and runs (the simulator alone drives its clock;
# the segmenter and the logger in the same sim-clock process end the run).
add_test(NAME deployment_valid_sim_world
  COMMAND ssg validate ${PROJECT_SOURCE_DIR}/deployments/sim_world.yaml
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME deployment_run_sim_world
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_sim_world_test.sh $<TARGET_FILE:ssg>
          ${PROJECT_SOURCE_DIR}/deployments/sim_world.yaml
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(deployment_valid_sim_world deployment_run_sim_world PROPERTIES
  TIMEOUT 120 LABELS sim)

# World::RenderRgb's kept render context (EGL offscreen; skipped without a display).
add_executable(sim_render_cache_test render_cache_test.cc)
target_link_libraries(sim_render_cache_test PRIVATE ssg::sim GTest::gtest_main)
target_compile_options(sim_render_cache_test PRIVATE -Wall -Wextra)
target_compile_definitions(sim_render_cache_test PRIVATE
  SSG_THESIS_OBJECTS="${PROJECT_SOURCE_DIR}/data/objects/thesis.yaml"
  SSG_SCENES_DIR="${PROJECT_SOURCE_DIR}/data/scenes")
gtest_discover_tests(sim_render_cache_test DISCOVERY_TIMEOUT 30
  PROPERTIES TIMEOUT 60 LABELS sim)
