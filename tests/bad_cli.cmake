# Runs hdi with bad command-line values and an unknown option: each ends with exit status 2 and a message naming the
# option; --help still exits 0.

# expect_usage_error(<regex the message must match> <hdi arguments...>)
function(expect_usage_error pattern)
  execute_process(COMMAND ${HDI} ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 2 OR NOT "${err}${out}" MATCHES "${pattern}")
    message(FATAL_ERROR "hdi ${ARGN}: expected exit code 2 and a message matching '${pattern}', got ${rc}: ${err}${out}")
  endif()
endfunction()

expect_usage_error("--tolerance: expected a relative residual in \\(0, 1\\), found '-1'"
                   fly ${SRC} --out ${WORK}/bad_cli --tolerance -1)
expect_usage_error("--no-such-option" fly ${SRC} --no-such-option)
expect_usage_error("--attitude: expected three finite numbers"
                   fly ${SRC} --out ${WORK}/bad_cli --fixed-attitude --attitude nan 100 0)
foreach(bad "abc;5" "-5;5" "1;5" "5;1000001")
  expect_usage_error("--grid" geometry ${SRC}/rail.dat --no-files --grid ${bad})
endforeach()
expect_usage_error("--length: expected a size in mm, above 0 to 100, found '-1'"
                   geometry ${SRC}/rail.dat --no-files --length -1)

execute_process(COMMAND ${HDI} fly --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "--help: expected exit code 0, got ${rc}")
endif()
