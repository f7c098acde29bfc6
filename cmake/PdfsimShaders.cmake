# PdfsimShaders.cmake - compile pdfsim shaders to SPIR-V (and DXIL) and validate them.
#
#   pdfsim_add_shader(<target>
#       SOURCE <file>                 # relative paths: to CMAKE_CURRENT_SOURCE_DIR
#       LANG GLSL|HLSL
#       STAGE <stage>                 # glslang -S value: comp, vert, frag, geom, tesc, tese
#       [ENTRY <name>]                # HLSL entry point (default main); GLSL must use main
#       [OUTPUT <path.spv>]           # default ${CMAKE_CURRENT_BINARY_DIR}/<target>.spv;
#                                     # relative paths: to CMAKE_CURRENT_BINARY_DIR
#       [DEFINES A=1 B ...]           # passed as -DA=1 -DB (to every compiler)
#       [INCLUDE_DIRS <dir>...]       # passed as -I<dir>, before the pdfsim include dir
#       [TARGET_ENV <env>...]         # glslang --target-env values; default vulkan1.2 for
#                                     # GLSL, vulkan1.1 for HLSL (glslang's HLSL front end
#                                     # emits BufferBlock, which SPIR-V 1.4+ forbids)
#       [COMPILERS GLSLANG|DXC|SLANG...]  # HLSL only; default GLSLANG (see below)
#       [DXC_FLAGS <flag>...]         # appended to every DXC command, e.g. -Wall -WX
#       [SHADER_MODEL <major>_<minor>]  # DXC's -T <stage>_<model>; default 6_0 (6_5 for
#                                     # RayQuery, VK_KHR_ray_query)
#       [SLANG_FLAGS <flag>...]       # appended to every Slang command
#       [DEBUG_INFO])                 # source-level debug info (see below)
#
# Adds a custom command per output that compiles <file> (with a depfile, so edits to
# included headers rebuild it) and then validates the result with spirv-val for the
# same target environment, plus a custom target <target> in ALL that depends on all
# outputs. Target properties (absolute paths, e.g. for tests:
# $<TARGET_PROPERTY:<target>,PDFSIM_SPIRV_FILE>):
#   PDFSIM_SPIRV_FILE                 glslang's SPIR-V (the first compiler's when GLSLANG
#                                     is not among COMPILERS)
#   PDFSIM_SPIRV_FILE_GLSLANG         glslang                       <out>.spv
#   PDFSIM_SPIRV_FILE_DXC             DXC -spirv -HV 2021           <out>.dxc-hv2021.spv
#   PDFSIM_SPIRV_FILE_DXC_HV2018      DXC -spirv -HV 2018           <out>.dxc-hv2018.spv
#   PDFSIM_DXIL_FILE_DXC              DXC DXIL (-HV 2021)           <out>.dxc-hv2021.dxil
#   PDFSIM_DXIL_FILE_DXC_HV2018       DXC DXIL (-HV 2018)           <out>.dxc-hv2018.dxil
#   PDFSIM_SPIRV_FILE_SLANG           Slang, HLSL mode (-lang hlsl) <out>.slang-hlsl.spv
#   PDFSIM_SPIRV_FILE_SLANG_SLANG     Slang, Slang mode (-lang slang) <out>.slang-slang.spv
#   PDFSIM_OUTPUT_FILES               every file above that this call builds
#
# COMPILERS: every listed compiler builds the shader, so one call checks that an HLSL
# shader compiles the way engines compile it. GLSLANG is glslangValidator. DXC is
# Microsoft's DXC (SPIR-V for Vulkan: -T <stage>_<SHADER_MODEL> -spirv -fspv-target-env=<env>, and
# DXIL for D3D12: the same -T, each with -HV 2018 and -HV 2021; DXIL builds get
# -Wno-ignored-attributes because they ignore [[vk::...]] attributes by design; the DXIL
# is unsigned without libdxil.so, DXC's own validation still runs). SLANG is Slang
# (-target spirv, -lang hlsl and -lang slang). DXC and SLANG need programs that take
# dxc's and slangc's arguments plus `--depfile <file>`: PDFSIM_DXC_DRIVER and
# PDFSIM_SLANG_DRIVER (variables holding a path or an executable target's name). The
# pdfsim build defines both (tests/tools: drivers over the libraries that
# scripts/install-deps.sh fetches) and sets PDFSIM_HLSL_COMPILERS to the list it can
# build (GLSLANG;DXC;SLANG, or GLSLANG with -DPDFSIM_DXC_SLANG=OFF), so a project
# shader writes COMPILERS ${PDFSIM_HLSL_COMPILERS}. The installed package defines no
# driver: there, COMPILERS DXC or SLANG fails unless the caller sets the driver.
# Slang's SPIR-V says OpSource language 11 (Slang), which SPIRV-Tools before 2024 (spirv-val
# and the Vulkan validation layer of Debian 12) reject: the output is rewritten to language 0
# (Unknown) in place by `<slang driver> --opsource-unknown <in> <out>`, then validated.
#
# DEBUG_INFO (or -DPDFSIM_SHADER_DEBUG_INFO=ON for every shader): glslang -gVS, DXC -Zi
# -fspv-debug=vulkan-with-source (SPIR-V) or -Zi -Qembed_debug (DXIL), Slang -g, so that
# a spirv-val message or a GPU debugger points at a source line. DXC warns that debug
# info is incomplete for member functions, so -WX is dropped from DXC_FLAGS; spirv-val
# 2023.1 (Debian 12) cannot read Slang's NonSemantic debug info (DebugTypePointer), so
# Slang's debug builds skip spirv-val; glslang's and DXC's are validated as usual.
#
# A rejected output is kept as <file>.rejected (the next build compiles it again, and
# the rejected file can be read with spirv-dis); the build fails with spirv-val's message.
#
# The pdfsim shader include dir (PDFSIM_SHADER_INCLUDE_DIR: <source>/shaders_include
# in the pdfsim build, <prefix>/include when installed) is always passed with -I, so
# shaders write #include "pdfsim/pdfsim.glsl" or #include "pdfsim/pdfsim.hlsli".
#
# Tools: PDFSIM_GLSLANG_VALIDATOR and PDFSIM_SPIRV_VAL (cache variables; set them to
# override the search, which also looks next to FindVulkan's glslangValidator and in
# $VULKAN_SDK/bin).

