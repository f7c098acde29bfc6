# tests/sample_scene: the Vulkan sample's scene half (integration_samples/vulkan_gbuffer/scene and
# shaders/scene_*.h) on the CPU: the portable headers compiled as C++ against independent
# references (brute force, double-precision geometry, quadrature, closed forms, chi-square), the
# loader's errors, the export round trip, a seeded fuzz test over the built-in scene files, and the
# same headers compiled as GLSL and HLSL.
if(NOT TARGET vgb_scene)
    add_subdirectory("${PROJECT_SOURCE_DIR}/integration_samples/vulkan_gbuffer/scene"
                     "${CMAKE_BINARY_DIR}/vgb_scene_for_tests")
endif()

pdfsim_add_catch_test(pdfsim_sample_scene_tests LABEL cpu
    SOURCES
        sample_scene_support.cpp
        test_bvh.cpp
    LIBS vgb_scene)
