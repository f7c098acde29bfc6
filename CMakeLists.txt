cmake_minimum_required(VERSION 3.20)

project(pdfsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(PDFSIM_BUILD_TESTS "Build the pdfsim tests" ON)
option(PDFSIM_BUILD_SAMPLES "Build the integration samples" ON)
option(PDFSIM_SANITIZE "Build the project's own targets with ASan and UBSan" OFF)
option(PDFSIM_GPU_TESTS "Build the tests that need a Vulkan device" ON)

set(PDFSIM_INSTALL_CMAKEDIR "lib/cmake/pdfsim" CACHE STRING
    "Where the pdfsim CMake package files are installed, relative to the prefix")

# ---------------------------------------------------------------------------
# The SDK itself: header only.
# ---------------------------------------------------------------------------
find_package(glm CONFIG REQUIRED)

add_library(pdfsim INTERFACE)
add_library(pdfsim::pdfsim ALIAS pdfsim)
target_include_directories(pdfsim INTERFACE
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/shaders_include>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(pdfsim INTERFACE glm::glm)
target_compile_features(pdfsim INTERFACE cxx_std_17)

# ---------------------------------------------------------------------------
# Build settings for the project's own executables (never installed/exported).
# ---------------------------------------------------------------------------
add_library(pdfsim_sanitizers INTERFACE)
if(PDFSIM_SANITIZE)
    set(_pdfsim_sanitize_flags
        -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    target_compile_options(pdfsim_sanitizers INTERFACE ${_pdfsim_sanitize_flags})
    target_link_options(pdfsim_sanitizers INTERFACE ${_pdfsim_sanitize_flags})
endif()

add_library(pdfsim_warnings INTERFACE)
target_compile_options(pdfsim_warnings INTERFACE
    "$<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall;-Wextra;-Werror>"
    "$<$<CXX_COMPILER_ID:MSVC>:/W4;/WX>")
target_link_libraries(pdfsim_warnings INTERFACE pdfsim_sanitizers)

# ---------------------------------------------------------------------------
# Shader tooling. pdfsim_add_shader() looks glslangValidator and spirv-val up
# itself when it is first called; they are only required up front when parts
# of the build that compile shaders are on.
# ---------------------------------------------------------------------------
if(PDFSIM_BUILD_TESTS OR PDFSIM_BUILD_SAMPLES)
    find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
    find_program(PDFSIM_SPIRV_VAL spirv-val REQUIRED)
endif()
set(PDFSIM_SHADER_INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/shaders_include")
include(cmake/PdfsimShaders.cmake)
# DXC and Slang beside glslang for the project's own HLSL (test tooling, never installed):
# sets PDFSIM_HLSL_COMPILERS for pdfsim_add_shader(... COMPILERS ${PDFSIM_HLSL_COMPILERS}).
if(PDFSIM_BUILD_TESTS OR PDFSIM_BUILD_SAMPLES)
    include(tests/tools/hlsl_compilers.cmake)
endif()

# ---------------------------------------------------------------------------
# Samples and tests.
# ---------------------------------------------------------------------------
if(PDFSIM_BUILD_SAMPLES)
    file(GLOB _pdfsim_sample_lists LIST_DIRECTORIES false CONFIGURE_DEPENDS
        RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}"
        "${CMAKE_CURRENT_SOURCE_DIR}/integration_samples/*/CMakeLists.txt")
    list(SORT _pdfsim_sample_lists)
    foreach(_list IN LISTS _pdfsim_sample_lists)
        get_filename_component(_dir "${_list}" DIRECTORY)
        # minimal_consumer is a standalone consumer of the installed package,
        # built by the package test.
        if(NOT _dir STREQUAL "integration_samples/minimal_consumer")
            add_subdirectory("${_dir}")
        endif()
    endforeach()
endif()

if(PDFSIM_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()

# ---------------------------------------------------------------------------
# Install and package.
# ---------------------------------------------------------------------------
# Both trees merge into <prefix>/include/pdfsim.
install(DIRECTORY include/pdfsim DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(DIRECTORY shaders_include/pdfsim DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
# The MIT license asks that its notice travel with every copy (share/doc/pdfsim/LICENSE by default).
install(FILES LICENSE DESTINATION "${CMAKE_INSTALL_DOCDIR}")

install(TARGETS pdfsim EXPORT pdfsimTargets)
install(EXPORT pdfsimTargets
    NAMESPACE pdfsim::
    FILE pdfsimTargets.cmake
    DESTINATION "${PDFSIM_INSTALL_CMAKEDIR}")

configure_package_config_file(
    "${CMAKE_CURRENT_SOURCE_DIR}/cmake/pdfsimConfig.cmake.in"
    "${CMAKE_CURRENT_BINARY_DIR}/pdfsimConfig.cmake"
    INSTALL_DESTINATION "${PDFSIM_INSTALL_CMAKEDIR}"
    PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(
    "${CMAKE_CURRENT_BINARY_DIR}/pdfsimConfigVersion.cmake"
    VERSION "${PROJECT_VERSION}"
    COMPATIBILITY SameMajorVersion
    ARCH_INDEPENDENT)
install(FILES
    "${CMAKE_CURRENT_BINARY_DIR}/pdfsimConfig.cmake"
    "${CMAKE_CURRENT_BINARY_DIR}/pdfsimConfigVersion.cmake"
    cmake/PdfsimShaders.cmake
    DESTINATION "${PDFSIM_INSTALL_CMAKEDIR}")
