# tests/shaders - every public shader header compiles as GLSL and as HLSL (compute) and passes
# spirv-val; the HLSL with glslang, DXC and Slang (pdfsim_add_shader COMPILERS); a stage shader that leaves one bridge body out fails with a message naming it.
#
# For each portable header two shaders per language are generated at configure time from
# header_test.{comp,hlsl}.in:
#   entry       the language entry (pdfsim/pdfsim.glsl or .hlsli), then the header;
#   standalone  only PDFSIM_LANG_* and the header itself: proves the header includes what it needs.
# Their main() calls every function of the header (uses/<header>.inc, written once in the
# portable subset) so that glslang, which drops uncalled functions, emits all of them and spirv-val
# sees them. The stage headers get the minimal bridge (minimal_bridge.h before,
# minimal_bridge_bodies.h after), and a third variant:
#   packed      as entry, with #define PDFSIM_BRIDGE_PACKED_LOBES 1 (the spatial stage reads the
#               neighbours' 4-byte lobe states, bridge.h) and without the body of
#               pdfsim_bridge_load_lobe_state, which that option does not need.
# A compile or validation failure fails the build; the ctest case shaders.header_spirv_built checks
# that every .spv is there.

set(_pdfsim_hdr_headers
    platform math packing rng params reservoir vmf direction_estimator heuristics
    bridge initial_sampling temporal_resampling spatial_resampling stages core)
set(_pdfsim_hdr_bridge_headers bridge initial_sampling temporal_resampling spatial_resampling stages)
# Every function of bridge.h; the negative tests leave out each body in turn.
set(_pdfsim_hdr_bridge_functions
    pdfsim_bridge_load_surface pdfsim_bridge_surface_info pdfsim_bridge_sample_light
    pdfsim_bridge_target pdfsim_bridge_sample_vector pdfsim_bridge_visible pdfsim_bridge_visible_conservative
    pdfsim_bridge_load_reservoir pdfsim_bridge_load_lobe_state
    pdfsim_bridge_motion_vector pdfsim_bridge_load_history)

