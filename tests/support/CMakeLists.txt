# Vulkan compute harness for the tests (pdfsim_vk_test_support) and its self-test.
# Created only when PDFSIM_GPU_TESTS is on; the top-level project sets it (undefined counts as ON).
if(DEFINED PDFSIM_GPU_TESTS AND NOT PDFSIM_GPU_TESTS)
  return()
endif()

find_package(Vulkan REQUIRED)

add_library(pdfsim_vk_test_support STATIC vk_compute.cpp vk_compute.hpp)
target_include_directories(pdfsim_vk_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(pdfsim_vk_test_support PUBLIC Vulkan::Vulkan)
target_compile_features(pdfsim_vk_test_support PUBLIC cxx_std_17)
target_compile_options(pdfsim_vk_test_support PRIVATE -Wall -Wextra -Werror)

# ---- self-test: two SPIR-V builds of one GLSL shader, validated with spirv-val at build time
find_program(PDFSIM_GLSLANG_VALIDATOR NAMES glslangValidator)
find_program(PDFSIM_SPIRV_VAL NAMES spirv-val)
if(NOT PDFSIM_GLSLANG_VALIDATOR)
  message(FATAL_ERROR "glslangValidator not found: install glslang-tools")
endif()
if(NOT PDFSIM_SPIRV_VAL)
  message(FATAL_ERROR "spirv-val not found: install spirv-tools")
endif()

set(_pdfsim_vk_selftest_src "${CMAKE_CURRENT_SOURCE_DIR}/vk_compute_selftest.comp")
set(_pdfsim_vk_selftest_spv "${CMAKE_CURRENT_BINARY_DIR}/vk_compute_selftest.spv")
set(_pdfsim_vk_selftest_push_spv "${CMAKE_CURRENT_BINARY_DIR}/vk_compute_selftest_push.spv")

# Compiles to a temporary file and renames it only after spirv-val accepts it, so a rejected
# binary never looks up to date.
function(_pdfsim_vk_selftest_shader out)
  add_custom_command(
    OUTPUT "${out}"
    COMMAND "${PDFSIM_GLSLANG_VALIDATOR}" -V --target-env vulkan1.2 ${ARGN}
            -o "${out}.tmp" "${_pdfsim_vk_selftest_src}"
    COMMAND "${PDFSIM_SPIRV_VAL}" --target-env vulkan1.2 "${out}.tmp"
    COMMAND "${CMAKE_COMMAND}" -E rename "${out}.tmp" "${out}"
    DEPENDS "${_pdfsim_vk_selftest_src}"
    COMMENT "glslangValidator + spirv-val: ${out}"
    VERBATIM)
endfunction()
_pdfsim_vk_selftest_shader("${_pdfsim_vk_selftest_spv}")
_pdfsim_vk_selftest_shader("${_pdfsim_vk_selftest_push_spv}" -DPDFSIM_SELFTEST_PUSH)

find_package(Catch2 2 CONFIG REQUIRED)
include(Catch)

add_executable(pdfsim_vk_selftest
  vk_compute_selftest.cpp
  "${_pdfsim_vk_selftest_spv}"
  "${_pdfsim_vk_selftest_push_spv}")
target_link_libraries(pdfsim_vk_selftest PRIVATE pdfsim_vk_test_support Catch2::Catch2)
target_compile_options(pdfsim_vk_selftest PRIVATE -Wall -Wextra -Werror)
target_compile_definitions(pdfsim_vk_selftest PRIVATE
  "PDFSIM_VK_SELFTEST_SPV=\"${_pdfsim_vk_selftest_spv}\""
  "PDFSIM_VK_SELFTEST_PUSH_SPV=\"${_pdfsim_vk_selftest_push_spv}\"")

# Catch2 2.13.10 (Debian bookworm) discovers tests after the build (POST_BUILD) and has no
# DISCOVERY_MODE keyword: passing "DISCOVERY_MODE PRE_TEST" would only add a meaningless test
# property. Listing the tests runs the executable without touching Vulkan.
catch_discover_tests(pdfsim_vk_selftest PROPERTIES LABELS gpu)