# --- Script mode: the validation step of the custom command ------------------
# cmake -D_PDFSIM_VALIDATE=<file> -D_PDFSIM_KIND=SPIRV|DXIL -D_PDFSIM_SPIRV_VAL=<exe>
#       -D_PDFSIM_VAL_ENV=<env> [-D_PDFSIM_NO_VAL=1] -P <this>
# On failure the output is renamed <file>.rejected, so the next build compiles it again
# instead of finding an up-to-date but invalid output, and the file can be inspected.
if(CMAKE_SCRIPT_MODE_FILE AND DEFINED _PDFSIM_VALIDATE)
    set(_f "${_PDFSIM_VALIDATE}")
    file(REMOVE "${_f}.rejected")
    if(NOT EXISTS "${_f}")
        message(FATAL_ERROR "pdfsim_add_shader: the compiler wrote no ${_f}")
    endif()
    set(_why "")
    if(_PDFSIM_KIND STREQUAL "DXIL")
        # A DXIL container starts with "DXBC"; there is no DXIL validator on Linux
        # (libdxil.so is not redistributed), DXC validated it while compiling.
        file(READ "${_f}" _magic LIMIT 4 HEX)
        if(NOT _magic STREQUAL "44584243")
            set(_why "not a DXIL container (first bytes: ${_magic})")
        endif()
    elseif(NOT _PDFSIM_NO_VAL)
        execute_process(
            COMMAND "${_PDFSIM_SPIRV_VAL}" --target-env "${_PDFSIM_VAL_ENV}" "${_f}"
            RESULT_VARIABLE _rc)
        if(NOT _rc EQUAL 0)
            set(_why "spirv-val --target-env ${_PDFSIM_VAL_ENV} rejected it (result: ${_rc})")
        endif()
    endif()
    if(_why)
        file(RENAME "${_f}" "${_f}.rejected")
        message(FATAL_ERROR "pdfsim_add_shader: ${_f}: ${_why}; kept as ${_f}.rejected")
    endif()
    return()
endif()

include_guard(GLOBAL)

if(CMAKE_VERSION VERSION_LESS 3.20)
    message(FATAL_ERROR "PdfsimShaders.cmake needs CMake 3.20 or newer (DEPFILE support), "
                        "this is ${CMAKE_VERSION}")
endif()