set(_gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(_spv_dir "${CMAKE_CURRENT_BINARY_DIR}/spv")
set(_all_spv "")
set(_all_targets "")

foreach(_h IN LISTS _pdfsim_hdr_headers)
    set(_variants entry standalone)
    if(_h IN_LIST _pdfsim_hdr_bridge_headers)
        list(APPEND _variants packed)
    endif()
    foreach(_variant IN LISTS _variants)
        foreach(_lang GLSL HLSL)
            if(_lang STREQUAL "GLSL")
                set(_ext comp)
                if(NOT _variant STREQUAL "standalone")
                    set(PDFSIM_TEST_LANG_INCLUDE "#include \"pdfsim/pdfsim.glsl\"")
                else()
                    set(PDFSIM_TEST_LANG_INCLUDE "#define PDFSIM_LANG_GLSL 1")
                endif()
            else()
                set(_ext hlsl)
                if(NOT _variant STREQUAL "standalone")
                    set(PDFSIM_TEST_LANG_INCLUDE "#include \"pdfsim/pdfsim.hlsli\"")
                else()
                    set(PDFSIM_TEST_LANG_INCLUDE "#define PDFSIM_LANG_HLSL 1")
                endif()
            endif()
            if(_variant STREQUAL "packed")
                set(PDFSIM_TEST_PRE "#define PDFSIM_BRIDGE_PACKED_LOBES 1\n#define PDFSIM_TEST_OMIT_pdfsim_bridge_load_lobe_state 1\n#include \"minimal_bridge.h\"")
                set(PDFSIM_TEST_POST "#include \"minimal_bridge_bodies.h\"")
            elseif(_h IN_LIST _pdfsim_hdr_bridge_headers)
                set(PDFSIM_TEST_PRE "#include \"minimal_bridge.h\"")
                set(PDFSIM_TEST_POST "#include \"minimal_bridge_bodies.h\"")
            else()
                set(PDFSIM_TEST_PRE "")
                set(PDFSIM_TEST_POST "")
            endif()
            set(PDFSIM_TEST_VARIANT "${_variant}")
            set(PDFSIM_TEST_HEADER "${_h}.h")
            set(PDFSIM_TEST_USE "${_h}")
            string(TOLOWER "${_lang}" _lang_lower)
            set(_name "${_variant}_${_h}_${_lang_lower}")
            set(_src "${_gen}/${_name}.${_ext}")
            configure_file("header_test.${_ext}.in" "${_src}" @ONLY)
            set(_target "pdfsim_shader_hdr_${_name}")
            # HLSL: glslang, DXC (SPIR-V and DXIL, HLSL 2018 and 2021) and Slang (HLSL and
            # Slang mode), DXC with -Wall -WX (tests/tools/hlsl_compilers.cmake).
            set(_compilers GLSLANG)
            if(_lang STREQUAL "HLSL")
                set(_compilers ${PDFSIM_HLSL_COMPILERS})
            endif()
            pdfsim_add_shader(${_target}
                SOURCE "${_src}"
                LANG ${_lang}
                STAGE comp
                OUTPUT "${_spv_dir}/${_name}.spv"
                INCLUDE_DIRS "${CMAKE_CURRENT_SOURCE_DIR}"
                COMPILERS ${_compilers}
                DXC_FLAGS ${PDFSIM_TEST_DXC_FLAGS}
                SLANG_FLAGS ${PDFSIM_TEST_SLANG_FLAGS})
            get_target_property(_outputs ${_target} PDFSIM_OUTPUT_FILES)
            list(APPEND _all_spv ${_outputs})
            list(APPEND _all_targets ${_target})
        endforeach()
    endforeach()
endforeach()

# One target that builds all of them: cmake --build <dir> --target pdfsim_shader_header_tests
add_custom_target(pdfsim_shader_header_tests DEPENDS ${_all_targets})

# ---- ctest: every header shader was built (and so compiled and validated) -------------------
string(REPLACE ";" "\n" _spv_lines "${_all_spv}")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/header_spirv_files.txt" "${_spv_lines}\n")
add_test(NAME shaders.header_spirv_built
    COMMAND "${CMAKE_COMMAND}"
        "-DLIST_FILE=${CMAKE_CURRENT_BINARY_DIR}/header_spirv_files.txt"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/check_spirv_built.cmake")
set_tests_properties(shaders.header_spirv_built PROPERTIES LABELS cpu)

set(_ext_GLSL comp)
set(_ext_HLSL hlsl)
# ---- ctest: a missing bridge body is an error that names the function ------------------------
# The stage shader of each language is compiled once with every body (must succeed) and once
# per bridge function with that body left out (must fail and name the function).
foreach(_lang GLSL HLSL)
    string(TOLOWER "${_lang}" _lang_lower)
    if(_lang STREQUAL "GLSL")
        set(_src "${_gen}/entry_stages_glsl.comp")
    else()
        set(_src "${_gen}/entry_stages_hlsl.hlsl")
    endif()
    foreach(_fn IN LISTS _pdfsim_hdr_bridge_functions)
        string(REPLACE "pdfsim_bridge_" "" _short "${_fn}")
        add_test(NAME shaders.missing_bridge_body.${_lang_lower}.${_short}
            COMMAND "${CMAKE_COMMAND}"
                "-DGLSLANG=${PDFSIM_GLSLANG_VALIDATOR}"
                "-DLANG=${_lang}"
                "-DSOURCE=${_src}"
                "-DINCLUDE_DIRS=${CMAKE_CURRENT_SOURCE_DIR}|${PDFSIM_SHADER_INCLUDE_DIR}"
                "-DFUNCTION=${_fn}"
                "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/missing_body"
                -P "${CMAKE_CURRENT_SOURCE_DIR}/expect_missing_body.cmake")
        set_tests_properties(shaders.missing_bridge_body.${_lang_lower}.${_short} PROPERTIES LABELS cpu)
    endforeach()
    # With PDFSIM_BRIDGE_PACKED_LOBES = 1 the packed load is required (and the unpacked one is not:
    # the packed stage shader has no body for it and compiles, see the packed variant above).
    add_test(NAME shaders.missing_bridge_body.${_lang_lower}.packed.load_packed_lobe_state
        COMMAND "${CMAKE_COMMAND}"
            "-DGLSLANG=${PDFSIM_GLSLANG_VALIDATOR}"
            "-DLANG=${_lang}"
            "-DSOURCE=${_gen}/packed_stages_${_lang_lower}.${_ext_${_lang}}"
            "-DINCLUDE_DIRS=${CMAKE_CURRENT_SOURCE_DIR}|${PDFSIM_SHADER_INCLUDE_DIR}"
            "-DFUNCTION=pdfsim_bridge_load_packed_lobe_state"
            "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/missing_body_packed"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/expect_missing_body.cmake")
    set_tests_properties(shaders.missing_bridge_body.${_lang_lower}.packed.load_packed_lobe_state PROPERTIES LABELS cpu)
endforeach()

# ---- ctest: the uses/*.inc snippets call every public function of their header --------------
add_test(NAME shaders.uses_cover_every_public_function
    COMMAND "${CMAKE_COMMAND}"
        "-DHEADER_DIR=${PDFSIM_SHADER_INCLUDE_DIR}/pdfsim"
        "-DUSES_DIR=${CMAKE_CURRENT_SOURCE_DIR}/uses"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/check_uses_coverage.cmake")
set_tests_properties(shaders.uses_cover_every_public_function PROPERTIES LABELS cpu)
