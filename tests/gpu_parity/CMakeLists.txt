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
# The HLSL parts are built by every compiler of PDFSIM_HLSL_COMPILERS (glslang, DXC, Slang:
# tests/tools/hlsl_compilers.cmake); the test runs glslang's, DXC's (-HV 2021) and Slang's
# (HLSL mode) SPIR-V. A compiler that is missing leaves its list empty and its cases fail.
# -Wno-uninitialized: parity_body.h passes fresh locals to the bridge's out parameters; the SDK
# headers themselves are held to DXC -Wall -WX by tests/shaders.
set(_parity_dxc_flags ${PDFSIM_TEST_DXC_FLAGS} -Wno-uninitialized)
set(_list_DXC "")
set(_list_SLANG "")
foreach(_lang GLSL HLSL)
    string(TOLOWER "${_lang}" _l)
    set(_compilers GLSLANG)
    if(_lang STREQUAL "GLSL")
        set(_src parity.comp)
    else()
        set(_src parity.hlsl)
        set(_compilers ${PDFSIM_HLSL_COMPILERS})
    endif()
    set(_list "")
    foreach(_part RANGE ${_parity_last_part})
        set(_t pdfsim_gpu_parity_${_l}_${_part})
        pdfsim_add_shader(${_t} SOURCE ${_src} LANG ${_lang} STAGE comp
            OUTPUT spv/parity_${_l}_${_part}.spv INCLUDE_DIRS "${_parity_dir}" DEFINES PARITY_PART=${_part}
            COMPILERS ${_compilers} DXC_FLAGS ${_parity_dxc_flags} SLANG_FLAGS ${PDFSIM_TEST_SLANG_FLAGS})
        list(APPEND _parity_shaders ${_t})
        string(APPEND _list "\"$<TARGET_PROPERTY:${_t},PDFSIM_SPIRV_FILE_GLSLANG>\",")
        foreach(_c DXC SLANG)
            if(_c IN_LIST _compilers)
                string(APPEND _list_${_c} "\"$<TARGET_PROPERTY:${_t},PDFSIM_SPIRV_FILE_${_c}>\",")
            endif()
        endforeach()
    endforeach()
    list(APPEND _parity_defs "PARITY_${_lang}_SPVS=${_list}")
endforeach()
list(APPEND _parity_defs "PARITY_DXC_SPVS=${_list_DXC}" "PARITY_SLANG_SPVS=${_list_SLANG}")
pdfsim_add_shader(pdfsim_params_layout_glsl SOURCE params_layout.comp LANG GLSL STAGE comp
    OUTPUT spv/params_layout_glsl.spv INCLUDE_DIRS "${_parity_dir}")
pdfsim_add_shader(pdfsim_params_layout_hlsl SOURCE params_layout.hlsl LANG HLSL STAGE comp
    OUTPUT spv/params_layout_hlsl.spv INCLUDE_DIRS "${_parity_dir}"
    COMPILERS ${PDFSIM_HLSL_COMPILERS} DXC_FLAGS ${PDFSIM_TEST_DXC_FLAGS} SLANG_FLAGS ${PDFSIM_TEST_SLANG_FLAGS})
foreach(_c DXC SLANG)
    if(_c IN_LIST PDFSIM_HLSL_COMPILERS)
        list(APPEND _parity_defs
            "PARAMS_LAYOUT_${_c}_SPV=\"$<TARGET_PROPERTY:pdfsim_params_layout_hlsl,PDFSIM_SPIRV_FILE_${_c}>\"")
    else()
        list(APPEND _parity_defs "PARAMS_LAYOUT_${_c}_SPV=\"\"")
    endif()
endforeach()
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

# ---- The same suite with PDFSIM_BRIDGE_PACKED_LOBES = 1 (bridge.h) --------------------------------
# The spatial stage then reads the neighbours' 4-byte lobe states (cases 85, 86 and 102 of
# parity_body.h, in parts 3, 4 and 5). Parts 0-2 call no spatial stage, so their SPIR-V is the
# default build's; parts 3-5 are built again with the option, and the C++ mirror too. Tests:
# "gpu_parity (packed lobes): ..." (GPU: GLSL and DXC against the packed mirror, glslang's HLSL
# against GLSL) and the mirror's own CPU checks.
set(_packed_parts 3 4 5)
foreach(_lang GLSL HLSL)
    string(TOLOWER "${_lang}" _l)
    set(_compilers GLSLANG)
    if(_lang STREQUAL "GLSL")
        set(_src parity.comp)
    else()
        set(_src parity.hlsl)
        set(_compilers ${PDFSIM_HLSL_COMPILERS})
    endif()
    foreach(_part IN LISTS _packed_parts)
        set(_t pdfsim_gpu_parity_packed_${_l}_${_part})
        pdfsim_add_shader(${_t} SOURCE ${_src} LANG ${_lang} STAGE comp
            OUTPUT spv/parity_packed_${_l}_${_part}.spv INCLUDE_DIRS "${_parity_dir}"
            DEFINES PARITY_PART=${_part} PDFSIM_BRIDGE_PACKED_LOBES=1
            COMPILERS ${_compilers} DXC_FLAGS ${_parity_dxc_flags} SLANG_FLAGS ${PDFSIM_TEST_SLANG_FLAGS})
        list(APPEND _parity_shaders ${_t})
    endforeach()
