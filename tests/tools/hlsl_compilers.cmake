# tests/tools/hlsl_compilers.cmake - DXC and Slang for the project's own shaders (test tooling).
# Included from the top-level CMakeLists.txt before the samples and tests, so that every
# pdfsim_add_shader() call can write COMPILERS ${PDFSIM_HLSL_COMPILERS}.
#
# scripts/install-deps.sh unpacks the pinned wheels into PDFSIM_TOOLS_DIR
# (default ${XDG_CACHE_HOME:-$HOME/.cache}/pdfsim-tools). Found there, this file builds the
# drivers pdfsim_dxc and pdfsim_slangc (tests/tools/*.cpp) and sets
#   PDFSIM_DXC_DRIVER, PDFSIM_SLANG_DRIVER   the driver targets, for pdfsim_add_shader()
#   PDFSIM_HLSL_COMPILERS                    GLSLANG;DXC;SLANG
# Not found (or -DPDFSIM_DXC_SLANG=OFF): PDFSIM_HLSL_COMPILERS is GLSLANG. With the option
# on, a missing compiler is not a skip: the test tools.dxc_and_slang_found fails and says to
# run scripts/install-deps.sh, and so do the GPU parity cases of the missing compilers.
option(PDFSIM_DXC_SLANG
    "Compile every HLSL test shader with DXC and Slang as well as glslang (scripts/install-deps.sh fetches them)"
    ON)

if(DEFINED ENV{PDFSIM_TOOLS_DIR})
    set(_pdfsim_tools_default "$ENV{PDFSIM_TOOLS_DIR}")
elseif(DEFINED ENV{XDG_CACHE_HOME})
    set(_pdfsim_tools_default "$ENV{XDG_CACHE_HOME}/pdfsim-tools")
else()
    set(_pdfsim_tools_default "$ENV{HOME}/.cache/pdfsim-tools")
endif()
set(PDFSIM_TOOLS_DIR "${_pdfsim_tools_default}" CACHE PATH
    "Where scripts/install-deps.sh put DXC and Slang (PDFSIM_TOOLS_DIR in its environment)")

# Pinned versions: the folders install-deps.sh writes, named in scripts/tool-pins.sh (read here
# line by line: pdfsim_<name>="<value>").
set(_pdfsim_pins_file "${PROJECT_SOURCE_DIR}/scripts/tool-pins.sh")
set_property(DIRECTORY "${PROJECT_SOURCE_DIR}" APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_pdfsim_pins_file}")
file(STRINGS "${_pdfsim_pins_file}" _pdfsim_pins REGEX "^pdfsim_[a-z_]+=\"[^\"]*\"")
foreach(_pin IN LISTS _pdfsim_pins)
    string(REGEX MATCH "^(pdfsim_[a-z_]+)=\"([^\"]*)\"" _m "${_pin}")
    set(_pin_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
endforeach()
foreach(_name dxc_folder slang_version slang_folder lavapipe_rq_folder)
    if(NOT _pin_pdfsim_${_name})
        message(FATAL_ERROR "${_pdfsim_pins_file}: no pdfsim_${_name}=\"...\" line")
    endif()
endforeach()
set(PDFSIM_DXC_DIR "${PDFSIM_TOOLS_DIR}/${_pin_pdfsim_dxc_folder}")
set(PDFSIM_SLANG_DIR "${PDFSIM_TOOLS_DIR}/${_pin_pdfsim_slang_folder}")
# The Vulkan sample's ray-query tests run on this ICD (install-deps.sh, part 3).
set(PDFSIM_RAY_QUERY_ICD "${PDFSIM_TOOLS_DIR}/${_pin_pdfsim_lavapipe_rq_folder}/lvp_icd.json")
set(PDFSIM_DXC_LIBRARY "${PDFSIM_DXC_DIR}/lib/libdxcompiler.so")
set(PDFSIM_SLANG_LIBRARY "${PDFSIM_SLANG_DIR}/lib/libslang-compiler.so.0.${_pin_pdfsim_slang_version}")

set(PDFSIM_HLSL_COMPILERS GLSLANG)
set(PDFSIM_DXC_SLANG_MISSING "")
if(PDFSIM_DXC_SLANG)
    foreach(_f "${PDFSIM_DXC_DIR}/include/dxcapi.h" "${PDFSIM_DXC_LIBRARY}"
               "${PDFSIM_SLANG_DIR}/include/slang.h" "${PDFSIM_SLANG_LIBRARY}")
        if(NOT EXISTS "${_f}")
            list(APPEND PDFSIM_DXC_SLANG_MISSING "${_f}")
        endif()
    endforeach()
    if(PDFSIM_DXC_SLANG_MISSING)
        message(WARNING
            "DXC/Slang not found (missing: ${PDFSIM_DXC_SLANG_MISSING}). Run scripts/install-deps.sh, "
            "then configure again; until then the shaders are built with glslang only and the test "
            "tools.dxc_and_slang_found fails. (-DPDFSIM_DXC_SLANG=OFF builds glslang only, on purpose.)")
    else()
        # Test tooling, not SDK code: own warning flags, no sanitizers (the drivers dlopen
        # third-party libraries whose allocations ASan would report).
        set(_pdfsim_tool_flags "$<$<CXX_COMPILER_ID:GNU,Clang>:-Wall;-Wextra;-Werror>")
        add_executable(pdfsim_dxc "${CMAKE_CURRENT_LIST_DIR}/pdfsim_dxc.cpp")
        target_include_directories(pdfsim_dxc SYSTEM PRIVATE "${PDFSIM_DXC_DIR}/include")
        target_compile_definitions(pdfsim_dxc PRIVATE "PDFSIM_DXC_DEFAULT_LIBRARY=\"${PDFSIM_DXC_LIBRARY}\"")
        target_compile_options(pdfsim_dxc PRIVATE ${_pdfsim_tool_flags})
        target_link_libraries(pdfsim_dxc PRIVATE ${CMAKE_DL_LIBS})

        add_executable(pdfsim_slangc "${CMAKE_CURRENT_LIST_DIR}/pdfsim_slangc.cpp")
        target_include_directories(pdfsim_slangc SYSTEM PRIVATE "${PDFSIM_SLANG_DIR}/include")
        target_compile_definitions(pdfsim_slangc PRIVATE "PDFSIM_SLANG_DEFAULT_LIBRARY=\"${PDFSIM_SLANG_LIBRARY}\"")
        target_compile_options(pdfsim_slangc PRIVATE ${_pdfsim_tool_flags})
        target_link_libraries(pdfsim_slangc PRIVATE ${CMAKE_DL_LIBS})

        set(PDFSIM_DXC_DRIVER pdfsim_dxc)
        set(PDFSIM_SLANG_DRIVER pdfsim_slangc)
        set(PDFSIM_HLSL_COMPILERS GLSLANG DXC SLANG)
    endif()
endif()
# What the project's own HLSL shaders get besides COMPILERS: every DXC warning is an error
# (the SDK headers must stay clean under -Wall), and so is every Slang warning.
set(PDFSIM_TEST_DXC_FLAGS -Wall -WX)
set(PDFSIM_TEST_SLANG_FLAGS -warnings-as-errors all)
