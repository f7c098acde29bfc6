# tests/sample_vulkan: the Vulkan G-buffer sample (integration_samples/vulkan_gbuffer) run as a
# subprocess at small sizes (64x48 .. 128x96, a few frames, a few thousand VPLs) on lavapipe:
#   sample_vulkan_cli_tests   bad input exits 2 naming the option or field (no GPU work);
#                             the trace's metrics on hand-made images; the reference cache
#                             under concurrent writers and readers                        label cpu
#   sample_vulkan_tests       scenes x methods under validation, determinism, GLSL = HLSL,
#                             reference vs closed form and its convergence, contact-shadow
#                             behaviour of the heuristics, bias correction, the error
#                             trace (--trace-reference: errors, cache, seed independence),
#                             --paired-spatial-timing's record and unchanged outputs      label gpu
#   sample_vulkan_ray_query_tests  --shadow-rays ray-query gives the shader BVH's images bit for
#                             bit, on the lavapipe with ray queries that scripts/install-deps.sh
#                             unpacks (PDFSIM_RAY_QUERY_ICD); without it the test
#                             sample_vulkan.ray_query_driver_found fails and says so    label gpu
if(NOT TARGET pdfsim_vulkan_gbuffer)
    return()
endif()
find_package(OpenEXR CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(PNG REQUIRED)

set(_vgb_dir "${PROJECT_SOURCE_DIR}/integration_samples/vulkan_gbuffer")
add_library(sample_vulkan_support STATIC sample_vulkan_support.cpp "${_vgb_dir}/outputs.cpp")
target_include_directories(sample_vulkan_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}" "${_vgb_dir}")
target_link_libraries(sample_vulkan_support PUBLIC OpenEXR::OpenEXR PNG::PNG nlohmann_json::nlohmann_json PRIVATE pdfsim_warnings)
target_compile_definitions(sample_vulkan_support PRIVATE
    "VGB_SAMPLE_EXE=\"$<TARGET_FILE:pdfsim_vulkan_gbuffer>\""
    "VGB_TEST_SCENES=\"${CMAKE_CURRENT_SOURCE_DIR}/scenes\""
    "VGB_TEST_OUT=\"${CMAKE_CURRENT_BINARY_DIR}/runs\"")

pdfsim_add_catch_test(sample_vulkan_cli_tests LABEL cpu
    SOURCES test_cli.cpp test_trace_metrics.cpp "${_vgb_dir}/trace_metrics.cpp"
            test_neighbor_scaling.cpp "${_vgb_dir}/neighbor_scaling.cpp" "${_vgb_dir}/interleaved_order.cpp"
            test_reference_cache.cpp "${_vgb_dir}/reference_cache.cpp"
    LIBS sample_vulkan_support vgb_scene)
if(TARGET sample_vulkan_cli_tests)
    add_dependencies(sample_vulkan_cli_tests pdfsim_vulkan_gbuffer)
endif()
pdfsim_add_catch_test(sample_vulkan_tests LABEL gpu
    SOURCES test_scenes_methods.cpp test_determinism.cpp test_reference.cpp test_behaviour.cpp test_trace.cpp
            test_paired_timing.cpp
    LIBS sample_vulkan_support vgb_scene)
if(TARGET sample_vulkan_tests)
    add_dependencies(sample_vulkan_tests pdfsim_vulkan_gbuffer)
    if(VGB_HAVE_DXC)
        target_compile_definitions(sample_vulkan_tests PRIVATE VGB_HAVE_DXC=1)  # the sample's HLSL was also built by DXC
    endif()
endif()

# The ray-query tests need a driver with VK_KHR_ray_query: Debian 12's lavapipe has none, so they
# run on bookworm-backports' (scripts/install-deps.sh, part 3). Missing is a failure, not a skip.
set(_vgb_rq_icd "${PDFSIM_RAY_QUERY_ICD}")  # tests/tools/hlsl_compilers.cmake
if(PDFSIM_GPU_TESTS)
    set(_vgb_rq_missing "")
    if(NOT EXISTS "${_vgb_rq_icd}")
        set(_vgb_rq_missing "${_vgb_rq_icd}")
        message(WARNING "No lavapipe with ray queries at ${_vgb_rq_icd}: run scripts/install-deps.sh, then configure "
                        "again; until then sample_vulkan.ray_query_driver_found fails.")
    endif()
    add_test(NAME sample_vulkan.ray_query_driver_found
        COMMAND "${CMAKE_COMMAND}" -DCASE=found "-DWHAT=the lavapipe with ray queries" "-DMISSING=${_vgb_rq_missing}" -P "${PROJECT_SOURCE_DIR}/tests/tools/check_tools.cmake")
    set_tests_properties(sample_vulkan.ray_query_driver_found PROPERTIES LABELS gpu)
    if(NOT _vgb_rq_missing)
        pdfsim_add_catch_test(sample_vulkan_ray_query_tests LABEL gpu SOURCES test_ray_query.cpp LIBS sample_vulkan_support)
        add_dependencies(sample_vulkan_ray_query_tests pdfsim_vulkan_gbuffer)
        target_compile_definitions(sample_vulkan_ray_query_tests PRIVATE "VGB_RAY_QUERY_ICD=\"${_vgb_rq_icd}\"")
        if(VGB_HAVE_DXC)
            target_compile_definitions(sample_vulkan_ray_query_tests PRIVATE VGB_HAVE_DXC=1)
        endif()
    endif()
endif()
