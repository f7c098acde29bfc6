# ctest package.install_and_consume:
#   cmake -DPDFSIM_SOURCE_DIR=<src> -DPDFSIM_BINARY_DIR=<build> [-DPDFSIM_CONFIG=<cfg>]
#         [-DPDFSIM_CXX_COMPILER=<c++>] [-DPDFSIM_NINJA=<ninja>] -P package_test.cmake
# (a) installs <build> into <build>/package_test/prefix, (b) configures
# integration_samples/minimal_consumer against it (Ninja) in <build>/package_test/build,
# (c) builds it (C++ and both shaders through the installed pdfsim_add_shader),
# (d) runs the consumer. Also checks that the LICENSE is installed unchanged. Any failing step
# fails the test; its output is in the log.
cmake_minimum_required(VERSION 3.20)

foreach(_var PDFSIM_SOURCE_DIR PDFSIM_BINARY_DIR)
    if(NOT ${_var})
        message(FATAL_ERROR "package_test.cmake: -D${_var}=... is required")
    endif()
endforeach()

set(_root "${PDFSIM_BINARY_DIR}/package_test")
set(_prefix "${_root}/prefix")
set(_build "${_root}/build")
set(_consumer "${PDFSIM_SOURCE_DIR}/integration_samples/minimal_consumer")

function(_step name)
    string(REPLACE ";" " " _shown "${ARGN}")
    message(STATUS "package test: ${name}: ${_shown}")
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc)
    if(NOT _rc EQUAL 0)
        message(FATAL_ERROR "package test: step '${name}' failed (${_rc}): ${_shown}")
    endif()
endfunction()

# Start clean, so files removed from the SDK do not linger in the prefix.
file(REMOVE_RECURSE "${_root}")

set(_install_args --install "${PDFSIM_BINARY_DIR}" --prefix "${_prefix}")
if(PDFSIM_CONFIG)
    list(APPEND _install_args --config "${PDFSIM_CONFIG}")
endif()
_step(install "${CMAKE_COMMAND}" ${_install_args})

# The license travels with the package (MIT: the notice in all copies), unchanged.
file(GLOB_RECURSE _licenses "${_prefix}/*/LICENSE")
list(LENGTH _licenses _n_licenses)
if(NOT _n_licenses EQUAL 1)
    message(FATAL_ERROR "package test: expected one installed LICENSE under ${_prefix}, found ${_n_licenses}: ${_licenses}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${_licenses}" "${PDFSIM_SOURCE_DIR}/LICENSE"
    RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "package test: the installed ${_licenses} differs from ${PDFSIM_SOURCE_DIR}/LICENSE")
endif()

set(_configure_args -S "${_consumer}" -B "${_build}" -G Ninja
    "-DCMAKE_PREFIX_PATH=${_prefix}"
    # Only the installed package may be found, not this build tree's export.
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(PDFSIM_NINJA)
    list(APPEND _configure_args "-DCMAKE_MAKE_PROGRAM=${PDFSIM_NINJA}")
endif()
if(PDFSIM_CXX_COMPILER)
    list(APPEND _configure_args "-DCMAKE_CXX_COMPILER=${PDFSIM_CXX_COMPILER}")
endif()
_step(configure "${CMAKE_COMMAND}" ${_configure_args})

_step(build "${CMAKE_COMMAND}" --build "${_build}")

foreach(_spv consumer_comp.spv consumer_hlsl.spv)
    if(NOT EXISTS "${_build}/${_spv}")
        message(FATAL_ERROR "package test: the consumer build made no ${_build}/${_spv}")
    endif()
endforeach()

# The shaders' depfiles: after an installed pdfsim header changes, the build must recompile
# both shaders (and only then is the consumer up to date again).
set(_ninja "${PDFSIM_NINJA}")
if(NOT _ninja)
    find_program(_ninja ninja REQUIRED)
endif()
file(TOUCH "${_prefix}/include/pdfsim/vmf.h")
execute_process(COMMAND "${_ninja}" -C "${_build}" -n OUTPUT_VARIABLE _dry RESULT_VARIABLE _rc)
foreach(_spv consumer_comp.spv consumer_hlsl.spv)
    if(NOT _rc EQUAL 0 OR NOT _dry MATCHES "${_spv}")
        message(FATAL_ERROR "package test: touching pdfsim/vmf.h does not rebuild ${_spv} (depfile):\n${_dry}")
    endif()
endforeach()
_step(rebuild "${CMAKE_COMMAND}" --build "${_build}")
execute_process(COMMAND "${_ninja}" -C "${_build}" -n OUTPUT_VARIABLE _dry)
if(_dry MATCHES "\\.spv")
    message(FATAL_ERROR "package test: the shaders are still out of date after the rebuild:\n${_dry}")
endif()

_step(run "${_build}/pdfsim_minimal_consumer")
message(STATUS "package test: passed")
