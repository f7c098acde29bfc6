# PdfsimShaders.cmake - compile pdfsim shaders to SPIR-V with glslangValidator.
#
#   pdfsim_add_shader(<target>
#       SOURCE <file>                 # relative paths: to CMAKE_CURRENT_SOURCE_DIR
#       LANG GLSL|HLSL
#       STAGE <stage>                 # glslang -S value: comp, vert, frag, ...
#       [ENTRY <name>]                # HLSL entry point (default main); GLSL must use main
#       [OUTPUT <path.spv>]           # default ${CMAKE_CURRENT_BINARY_DIR}/<target>.spv;
#                                     # relative paths: to CMAKE_CURRENT_BINARY_DIR
#       [DEFINES A=1 B ...]           # passed as -DA=1 -DB
#       [INCLUDE_DIRS <dir>...]       # passed as -I<dir>, before the pdfsim include dir
#       [TARGET_ENV <env>...])        # glslang --target-env values; default vulkan1.2 for
#                                     # GLSL, vulkan1.1 for HLSL (glslang's HLSL front end
#                                     # emits BufferBlock, which SPIR-V 1.4+ forbids)
#
# Adds a custom command that compiles <file> (with a depfile, so edits to included
# headers rebuild it) and then validates the result with spirv-val for the same
# target environment, plus a custom target <target> in ALL that depends on the .spv.
# The target property PDFSIM_SPIRV_FILE holds the absolute path of the .spv, e.g.
# for tests: $<TARGET_PROPERTY:<target>,PDFSIM_SPIRV_FILE>.
#
# The pdfsim shader include dir (PDFSIM_SHADER_INCLUDE_DIR: <source>/shaders_include
# in the pdfsim build, <prefix>/include when installed) is always passed with -I, so
# shaders write #include "pdfsim/pdfsim.glsl" or #include "pdfsim/pdfsim.hlsli".
#
# Tools: PDFSIM_GLSLANG_VALIDATOR and PDFSIM_SPIRV_VAL (cache variables; set them to
# override the search, which also looks next to FindVulkan's glslangValidator and in
# $VULKAN_SDK/bin).

# --- Script mode: the validation step of the custom command ------------------
# cmake -D_PDFSIM_VALIDATE_SPV=<spv> -D_PDFSIM_SPIRV_VAL=<exe> -D_PDFSIM_VAL_ENV=<env> -P <this>
# On failure the .spv is removed, so the next build compiles it again instead of
# finding an up-to-date but invalid output.
if(CMAKE_SCRIPT_MODE_FILE AND DEFINED _PDFSIM_VALIDATE_SPV)
    if(NOT EXISTS "${_PDFSIM_VALIDATE_SPV}")
        message(FATAL_ERROR "pdfsim_add_shader: glslangValidator wrote no ${_PDFSIM_VALIDATE_SPV}")
    endif()
    execute_process(
        COMMAND "${_PDFSIM_SPIRV_VAL}" --target-env "${_PDFSIM_VAL_ENV}" "${_PDFSIM_VALIDATE_SPV}"
        RESULT_VARIABLE _pdfsim_rc)
    if(NOT _pdfsim_rc EQUAL 0)
        file(REMOVE "${_PDFSIM_VALIDATE_SPV}")
        message(FATAL_ERROR
            "pdfsim_add_shader: spirv-val --target-env ${_PDFSIM_VAL_ENV} rejected "
            "${_PDFSIM_VALIDATE_SPV} (result: ${_pdfsim_rc}); the file was removed")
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

