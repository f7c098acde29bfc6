# pdfsim tests. Each tests/<name>/CMakeLists.txt is added below; it defines its own
# targets, usually with pdfsim_add_catch_test(), and labels its tests cpu or gpu.
find_package(Catch2 2 CONFIG REQUIRED)
include(Catch)

# Catch2's main(), compiled once and linked into every test executable.
add_library(pdfsim_catch_main OBJECT catch_main.cpp)
target_link_libraries(pdfsim_catch_main PUBLIC Catch2::Catch2 PRIVATE pdfsim_sanitizers)

# Catch2 v2's catch_discover_tests() (2.13.10 on Debian 12) only knows the POST_BUILD
# discovery: it has no DISCOVERY_MODE option. _pdfsim_catch_discover_pre_test() does
# what DISCOVERY_MODE PRE_TEST does in Catch2 v3 and CMake's gtest_discover_tests():
# the test list is read when ctest runs (and again whenever the executable is newer
# than the list), with ctest's environment, so the build never runs a test binary.
function(_pdfsim_catch_discover_pre_test target)
    cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "PROPERTIES")
    set(_base "${CMAKE_CURRENT_BINARY_DIR}/${target}")
    set(_include_file "${_base}_include.cmake")
    get_property(_multi GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
    if(_multi)
        set(_tests_file "${_base}_tests-$<CONFIG>.cmake")
        set(_impl_file "${_base}_include-$<CONFIG>.cmake")
    else()
        set(_tests_file "${_base}_tests.cmake")
        set(_impl_file "${_include_file}")
    endif()
    # Bracket arguments keep the values intact in the generated script.
    string(CONCAT _script
        "set(_exe [==[$<TARGET_FILE:${target}>]==])\n"
        "set(_list [==[${_tests_file}]==])\n"
        "if(NOT EXISTS \"\${_exe}\")\n"
        "  add_test([==[${target}_NOT_BUILT]==] [==[${target}_NOT_BUILT]==])\n"
        "  return()\n"
        "endif()\n"
        "if(NOT EXISTS \"\${_list}\" OR \"\${_exe}\" IS_NEWER_THAN \"\${_list}\")\n"
        "  function(_pdfsim_discover)\n"
        "    set(TEST_TARGET [==[${target}]==])\n"
        "    set(TEST_EXECUTABLE \"\${_exe}\")\n"
        "    set(TEST_EXECUTOR [==[$<TARGET_PROPERTY:${target},CROSSCOMPILING_EMULATOR>]==])\n"
        "    set(TEST_WORKING_DIR [==[${CMAKE_CURRENT_BINARY_DIR}]==])\n"
        "    set(TEST_PROPERTIES [==[${arg_PROPERTIES}]==])\n"
        "    set(TEST_EXTRA_ARGS -w NoTests)\n"
        "    set(TEST_LIST [==[${target}_TESTS]==])\n"
        "    set(CTEST_FILE \"\${_list}\")\n"
        "    include([==[${_CATCH_DISCOVER_TESTS_SCRIPT}]==])\n"
        "  endfunction()\n"
        "  _pdfsim_discover()\n"
        "endif()\n"
        "include(\"\${_list}\")\n")
    file(GENERATE OUTPUT "${_impl_file}" CONTENT "${_script}")
    if(_multi)
        file(WRITE "${_include_file}"
            "if(CTEST_CONFIGURATION_TYPE)\n"
            "  include([==[${_base}_include-]==]\${CTEST_CONFIGURATION_TYPE}.cmake)\n"
            "else()\n"
            "  message(WARNING \"${target}: run ctest with -C <config>\")\n"
            "endif()\n")
    endif()
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_include_file}")
endfunction()

# pdfsim_add_catch_test(<name> LABEL cpu|gpu SOURCES <src>... [LIBS <lib>...])
#   Creates the test executable <name> (pdfsim::pdfsim, pdfsim_warnings, Catch2 and
#   pdfsim_catch_main linked in, so the sources must not define CATCH_CONFIG_MAIN)
#   and registers its Catch2 test cases with ctest under the label. With
#   PDFSIM_GPU_TESTS=OFF a LABEL gpu call creates nothing.
function(pdfsim_add_catch_test name)
    cmake_parse_arguments(PARSE_ARGV 1 arg "" "LABEL" "SOURCES;LIBS")
    if(arg_UNPARSED_ARGUMENTS)
        message(FATAL_ERROR "pdfsim_add_catch_test(${name}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
    endif()
    if(NOT arg_LABEL MATCHES "^(cpu|gpu)$")
        message(FATAL_ERROR "pdfsim_add_catch_test(${name}): LABEL must be cpu or gpu")
    endif()
    if(NOT arg_SOURCES)
        message(FATAL_ERROR "pdfsim_add_catch_test(${name}): SOURCES is required")
    endif()
    if(arg_LABEL STREQUAL "gpu" AND NOT PDFSIM_GPU_TESTS)
        return()
    endif()
    add_executable(${name} ${arg_SOURCES})
    target_link_libraries(${name} PRIVATE
        pdfsim::pdfsim pdfsim_warnings pdfsim_catch_main Catch2::Catch2 ${arg_LIBS})
    _pdfsim_catch_discover_pre_test(${name} PROPERTIES LABELS ${arg_LABEL})
endfunction()

# The subfolders, written by the people who own them.
file(GLOB _pdfsim_test_lists LIST_DIRECTORIES false CONFIGURE_DEPENDS
    RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}"
    "${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt")
list(SORT _pdfsim_test_lists)
foreach(_list IN LISTS _pdfsim_test_lists)
    get_filename_component(_dir "${_list}" DIRECTORY)
    add_subdirectory("${_dir}")
endforeach()

# The package test: install this build, then configure, build and run
# integration_samples/minimal_consumer against the installed package.
if(CMAKE_GENERATOR MATCHES "Ninja")
    set(_pdfsim_ninja "${CMAKE_MAKE_PROGRAM}")
else()
    find_program(PDFSIM_NINJA ninja)
    set(_pdfsim_ninja "${PDFSIM_NINJA}")
endif()
add_test(NAME package.install_and_consume
    COMMAND "${CMAKE_COMMAND}"
        "-DPDFSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
        "-DPDFSIM_BINARY_DIR=${PROJECT_BINARY_DIR}"
        "-DPDFSIM_CONFIG=$<CONFIG>"
        "-DPDFSIM_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
        "-DPDFSIM_NINJA=${_pdfsim_ninja}"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake")
set_tests_properties(package.install_and_consume PROPERTIES
    LABELS cpu
    TIMEOUT 600)
