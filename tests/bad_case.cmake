# hdi convert on a TOML case with a value missing its unit, and with an output name of no known form: a clean
# error naming the file, the line and the key, and a non-zero exit code.
set(dir ${WORK}/convert_bad)
file(MAKE_DIRECTORY ${dir})
file(READ ${SRC}/case.toml text)
string(REPLACE "hm = \"5 nm\"" "hm = 5" text "${text}")
file(WRITE ${dir}/bad.toml "${text}")
execute_process(COMMAND ${HDI} convert ${dir}/bad.toml ${dir}/run.dat RESULT_VARIABLE rc ERROR_VARIABLE err
                OUTPUT_VARIABLE out)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "expected exit code 1, got ${rc}: ${out}${err}")
endif()
if(NOT err MATCHES "bad.toml:22: field 'initial_attitude.hm': a number without a unit; expected a length")
  message(FATAL_ERROR "unexpected message: ${err}")
endif()
execute_process(COMMAND ${HDI} convert ${SRC}/case.toml ${dir}/case.txt RESULT_VARIABLE rc ERROR_VARIABLE err
                OUTPUT_VARIABLE out)
if(rc EQUAL 0 OR NOT err MATCHES "cannot tell the output form")
  message(FATAL_ERROR "expected a refusal of case.txt, got exit code ${rc}: ${out}${err}")
endif()