function(pdfsim_add_shader target)
    cmake_parse_arguments(PARSE_ARGV 1 arg
        ""
        "SOURCE;LANG;STAGE;ENTRY;OUTPUT"
        "DEFINES;INCLUDE_DIRS;TARGET_ENV")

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

    string(TOUPPER "${arg_LANG}" _lang)
    if(NOT _lang MATCHES "^(GLSL|HLSL)$")
        message(FATAL_ERROR "pdfsim_add_shader(${target}): LANG must be GLSL or HLSL, not '${arg_LANG}'")
    endif()

    get_filename_component(_src "${arg_SOURCE}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    if(NOT EXISTS "${_src}")
        message(FATAL_ERROR "pdfsim_add_shader(${target}): SOURCE ${_src} does not exist")
    endif()

    if(arg_OUTPUT)
        get_filename_component(_out "${arg_OUTPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
    else()
        set(_out "${CMAKE_CURRENT_BINARY_DIR}/${target}.spv")
    endif()
    get_filename_component(_out_dir "${_out}" DIRECTORY)
    set(_depfile "${_out}.d")

    # --- tools -----------------------------------------------------------------
    set(_hints "")
    if(Vulkan_GLSLANG_VALIDATOR_EXECUTABLE)
        get_filename_component(_dir "${Vulkan_GLSLANG_VALIDATOR_EXECUTABLE}" DIRECTORY)
        list(APPEND _hints "${_dir}")
    endif()
    if(DEFINED ENV{VULKAN_SDK})
        list(APPEND _hints "$ENV{VULKAN_SDK}/bin")
    endif()
    find_program(PDFSIM_GLSLANG_VALIDATOR NAMES glslangValidator glslang HINTS ${_hints}
        DOC "glslangValidator used by pdfsim_add_shader()")
    if(NOT PDFSIM_GLSLANG_VALIDATOR)
        message(FATAL_ERROR
            "pdfsim_add_shader(${target}): glslangValidator not found. Install it "
            "(Debian/Ubuntu: apt-get install glslang-tools; or the Vulkan SDK) or pass "
            "-DPDFSIM_GLSLANG_VALIDATOR=/path/to/glslangValidator.")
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

    # --- glslangValidator arguments --------------------------------------------------
    set(_args --quiet)
    if(_lang STREQUAL "HLSL")
        if(arg_ENTRY)
            set(_entry "${arg_ENTRY}")
        else()
            set(_entry main)
        endif()
        list(APPEND _args -D -V -S "${arg_STAGE}" -e "${_entry}")
    else()
        if(arg_ENTRY AND NOT arg_ENTRY STREQUAL "main")
            message(FATAL_ERROR "pdfsim_add_shader(${target}): GLSL shaders use main(), not ENTRY ${arg_ENTRY}")
        endif()
        list(APPEND _args -V -S "${arg_STAGE}")
    endif()
    foreach(_e IN LISTS _envs)
        list(APPEND _args --target-env "${_e}")
    endforeach()
    foreach(_dir IN LISTS arg_INCLUDE_DIRS)
        get_filename_component(_dir "${_dir}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
        list(APPEND _args "-I${_dir}")
    endforeach()
    get_property(_pdfsim_inc GLOBAL PROPERTY PDFSIM_SHADER_INCLUDE_DIR)
    list(APPEND _args "-I${_pdfsim_inc}")
    foreach(_def IN LISTS arg_DEFINES)
        list(APPEND _args "-D${_def}")
    endforeach()

    file(RELATIVE_PATH _out_rel "${CMAKE_BINARY_DIR}" "${_out}")
    add_custom_command(
        OUTPUT "${_out}"
        # glslangValidator exits 0 when it cannot open its output file: make the folder.
        COMMAND "${CMAKE_COMMAND}" -E make_directory "${_out_dir}"
        COMMAND "${PDFSIM_GLSLANG_VALIDATOR}" ${_args} -o "${_out}" --depfile "${_depfile}" "${_src}"
        COMMAND "${CMAKE_COMMAND}"
                "-D_PDFSIM_VALIDATE_SPV=${_out}"
                "-D_PDFSIM_SPIRV_VAL=${PDFSIM_SPIRV_VAL}"
                "-D_PDFSIM_VAL_ENV=${_val_env}"
                -P "${CMAKE_CURRENT_FUNCTION_LIST_FILE}"
        MAIN_DEPENDENCY "${_src}"
        DEPENDS "${PDFSIM_GLSLANG_VALIDATOR}" "${PDFSIM_SPIRV_VAL}"
        DEPFILE "${_depfile}"
        WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
        COMMENT "Compiling ${_lang} ${arg_STAGE} shader ${_out_rel}"
        VERBATIM)

    add_custom_target("${target}" ALL DEPENDS "${_out}")
    set_target_properties("${target}" PROPERTIES PDFSIM_SPIRV_FILE "${_out}")
endfunction()

cmake_policy(POP)