endforeach()
set(_packed_defs "")
foreach(_c GLSLANG_GLSL GLSLANG_HLSL DXC SLANG)
    if(_c STREQUAL "GLSLANG_GLSL")
        set(_l glsl)
        set(_prop PDFSIM_SPIRV_FILE_GLSLANG)
        set(_name GLSL)
    elseif(_c STREQUAL "GLSLANG_HLSL")
        set(_l hlsl)
        set(_prop PDFSIM_SPIRV_FILE_GLSLANG)
        set(_name HLSL)
    else()
        set(_l hlsl)
        set(_prop PDFSIM_SPIRV_FILE_${_c})
        set(_name ${_c})
        if(NOT _c IN_LIST PDFSIM_HLSL_COMPILERS)
            list(APPEND _packed_defs "PARITY_${_name}_SPVS=")
            continue()
        endif()
    endif()
    set(_list "")
    foreach(_part RANGE ${_parity_last_part})
        if(_part IN_LIST _packed_parts)
            string(APPEND _list "\"$<TARGET_PROPERTY:pdfsim_gpu_parity_packed_${_l}_${_part},${_prop}>\",")
        else()
            string(APPEND _list "\"$<TARGET_PROPERTY:pdfsim_gpu_parity_${_l}_${_part},${_prop}>\",")
        endif()
    endforeach()
    list(APPEND _packed_defs "PARITY_${_name}_SPVS=${_list}")
endforeach()
add_custom_target(pdfsim_gpu_parity_packed_shaders DEPENDS ${_parity_shaders})

add_library(pdfsim_parity_mirror_packed STATIC parity_mirror.cpp parity_mirror.hpp)
target_include_directories(pdfsim_parity_mirror_packed PUBLIC "${_parity_dir}")
target_compile_definitions(pdfsim_parity_mirror_packed PRIVATE PDFSIM_BRIDGE_PACKED_LOBES=1)
target_link_libraries(pdfsim_parity_mirror_packed PUBLIC pdfsim::pdfsim PRIVATE pdfsim_warnings)
pdfsim_add_catch_test(gpu_parity_mirror_packed LABEL cpu
    SOURCES gpu_parity_mirror_test.cpp
    LIBS pdfsim_parity_mirror_packed)
if(TARGET gpu_parity_mirror_packed)
    target_compile_definitions(gpu_parity_mirror_packed PRIVATE "PARITY_TEST_PREFIX=\"gpu_parity (packed lobes): \"")
endif()
pdfsim_add_catch_test(gpu_parity_packed LABEL gpu
    SOURCES gpu_parity_test.cpp
    LIBS pdfsim_parity_mirror_packed pdfsim_vk_test_support)
if(TARGET gpu_parity_packed)
    add_dependencies(gpu_parity_packed ${_parity_shaders})
    target_compile_definitions(gpu_parity_packed PRIVATE
        ${_packed_defs}
        "PARITY_TEST_PREFIX=\"gpu_parity (packed lobes): \""
        PARITY_SKIP_PARAMS_LAYOUT=1
        # Against the packed mirror: GLSL and DXC (the HLSL compiler engines use); glslang's HLSL
        # runs against GLSL ("... agree with each other"); Slang's packed build is compiled and
        # validated only. The default suite runs all four against its mirror. (CI time: each run
        # is 50-80 s of lavapipe on 2 cores.)
        PARITY_MIRROR_GLSL_AND_DXC_ONLY=1
        "PARITY_REPORT_DIR=\"${CMAKE_CURRENT_BINARY_DIR}/packed\"")
    file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/packed")
endif()

# CPU: parity_body.h calls every public function of the portable headers.
add_test(NAME gpu_parity.covers_every_public_function
    COMMAND "${CMAKE_COMMAND}"
        "-DHEADER_DIR=${PDFSIM_SHADER_INCLUDE_DIR}/pdfsim"
        "-DBODY=${_parity_dir}/parity_body.h"
        -P "${_parity_dir}/check_coverage.cmake")
set_tests_properties(gpu_parity.covers_every_public_function PROPERTIES LABELS cpu)
