# ssg::experiment: the grasp trials of thesis chapter 4 and section 5.1 (placements in a
# reachable region, the trial log, the summary of eq. 4.2.1, the report with its SVG
# figures) and `ssg experiment`, which runs `ssg grasp` per trial (docs/results.md).
# Plain C++: no DDS in it (the trials are child processes).
add_library(ssg_experiment STATIC
  src/placement_sampler.cc
  src/trial_log.cc
  src/summary.cc
  src/thesis_results.cc
  src/trial_runner.cc
  src/report.cc)
add_library(ssg::experiment ALIAS ssg_experiment)
target_include_directories(ssg_experiment PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(ssg_experiment PUBLIC cxx_std_17)
target_compile_options(ssg_experiment PRIVATE -Wall -Wextra)
target_link_libraries(ssg_experiment PUBLIC ssg::perception nlohmann_json::nlohmann_json
  PRIVATE ssg::arm ssg::hand)

# `ssg experiment` (git-style: ssg dispatches to ssg-experiment); it runs ssg-grasp from
# its own directory.
add_executable(ssg-experiment tools/ssg_experiment.cc)
target_link_libraries(ssg-experiment PRIVATE ssg::experiment CLI11::CLI11)
target_compile_options(ssg-experiment PRIVATE -Wall -Wextra)
target_compile_definitions(ssg-experiment PRIVATE SSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS ssg-experiment RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(SSG_BUILD_TESTS)
  add_subdirectory(test)
endif()
