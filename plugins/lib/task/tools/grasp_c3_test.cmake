# A full simulated trial with a tall object: the red box (57 x 126 x 159 mm, 61 g) gets
# configuration C3 and must be lifted and held (issue 7: "one C2/C3 object that
# succeeds"). Inputs: GRASP (ssg-grasp), OBJECTS (the thesis catalog), DOMAIN.
execute_process(COMMAND ${GRASP} --objects ${OBJECTS} --object red_box --x 0.7 --y 0.0
                        --yaw 0.3 --seed 1 --json --domain ${DOMAIN}
                RESULT_VARIABLE rc OUTPUT_VARIABLE json ERROR_VARIABLE log TIMEOUT 150)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "C3 trial on red_box: exit code ${rc}, expected 0 (success): ${json}\n${log}")
endif()
string(JSON success GET "${json}" success)
string(JSON config GET "${json}" config)
string(JSON lifted GET "${json}" object_lifted_m)
string(JSON fingers GET "${json}" object_touches fingers)
string(JSON table GET "${json}" object_touches table)
string(JSON scoop GET "${json}" scoop)
if(NOT success OR NOT config STREQUAL "C3")
  message(FATAL_ERROR "C3 trial on red_box: success ${success}, config ${config}: ${json}")
endif()
# Carried to q_final: the box's centre ends more than 25 cm above where it stood, held by
# the fingers, on the scoop (eq. 4.2.1's "scoop used": the plate touches it at the end;
# with the scoop wound at 0.1 N*m, deployments/sim.yaml) and clear of the table.
if(lifted LESS 0.25 OR NOT fingers OR NOT scoop OR table)
  message(FATAL_ERROR "C3 trial on red_box: lifted ${lifted} m, fingers ${fingers}, "
                      "scoop ${scoop}, table ${table}: ${json}")
endif()
message(STATUS "C3 trial on red_box: success with the scoop, lifted ${lifted} m")
