# tests/tools - the DXC and Slang drivers (built by hlsl_compilers.cmake, included from the
# top-level CMakeLists.txt) and pdfsim_add_shader()'s own behaviour:
#   tools.dxc_and_slang_found        the pinned compilers are there (else: run install-deps.sh)
#   tools.{dxc,slang}_reports_errors a broken shader fails (exit 1) with file:line in the message
#   tools.{dxc,slang}_missing_library no library: exit 2 and a message naming install-deps.sh
#   tools.{dxc,slang}_depfile        the depfile lists the headers the shader included
#   tools.rejected_output_kept       spirv-val's rejection renames the file to <file>.rejected
#   tools.debug_info                 DEBUG_INFO maps SPIR-V instructions to source lines
#   tools.slang_opsource_copy        --opsource-unknown writes OpSource Unknown, spirv-val accepts it
set(_check "${CMAKE_CURRENT_SOURCE_DIR}/check_tools.cmake")
set(_data "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(_work "${CMAKE_CURRENT_BINARY_DIR}/work")

# The validation step of pdfsim_add_shader() runs without any compiler: always tested.
add_test(NAME tools.rejected_output_kept
    COMMAND "${CMAKE_COMMAND}" -DCASE=rejected "-DWORK=${_work}/rejected"
        "-DSHADERS_CMAKE=${PROJECT_SOURCE_DIR}/cmake/PdfsimShaders.cmake"
        "-DSPIRV_VAL=${PDFSIM_SPIRV_VAL}" -P "${_check}")
set_tests_properties(tools.rejected_output_kept PROPERTIES LABELS cpu)

if(NOT PDFSIM_DXC_SLANG)
    return()
endif()

add_test(NAME tools.dxc_and_slang_found
    COMMAND "${CMAKE_COMMAND}" -DCASE=found "-DMISSING=${PDFSIM_DXC_SLANG_MISSING}" -P "${_check}")
set_tests_properties(tools.dxc_and_slang_found PROPERTIES LABELS cpu)
if(PDFSIM_DXC_SLANG_MISSING)
    return()
endif()

set(_dxc_args -T cs_6_0 -E main -spirv -fspv-target-env=vulkan1.1 -HV 2021 "-I${PDFSIM_SHADER_INCLUDE_DIR}")
set(_slang_args -lang hlsl -target spirv -profile spirv_1_3 -entry main -stage compute
    "-I${PDFSIM_SHADER_INCLUDE_DIR}")
foreach(_tool dxc slang)
    if(_tool STREQUAL "dxc")
        set(_exe "$<TARGET_FILE:pdfsim_dxc>")
        set(_args ${_dxc_args})
        set(_o -Fo)
        set(_env PDFSIM_DXC_LIBRARY)
    else()
        set(_exe "$<TARGET_FILE:pdfsim_slangc>")
        set(_args ${_slang_args})
        set(_o -o)
        set(_env PDFSIM_SLANG_LIBRARY)
    endif()
    string(REPLACE ";" "|" _args_bar "${_args}")
    foreach(_case reports_errors missing_library depfile)
        add_test(NAME tools.${_tool}_${_case}
            COMMAND "${CMAKE_COMMAND}" -DCASE=${_case} "-DTOOL=${_exe}" "-DARGS=${_args_bar}"
                "-DOUT_FLAG=${_o}" "-DLIB_ENV=${_env}" "-DDATA=${_data}" "-DWORK=${_work}/${_tool}_${_case}"
                -P "${_check}")
        set_tests_properties(tools.${_tool}_${_case} PROPERTIES LABELS cpu)
    endforeach()
endforeach()

add_test(NAME tools.slang_opsource_copy
    COMMAND "${CMAKE_COMMAND}" -DCASE=opsource "-DTOOL=$<TARGET_FILE:pdfsim_slangc>"
        "-DARGS=${_slang_args}" "-DDATA=${_data}" "-DWORK=${_work}/opsource"
        "-DSPIRV_VAL=${PDFSIM_SPIRV_VAL}" -P "${_check}")
set_tests_properties(tools.slang_opsource_copy PROPERTIES LABELS cpu)

# DEBUG_INFO through every compiler; the test reads the line information back.
pdfsim_add_shader(pdfsim_tools_debug_info SOURCE data/debug_info.hlsl LANG HLSL STAGE comp
    OUTPUT spv/debug_info.spv COMPILERS ${PDFSIM_HLSL_COMPILERS} DEBUG_INFO)
find_program(PDFSIM_SPIRV_DIS spirv-dis REQUIRED)
add_test(NAME tools.debug_info
    COMMAND "${CMAKE_COMMAND}" -DCASE=debug_info "-DSPIRV_DIS=${PDFSIM_SPIRV_DIS}"
        "-DSLANG_TOOL=$<TARGET_FILE:pdfsim_slangc>"
        "-DFILES=$<JOIN:$<TARGET_PROPERTY:pdfsim_tools_debug_info,PDFSIM_OUTPUT_FILES>,|>"
        -P "${_check}")
set_tests_properties(tools.debug_info PROPERTIES LABELS cpu)