# Where pdfsim/*.glsl and pdfsim/*.hlsli live. The pdfsim build and the installed
# package config set PDFSIM_SHADER_INCLUDE_DIR before including this file; keep it
# in a global property so that pdfsim_add_shader() sees it from any directory.
if(NOT PDFSIM_SHADER_INCLUDE_DIR AND EXISTS "${CMAKE_CURRENT_LIST_DIR}/../shaders_include")
    get_filename_component(PDFSIM_SHADER_INCLUDE_DIR "${CMAKE_CURRENT_LIST_DIR}/../shaders_include" ABSOLUTE)
endif()
if(NOT PDFSIM_SHADER_INCLUDE_DIR)
    message(FATAL_ERROR "PdfsimShaders.cmake: set PDFSIM_SHADER_INCLUDE_DIR before including it")
endif()
set_property(GLOBAL PROPERTY PDFSIM_SHADER_INCLUDE_DIR "${PDFSIM_SHADER_INCLUDE_DIR}")

# Functions run with the policies in effect where they are defined: make the
# custom command's DEPFILE handling (CMP0116) independent of the caller's
# cmake_minimum_required.
cmake_policy(PUSH)
cmake_policy(VERSION 3.20)

option(PDFSIM_SHADER_DEBUG_INFO "pdfsim_add_shader(): debug info in every shader (DEBUG_INFO)" OFF)

# One output of pdfsim_add_shader(): compile command, an optional fix-up command, validation,
# depfile.
# _pdfsim_shader_output(<out> <kind SPIRV|DXIL> <val_env> <no_val 0|1> <comment> <depends>
#                       COMMAND <compile command...> [POST <command run on the output...>])
function(_pdfsim_shader_output out kind val_env no_val comment depends)
    cmake_parse_arguments(PARSE_ARGV 6 arg "" "" "COMMAND;POST")
    get_filename_component(_out_dir "${out}" DIRECTORY)
    set(_post "")
    if(arg_POST)
        set(_post COMMAND ${arg_POST})
    endif()
    set(_val_args "-D_PDFSIM_VALIDATE=${out}" "-D_PDFSIM_KIND=${kind}"
                  "-D_PDFSIM_SPIRV_VAL=${PDFSIM_SPIRV_VAL}" "-D_PDFSIM_VAL_ENV=${val_env}")
    if(no_val)
        list(APPEND _val_args "-D_PDFSIM_NO_VAL=1")
    endif()
    add_custom_command(
        OUTPUT "${out}"
        # glslangValidator exits 0 when it cannot open its output file: make the folder.
        COMMAND "${CMAKE_COMMAND}" -E make_directory "${_out_dir}"
        COMMAND ${arg_COMMAND}
        ${_post}
        COMMAND "${CMAKE_COMMAND}" ${_val_args} -P "${CMAKE_CURRENT_FUNCTION_LIST_FILE}"
        MAIN_DEPENDENCY "${_pdfsim_src}"
        DEPENDS ${depends} "${PDFSIM_SPIRV_VAL}"
        DEPFILE "${out}.d"
        WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
        COMMENT "${comment}"
        VERBATIM)
endfunction()

