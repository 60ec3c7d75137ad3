ssg_add_gtests(arm DIR .
  TESTS robot_model inverse_kinematics pre_grasp collision_world motion_planner grasp_planning
        time_parameterization
  LIBRARIES ssg::arm
  DEFINITIONS SSG_ARM_TEST_URDF="${PROJECT_SOURCE_DIR}/plugins/lib/arm/urdf/iiwa7_ssg.urdf")

# The CLIs' refusals of bad input are part of their contract.
add_test(NAME arm_cli_fk_rejects_nan COMMAND ssg-fk --joints 0,0,nan,0,0,0,0)
add_test(NAME arm_cli_fk_rejects_wrong_count COMMAND ssg-fk --joints 0,0,0)
add_test(NAME arm_cli_fk_rejects_out_of_limit COMMAND ssg-fk --joints 0,2.5,0,0,0,0,0)
add_test(NAME arm_cli_plan_rejects_bad_config COMMAND ssg-plan --object 0.6,0,0,0.05,0.1,0.05 --config C4)
add_test(NAME arm_cli_ik_rejects_unnormalized COMMAND ssg-ik --pose 0.5,0,0.5,0,0,0,0)
set_tests_properties(arm_cli_fk_rejects_nan arm_cli_fk_rejects_wrong_count
  arm_cli_fk_rejects_out_of_limit arm_cli_plan_rejects_bad_config arm_cli_ik_rejects_unnormalized
  PROPERTIES WILL_FAIL TRUE)
add_test(NAME arm_cli_fk_json COMMAND ssg-fk --joints 0,0,0,0,0,0,0 --json)
set_tests_properties(arm_cli_fk_json PROPERTIES PASS_REGULAR_EXPRESSION "\"hand\"")
add_test(NAME arm_cli_plan_json COMMAND ssg-plan --object 0.7,0.1,0.3,0.06,0.12,0.05 --json)
set_tests_properties(arm_cli_plan_json PROPERTIES PASS_REGULAR_EXPRESSION "\"success\": true")
