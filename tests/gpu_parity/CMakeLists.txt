# tests/gpu_parity - one compute shader source (parity_body.h, portable subset) built from a GLSL
# and an HLSL entry evaluates every public pdfsim function, the analytic bridge and the three
# stages over a shared table; the C++ mirror evaluates the same text with pdfsim:: (GLM) and the
# GPU results must match it. A second pair of shaders reads PdfsimParams back field by field.

set(_parity_dir "${CMAKE_CURRENT_SOURCE_DIR}")

# The parity shader is built in PARITY_PARTS parts per language (see parity_body.h: one pipeline
# with every case takes lavapipe about 50 s and 1.1 GB to compile).
file(STRINGS "${_parity_dir}/parity_layout.h" _parts_line REGEX "^#define PARITY_PARTS [0-9]+")
string(REGEX REPLACE "^#define PARITY_PARTS ([0-9]+).*" "\\1" _parity_parts "${_parts_line}")
math(EXPR _parity_last_part "${_parity_parts} - 1")
set(_parity_shaders "")
set(_parity_defs "")
foreach(_lang GLSL HLSL)
    string(TOLOWER "${_lang}" _l)
    if(_lang STREQUAL "GLSL")
        set(_src parity.comp)
    else()
        set(_src parity.hlsl)
    endif()
    set(_list "")
    foreach(_part RANGE ${_parity_last_part})
        pdfsim_add_shader(pdfsim_gpu_parity_${_l}_${_part} SOURCE ${_src} LANG ${_lang} STAGE comp
            OUTPUT spv/parity_${_l}_${_part}.spv INCLUDE_DIRS "${_parity_dir}" DEFINES PARITY_PART=${_part})
        list(APPEND _parity_shaders pdfsim_gpu_parity_${_l}_${_part})
        string(APPEND _list "\"$<TARGET_PROPERTY:pdfsim_gpu_parity_${_l}_${_part},PDFSIM_SPIRV_FILE>\",")
    endforeach()
    list(APPEND _parity_defs "PARITY_${_lang}_SPVS=${_list}")
endforeach()
pdfsim_add_shader(pdfsim_params_layout_glsl SOURCE params_layout.comp LANG GLSL STAGE comp
    OUTPUT spv/params_layout_glsl.spv INCLUDE_DIRS "${_parity_dir}")
pdfsim_add_shader(pdfsim_params_layout_hlsl SOURCE params_layout.hlsl LANG HLSL STAGE comp
    OUTPUT spv/params_layout_hlsl.spv INCLUDE_DIRS "${_parity_dir}")
list(APPEND _parity_shaders pdfsim_params_layout_glsl pdfsim_params_layout_hlsl)
# All shaders of this folder: cmake --build <dir> --target pdfsim_gpu_parity_shaders
add_custom_target(pdfsim_gpu_parity_shaders DEPENDS ${_parity_shaders})

# The host side: table, scene, C++ mirror of the shader, comparison.
add_library(pdfsim_parity_mirror STATIC parity_mirror.cpp parity_mirror.hpp)
target_include_directories(pdfsim_parity_mirror PUBLIC "${_parity_dir}")
target_link_libraries(pdfsim_parity_mirror PUBLIC pdfsim::pdfsim PRIVATE pdfsim_warnings)

# CPU: the host side alone (also under ASan/UBSan in the asan preset).
pdfsim_add_catch_test(gpu_parity_mirror LABEL cpu
    SOURCES gpu_parity_mirror_test.cpp
    LIBS pdfsim_parity_mirror)

# GPU: both languages against the mirror, and the PdfsimParams layout.
pdfsim_add_catch_test(gpu_parity LABEL gpu
    SOURCES gpu_parity_test.cpp
    LIBS pdfsim_parity_mirror pdfsim_vk_test_support)
if(TARGET gpu_parity)
    add_dependencies(gpu_parity ${_parity_shaders})
    target_compile_definitions(gpu_parity PRIVATE
        ${_parity_defs}
        "PARAMS_LAYOUT_GLSL_SPV=\"$<TARGET_PROPERTY:pdfsim_params_layout_glsl,PDFSIM_SPIRV_FILE>\""
        "PARAMS_LAYOUT_HLSL_SPV=\"$<TARGET_PROPERTY:pdfsim_params_layout_hlsl,PDFSIM_SPIRV_FILE>\""
        "PARITY_REPORT_DIR=\"${CMAKE_CURRENT_BINARY_DIR}\"")
endif()

# CPU: parity_body.h calls every public function of the portable headers.
add_test(NAME gpu_parity.covers_every_public_function
    COMMAND "${CMAKE_COMMAND}"
        "-DHEADER_DIR=${PDFSIM_SHADER_INCLUDE_DIR}/pdfsim"
        "-DBODY=${_parity_dir}/parity_body.h"
        -P "${_parity_dir}/check_coverage.cmake")
set_tests_properties(gpu_parity.covers_every_public_function PROPERTIES LABELS cpu)
