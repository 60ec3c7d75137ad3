# Planning benchmark of ssg::arm against a default OMPL + FCL setup: see README.md.
add_executable(ssg_arm_planning_bench arm_planning_bench.cc)
target_link_libraries(ssg_arm_planning_bench PRIVATE ssg::arm benchmark::benchmark)
target_compile_options(ssg_arm_planning_bench PRIVATE -Wall -Wextra)
target_compile_definitions(ssg_arm_planning_bench PRIVATE
  SSG_ARM_BENCH_URDF="${PROJECT_SOURCE_DIR}/plugins/lib/arm/urdf/iiwa7_ssg.urdf")
