# cmake -DGLSLANG=<glslangValidator> -DLANG=GLSL|HLSL -DSOURCE=<stage shader>
#       -DINCLUDE_DIRS=<dir>|<dir> -DFUNCTION=<bridge function> -DWORK_DIR=<dir>
#       -P expect_missing_body.cmake
# 1. Compiles SOURCE with every bridge body: must succeed (a control, so that step 2 cannot pass
#    for an unrelated reason such as a wrong include path).
# 2. Compiles it again with -DPDFSIM_TEST_OMIT_<FUNCTION>, which leaves that body out
#    (minimal_bridge_bodies.h): must fail, and glslang's message must say that no body was found
#    for FUNCTION.
foreach(_v GLSLANG LANG SOURCE INCLUDE_DIRS FUNCTION WORK_DIR)
    if(NOT DEFINED ${_v} OR "${${_v}}" STREQUAL "")
        message(FATAL_ERROR "expect_missing_body.cmake: -D${_v}=... is required")
    endif()
endforeach()
file(MAKE_DIRECTORY "${WORK_DIR}")
string(REPLACE "|" ";" _dirs "${INCLUDE_DIRS}")
set(_args "")
if(LANG STREQUAL "HLSL")
    list(APPEND _args -D -V -S comp -e main --target-env vulkan1.1)
else()
    list(APPEND _args -V -S comp --target-env vulkan1.2)
endif()
foreach(_d IN LISTS _dirs)
    list(APPEND _args "-I${_d}")
endforeach()

execute_process(
    COMMAND "${GLSLANG}" ${_args} -o "${WORK_DIR}/${LANG}_${FUNCTION}_control.spv" "${SOURCE}"
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "control compile of ${SOURCE} with every bridge body failed (${_rc}):\n${_out}")
endif()

execute_process(
    COMMAND "${GLSLANG}" ${_args} "-DPDFSIM_TEST_OMIT_${FUNCTION}=1"
            -o "${WORK_DIR}/${LANG}_${FUNCTION}_omitted.spv" "${SOURCE}"
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
message(STATUS "glslang output without the body of ${FUNCTION}:\n${_out}")
if(_rc EQUAL 0)
    message(FATAL_ERROR "${LANG}: the stage shader compiled without a body for ${FUNCTION}")
endif()
# glslang: "ERROR: Linking compute stage: No function definition (body) found: \n    <name>(<mangled args>"
if(NOT _out MATCHES "No function definition \\(body\\) found:[ \t\r\n]*${FUNCTION}\\(")
    message(FATAL_ERROR "${LANG}: the compile failed, but the message does not name ${FUNCTION} as the function without a body:\n${_out}")
endif()
message(STATUS "${LANG}: missing body of ${FUNCTION} reported as expected")
