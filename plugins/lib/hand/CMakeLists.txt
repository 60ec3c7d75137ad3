# ssg::hand: the Soft ScoopGripper model and the grasp analysis of thesis chapter 3
# (hand model, closing motion, grasp matrix and GII, closure signature, selectors).
# Plain C++: no DDS. Eigen is in the public headers; Ceres is not (one private TU).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)

ssg_add_library(hand
  SOURCES src/hand_model.cc src/closure_signature.cc src/ceres_fits.cc src/grasp_matrix.cc
          src/grasp_analysis.cc src/config_selector.cc
  PUBLIC Eigen3::Eigen ssg::param_fields
  PRIVATE Ceres::ceres)

# Domain commands: `ssg cs`, `ssg gii`, `ssg select` exec these from build/bin.
foreach(tool cs gii select)
  ssg_add_tool(${tool} SOURCE tools/ssg_${tool}.cc
    LIBRARIES ssg::hand CLI11::CLI11 nlohmann_json::nlohmann_json)
endforeach()

if(SSG_BUILD_TESTS)
  ssg_add_gtests(hand
    TESTS hand_model closure_signature grasp_matrix grasp_analysis config_selector
    LIBRARIES ssg::hand)
  # The CLIs' refusals of bad input are part of their contract.
  add_test(NAME hand_cli_rejects_w_greater_than_l
    COMMAND ssg-select --box 0.2,0.1,0.1)
  add_test(NAME hand_cli_rejects_nan
    COMMAND ssg-select --box nan,0.1,0.1)
  add_test(NAME hand_cli_rejects_unknown_config COMMAND ssg-cs --config C4)
  set_tests_properties(hand_cli_rejects_w_greater_than_l hand_cli_rejects_nan
    hand_cli_rejects_unknown_config PROPERTIES WILL_FAIL TRUE)
  add_test(NAME hand_cli_cs_json COMMAND ssg-cs --config C3 --json)
  set_tests_properties(hand_cli_cs_json PROPERTIES PASS_REGULAR_EXPRESSION "\"v_cs\"")
endif()
