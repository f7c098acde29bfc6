# docs/api.md is generated from the header comments; this fails when someone changed a header
# without regenerating it (scripts/gen_api_docs.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs.api_up_to_date
    COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/scripts/gen_api_docs.py" --check)
set_tests_properties(docs.api_up_to_date PROPERTIES LABELS cpu)

# The README's C++ example compiles (with the project's warnings) and prints what it says.
find_package(glm CONFIG REQUIRED)
get_target_property(_glm_inc glm::glm INTERFACE_INCLUDE_DIRECTORIES)
if(NOT _glm_inc)
    set(_glm_inc "")
endif()
add_test(NAME docs.readme_cpp_example
    COMMAND "${CMAKE_COMMAND}"
        "-DREADME=${PROJECT_SOURCE_DIR}/README.md"
        "-DCXX=${CMAKE_CXX_COMPILER}"
        "-DINCLUDES=${PROJECT_SOURCE_DIR}/include;${PROJECT_SOURCE_DIR}/shaders_include;${_glm_inc}"
        "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/readme"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cmake")
set_tests_properties(docs.readme_cpp_example PROPERTIES LABELS cpu)

# The README's HLSL example compiles (with toy bridge bodies appended) and validates, with
# glslang, DXC (SPIR-V and DXIL) and Slang (tests/tools/hlsl_compilers.cmake).
find_program(PDFSIM_GLSLANG_VALIDATOR NAMES glslangValidator glslang REQUIRED)
find_program(PDFSIM_SPIRV_VAL spirv-val REQUIRED)
set(_readme_dxc "")
set(_readme_slang "")
if(TARGET pdfsim_dxc AND TARGET pdfsim_slangc)
    set(_readme_dxc "$<TARGET_FILE:pdfsim_dxc>")
    set(_readme_slang "$<TARGET_FILE:pdfsim_slangc>")
endif()
set(_readme_require 0)
if(PDFSIM_DXC_SLANG)
    set(_readme_require 1)
endif()
add_test(NAME docs.readme_hlsl_example
    COMMAND "${CMAKE_COMMAND}"
        "-DREADME=${PROJECT_SOURCE_DIR}/README.md"
        "-DBODIES=${CMAKE_CURRENT_SOURCE_DIR}/readme_bridge_bodies.hlsl"
        "-DGLSLANG=${PDFSIM_GLSLANG_VALIDATOR}"
        "-DDXC=${_readme_dxc}"
        "-DSLANG=${_readme_slang}"
        "-DREQUIRE_DXC_SLANG=${_readme_require}"
        "-DSPIRV_VAL=${PDFSIM_SPIRV_VAL}"
        "-DSHADER_INCLUDE=${PROJECT_SOURCE_DIR}/shaders_include"
        "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/readme"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/readme_hlsl_example.cmake")
set_tests_properties(docs.readme_hlsl_example PROPERTIES LABELS cpu)
