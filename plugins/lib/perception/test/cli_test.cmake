# Renders a scene with ssg-scene, segments it with ssg-segment --json and checks that
# each of the three objects was found.
execute_process(COMMAND ${SCENE} render --objects ${OBJECTS} --scene ${SCENE_FILE} --out ${OUT}
                        --seed 3 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ssg-scene failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${SEGMENT} --pcd ${OUT} --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE json ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ssg-segment failed (${rc}): ${json} ${err}")
endif()
string(JSON n LENGTH "${json}" objects)
if(NOT n EQUAL 3)
  message(FATAL_ERROR "expected 3 objects, got ${n}: ${json}")
endif()
string(JSON size_len LENGTH "${json}" objects 0 size)
if(NOT size_len EQUAL 3)
  message(FATAL_ERROR "size must be [w, l, h]: ${json}")
endif()
execute_process(COMMAND ${SEGMENT} --pcd ${OUT}.missing RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "cannot open")
  message(FATAL_ERROR "a missing file must fail with a clear message, got ${rc}: ${err}")
endif()
