# ssg-grasp end to end: bad arguments exit 2 with a message; a trial in simulation on an
# object the arm cannot reach (too close to the base for a C1 pre-grasp: the banana, whose
# long footprint has one C1 axis; the cube there is approached along its other axis,
# docs/arm.md) ends, never hangs, with exit code 3, the JSON keys and a typed failure. Which one is not fixed:
# near the base the planner's IK sometimes finds a pre-grasp (no_ik otherwise) whose
# path the simulated arm cannot follow (controller_abort "blocked"), depending on the
# detection's noise and on when it arrives (docs/sim.md, "End to end").
function(expect_bad_args what)
  execute_process(COMMAND ${GRASP} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "${what}: exit code ${rc}, expected 2 (${out}${err})")
  endif()
  if(err STREQUAL "")
    message(FATAL_ERROR "${what}: no message on stderr")
  endif()
endfunction()

expect_bad_args("missing --objects" --object cbox)
expect_bad_args("unknown object" --objects ${OBJECTS} --object no_such_thing)
expect_bad_args("missing catalog" --objects ${OUT_DIR}/none.yaml --object cbox)
expect_bad_args("non-numeric x" --objects ${OBJECTS} --object cbox --x abc)
expect_bad_args("negative seed" --objects ${OBJECTS} --object cbox --seed -1)

execute_process(COMMAND ${GRASP} --objects ${OBJECTS} --object banana --x 0.25 --y 0.0
                        --seed 1 --json --domain ${DOMAIN}
                WORKING_DIRECTORY ${SOURCE_DIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE json ERROR_VARIABLE err)
if(NOT rc EQUAL 3)
  message(FATAL_ERROR "unreachable trial: exit code ${rc}, expected 3: ${json} ${err}")
endif()
foreach(key success scoop config failure attempts stage_times_s)
  string(JSON type ERROR_VARIABLE jerr TYPE "${json}" ${key})
  if(jerr)
    message(FATAL_ERROR "unreachable trial: no key '${key}' in ${json}")
  endif()
endforeach()
string(JSON success GET "${json}" success)
string(JSON failure GET "${json}" failure)
string(JSON attempts GET "${json}" attempts)
string(JSON config GET "${json}" config)
if(success OR NOT failure MATCHES "^(unreachable|no_ik|in_collision|controller_abort)$")
  message(FATAL_ERROR "unreachable trial: success ${success}, failure '${failure}': ${json}")
endif()
if(attempts LESS 1 OR attempts GREATER 3 OR NOT config STREQUAL "C1")
  message(FATAL_ERROR "unreachable trial: ${attempts} attempts (1-3 expected), config '${config}' (C1): ${json}")
endif()
foreach(stage perception selection planning execution)
  string(JSON t GET "${json}" stage_times_s ${stage})
  if(t LESS 0)
    message(FATAL_ERROR "stage time ${stage} = ${t} < 0: ${json}")
  endif()
endforeach()

# A C1 trial that succeeds: the 65 mm cube (300 g) scooped, held, lifted and carried to
# the final pose, resting on the scoop at the end.
execute_process(COMMAND ${GRASP} --objects ${OBJECTS} --object cbox --x 0.6 --y 0.0 --yaw 0.6
                        --seed 1 --json --domain ${DOMAIN}
                WORKING_DIRECTORY ${SOURCE_DIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE json ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "C1 trial on cbox: exit code ${rc}, expected 0 (success): ${json}")
endif()
string(JSON success GET "${json}" success)
string(JSON scoop GET "${json}" scoop)
string(JSON config GET "${json}" config)
string(JSON lifted GET "${json}" object_max_lift_m)
if(NOT success OR NOT scoop OR NOT config STREQUAL "C1")
  message(FATAL_ERROR "C1 trial on cbox: success ${success}, scoop ${scoop}, config ${config}: ${json}")
endif()
# Carried to q_final: the cube's centre ends far above the table (> 0.3 m of lift).
if(lifted LESS 0.3)
  message(FATAL_ERROR "C1 trial on cbox: the object rose only ${lifted} m: ${json}")
endif()
