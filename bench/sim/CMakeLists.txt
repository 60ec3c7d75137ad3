# Depth frames of the simulated cell (mj_ray per pixel against the snapshot caster) and
# World::RenderRgb: see README.md.
if(NOT TARGET ssg::sim_snapshot_caster)
  return()
endif()
add_executable(ssg_sim_bench sim_bench.cc)
target_link_libraries(ssg_sim_bench PRIVATE
  ssg::sim ssg::sim_snapshot_caster ssg::perception benchmark::benchmark)
target_compile_options(ssg_sim_bench PRIVATE -Wall -Wextra)
target_compile_definitions(ssg_sim_bench PRIVATE
  SSG_THESIS_OBJECTS="${PROJECT_SOURCE_DIR}/data/objects/thesis.yaml"
  SSG_THREE_OBJECTS="${PROJECT_SOURCE_DIR}/data/scenes/three_objects.yaml")