function(pdfsim_add_shader target)
    cmake_parse_arguments(PARSE_ARGV 1 arg
        "DEBUG_INFO"
        "SOURCE;LANG;STAGE;ENTRY;OUTPUT;SHADER_MODEL"
        "DEFINES;INCLUDE_DIRS;TARGET_ENV;COMPILERS;DXC_FLAGS;SLANG_FLAGS")

    if(arg_UNPARSED_ARGUMENTS)
        message(FATAL_ERROR "pdfsim_add_shader(${target}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
    endif()
    if(arg_KEYWORDS_MISSING_VALUES)
        message(FATAL_ERROR "pdfsim_add_shader(${target}): no value for: ${arg_KEYWORDS_MISSING_VALUES}")
    endif()
    foreach(_kw SOURCE LANG STAGE)
        if(NOT arg_${_kw})
            message(FATAL_ERROR "pdfsim_add_shader(${target}): ${_kw} is required")
        endif()
    endforeach()
    if(TARGET "${target}")
        message(FATAL_ERROR "pdfsim_add_shader(${target}): a target of that name exists already")
    endif()

    if(NOT arg_SHADER_MODEL)
        set(arg_SHADER_MODEL 6_0)
    elseif(NOT arg_SHADER_MODEL MATCHES "^6_[0-8]$")
        message(FATAL_ERROR "pdfsim_add_shader(${target}): SHADER_MODEL is 6_0 .. 6_8, not '${arg_SHADER_MODEL}'")
    endif()
    string(TOUPPER "${arg_LANG}" _lang)
    if(NOT _lang MATCHES "^(GLSL|HLSL)$")
        message(FATAL_ERROR "pdfsim_add_shader(${target}): LANG must be GLSL or HLSL, not '${arg_LANG}'")
    endif()

    set(_compilers "")
    foreach(_c IN LISTS arg_COMPILERS)
        string(TOUPPER "${_c}" _c)
        if(NOT _c MATCHES "^(GLSLANG|DXC|SLANG)$")
            message(FATAL_ERROR "pdfsim_add_shader(${target}): COMPILERS takes GLSLANG, DXC and SLANG, not '${_c}'")
        endif()
        if(NOT _c STREQUAL "GLSLANG" AND NOT _lang STREQUAL "HLSL")
            message(FATAL_ERROR "pdfsim_add_shader(${target}): ${_c} compiles HLSL only (LANG is ${_lang})")
        endif()
        list(APPEND _compilers "${_c}")
    endforeach()
    list(REMOVE_DUPLICATES _compilers)
    if(NOT _compilers)
        set(_compilers GLSLANG)
    endif()
    foreach(_c DXC SLANG)
        if(_c IN_LIST _compilers AND NOT PDFSIM_${_c}_DRIVER)
            message(FATAL_ERROR
                "pdfsim_add_shader(${target}): COMPILERS ${_c} needs PDFSIM_${_c}_DRIVER (a program taking "
                "the compiler's own arguments plus --depfile; the pdfsim build defines it in tests/tools "
                "once scripts/install-deps.sh has fetched the compilers)")
        endif()
    endforeach()

    get_filename_component(_src "${arg_SOURCE}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    if(NOT EXISTS "${_src}")
        message(FATAL_ERROR "pdfsim_add_shader(${target}): SOURCE ${_src} does not exist")
    endif()
    set(_pdfsim_src "${_src}")

    if(arg_OUTPUT)
        get_filename_component(_out "${arg_OUTPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
    else()
        set(_out "${CMAKE_CURRENT_BINARY_DIR}/${target}.spv")
    endif()
    string(REGEX REPLACE "\\.spv$" "" _out_base "${_out}")
    file(RELATIVE_PATH _out_rel "${CMAKE_BINARY_DIR}" "${_out_base}")

    set(_debug OFF)
    if(arg_DEBUG_INFO OR PDFSIM_SHADER_DEBUG_INFO)
        set(_debug ON)
    endif()

    # --- tools -----------------------------------------------------------------
    set(_hints "")
    if(Vulkan_GLSLANG_VALIDATOR_EXECUTABLE)
        get_filename_component(_dir "${Vulkan_GLSLANG_VALIDATOR_EXECUTABLE}" DIRECTORY)
        list(APPEND _hints "${_dir}")
    endif()
    if(DEFINED ENV{VULKAN_SDK})
        list(APPEND _hints "$ENV{VULKAN_SDK}/bin")
    endif()
    if("GLSLANG" IN_LIST _compilers)
        find_program(PDFSIM_GLSLANG_VALIDATOR NAMES glslangValidator glslang HINTS ${_hints}
            DOC "glslangValidator used by pdfsim_add_shader()")
        if(NOT PDFSIM_GLSLANG_VALIDATOR)
            message(FATAL_ERROR
                "pdfsim_add_shader(${target}): glslangValidator not found. Install it "
                "(Debian/Ubuntu: apt-get install glslang-tools; or the Vulkan SDK) or pass "
                "-DPDFSIM_GLSLANG_VALIDATOR=/path/to/glslangValidator.")
        endif()
    endif()
    find_program(PDFSIM_SPIRV_VAL NAMES spirv-val HINTS ${_hints}
        DOC "spirv-val used by pdfsim_add_shader()")
    if(NOT PDFSIM_SPIRV_VAL)
        message(FATAL_ERROR
            "pdfsim_add_shader(${target}): spirv-val not found. Install it "
            "(Debian/Ubuntu: apt-get install spirv-tools; or the Vulkan SDK) or pass "
            "-DPDFSIM_SPIRV_VAL=/path/to/spirv-val.")
    endif()

    # --- target environment --------------------------------------------------------
    if(arg_TARGET_ENV)
        set(_envs ${arg_TARGET_ENV})
    elseif(_lang STREQUAL "HLSL")
        set(_envs vulkan1.1)
    else()
        set(_envs vulkan1.2)
    endif()
    # spirv-val's name for the same environment: vulkanX.Y, vulkan1.1spv1.4, spvX.Y, ...
    set(_client "")
    set(_spirv "")
    foreach(_e IN LISTS _envs)
        if(_e MATCHES "^spirv([0-9]+\\.[0-9]+)$")
            set(_spirv "spv${CMAKE_MATCH_1}")
        elseif(NOT _client)
            set(_client "${_e}")
        endif()
    endforeach()
    if(_client STREQUAL "vulkan1.1" AND _spirv STREQUAL "spv1.4")
        set(_val_env "vulkan1.1spv1.4")
    elseif(_client)
        set(_val_env "${_client}")
    else()
        set(_val_env "${_spirv}")
    endif()

    # --- what every compiler gets: includes, defines, entry -------------------------
    set(_inc_args "")
    foreach(_dir IN LISTS arg_INCLUDE_DIRS)
        get_filename_component(_dir "${_dir}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
        list(APPEND _inc_args "-I${_dir}")
    endforeach()
    get_property(_pdfsim_inc GLOBAL PROPERTY PDFSIM_SHADER_INCLUDE_DIR)
    list(APPEND _inc_args "-I${_pdfsim_inc}")
    set(_def_args "")
    foreach(_def IN LISTS arg_DEFINES)
        list(APPEND _def_args "-D${_def}")
    endforeach()
    if(arg_ENTRY)
        set(_entry "${arg_ENTRY}")
    else()
        set(_entry main)
    endif()
    if(_lang STREQUAL "GLSL" AND NOT _entry STREQUAL "main")
        message(FATAL_ERROR "pdfsim_add_shader(${target}): GLSL shaders use main(), not ENTRY ${arg_ENTRY}")
    endif()

    set(_outputs "")
    set(_props "")

    # --- glslang -----------------------------------------------------------------------
    if("GLSLANG" IN_LIST _compilers)
        set(_args --quiet)
        if(_lang STREQUAL "HLSL")
            list(APPEND _args -D -V -S "${arg_STAGE}" -e "${_entry}")
        else()
            list(APPEND _args -V -S "${arg_STAGE}")
        endif()
        foreach(_e IN LISTS _envs)
            list(APPEND _args --target-env "${_e}")
        endforeach()
        if(_debug)
            list(APPEND _args -gVS)
        endif()
        _pdfsim_shader_output("${_out}" SPIRV "${_val_env}" 0
            "Compiling ${_lang} ${arg_STAGE} shader ${_out_rel}.spv (glslang)"
            "${PDFSIM_GLSLANG_VALIDATOR}"
            COMMAND "${PDFSIM_GLSLANG_VALIDATOR}" ${_args} ${_inc_args} ${_def_args}
                    -o "${_out}" --depfile "${_out}.d" "${_src}")
        list(APPEND _outputs "${_out}")
        list(APPEND _props PDFSIM_SPIRV_FILE_GLSLANG "${_out}")
    endif()

    # --- DXC and Slang: stage names ------------------------------------------------------
    if("DXC" IN_LIST _compilers OR "SLANG" IN_LIST _compilers)
        set(_dxc_stage_comp cs)
        set(_dxc_stage_vert vs)
        set(_dxc_stage_frag ps)
        set(_dxc_stage_geom gs)
        set(_dxc_stage_tesc hs)
        set(_dxc_stage_tese ds)
        set(_slang_stage_comp compute)
        set(_slang_stage_vert vertex)
        set(_slang_stage_frag fragment)
        set(_slang_stage_geom geometry)
        set(_slang_stage_tesc hull)
        set(_slang_stage_tese domain)
        if(NOT DEFINED _dxc_stage_${arg_STAGE})
            message(FATAL_ERROR "pdfsim_add_shader(${target}): DXC/SLANG take STAGE comp, vert, frag, geom, "
                                "tesc or tese, not '${arg_STAGE}'")
        endif()
        if(NOT _client MATCHES "^vulkan1\\.[0-3]$")
            message(FATAL_ERROR "pdfsim_add_shader(${target}): DXC/SLANG need a vulkan1.0..1.3 TARGET_ENV, not '${_envs}'")
        endif()
    endif()

    # --- DXC: SPIR-V and DXIL, HLSL 2018 and 2021 -------------------------------------------
    if("DXC" IN_LIST _compilers)
        set(_dxc_flags ${arg_DXC_FLAGS})
        if(_debug)
            list(REMOVE_ITEM _dxc_flags -WX)  # DXC warns that -Zi skips member functions' links
        endif()
        set(_common -T "${_dxc_stage_${arg_STAGE}}_${arg_SHADER_MODEL}" -E "${_entry}" ${_inc_args} ${_def_args} ${_dxc_flags})
        foreach(_hv 2021 2018)
            set(_suffix "")
            if(_hv STREQUAL "2018")
                set(_suffix _HV2018)
            endif()
            # SPIR-V for Vulkan
            set(_o "${_out_base}.dxc-hv${_hv}.spv")
            set(_dbg "")
            if(_debug)
                set(_dbg -Zi -fspv-debug=vulkan-with-source)
            endif()
            _pdfsim_shader_output("${_o}" SPIRV "${_val_env}" 0
                "Compiling ${_lang} ${arg_STAGE} shader ${_out_rel}.dxc-hv${_hv}.spv (DXC)"
                "${PDFSIM_DXC_DRIVER}"
                COMMAND "${PDFSIM_DXC_DRIVER}" ${_common} -HV ${_hv} -spirv "-fspv-target-env=${_client}"
                        ${_dbg} --depfile "${_o}.d" -Fo "${_o}" "${_src}")
            list(APPEND _outputs "${_o}")
            list(APPEND _props PDFSIM_SPIRV_FILE_DXC${_suffix} "${_o}")
            # DXIL for D3D12
            set(_o "${_out_base}.dxc-hv${_hv}.dxil")
            set(_dbg "")
            if(_debug)
                set(_dbg -Zi -Qembed_debug)
            endif()
            _pdfsim_shader_output("${_o}" DXIL "" 0
                "Compiling ${_lang} ${arg_STAGE} shader ${_out_rel}.dxc-hv${_hv}.dxil (DXC)"
                "${PDFSIM_DXC_DRIVER}"
                COMMAND "${PDFSIM_DXC_DRIVER}" ${_common} -HV ${_hv} -Wno-ignored-attributes
                        ${_dbg} --depfile "${_o}.d" -Fo "${_o}" "${_src}")
            list(APPEND _outputs "${_o}")
            list(APPEND _props PDFSIM_DXIL_FILE_DXC${_suffix} "${_o}")
        endforeach()
    endif()

    # --- Slang: HLSL mode and Slang mode, SPIR-V --------------------------------------------
    if("SLANG" IN_LIST _compilers)
        if(_client STREQUAL "vulkan1.0")
            set(_profile spirv_1_0)
        elseif(_client STREQUAL "vulkan1.1")
            set(_profile spirv_1_3)
        elseif(_client STREQUAL "vulkan1.2")
            set(_profile spirv_1_5)
        else()
            set(_profile spirv_1_6)
        endif()
        set(_dbg "")
        set(_no_val 0)
        if(_debug)
            set(_dbg -g)
            set(_no_val 1)
        endif()
        foreach(_mode hlsl slang)
            set(_o "${_out_base}.slang-${_mode}.spv")
            string(TOUPPER "${_mode}" _MODE)
            set(_suffix "")
            if(_mode STREQUAL "slang")
                set(_suffix _SLANG)
            endif()
            _pdfsim_shader_output("${_o}" SPIRV "${_val_env}" ${_no_val}
                "Compiling ${_lang} ${arg_STAGE} shader ${_out_rel}.slang-${_mode}.spv (Slang)"
                "${PDFSIM_SLANG_DRIVER}"
                COMMAND "${PDFSIM_SLANG_DRIVER}" -lang ${_mode} -target spirv -profile ${_profile}
                        -entry "${_entry}" -stage "${_slang_stage_${arg_STAGE}}" ${_inc_args} ${_def_args}
                        ${_dbg} ${arg_SLANG_FLAGS} --depfile "${_o}.d" -o "${_o}" "${_src}"
                POST "${PDFSIM_SLANG_DRIVER}" --opsource-unknown "${_o}" "${_o}")
            list(APPEND _outputs "${_o}")
            list(APPEND _props PDFSIM_SPIRV_FILE_SLANG${_suffix} "${_o}")
        endforeach()
    endif()

    add_custom_target("${target}" ALL DEPENDS ${_outputs})
    list(GET _outputs 0 _first)
    set_target_properties("${target}" PROPERTIES
        PDFSIM_SPIRV_FILE "${_first}"
        PDFSIM_OUTPUT_FILES "${_outputs}"
        ${_props})
endfunction()

cmake_policy(POP)
