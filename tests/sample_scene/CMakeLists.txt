# tests/sample_scene: the Vulkan sample's scene half (integration_samples/vulkan_gbuffer/scene and
# shaders/scene_*.h) on the CPU: the portable headers compiled as C++ against independent
# references (brute force, double-precision geometry, quadrature, closed forms, chi-square), the
# loader's errors, the export round trip, a seeded fuzz test over the built-in scene files, and the
# same headers compiled as GLSL and HLSL.
if(NOT TARGET vgb_scene)
    add_subdirectory("${PROJECT_SOURCE_DIR}/integration_samples/vulkan_gbuffer/scene"
                     "${CMAKE_BINARY_DIR}/vgb_scene_for_tests")
endif()

find_package(nlohmann_json 3 CONFIG REQUIRED)  # the export test reads the JSON back
pdfsim_add_catch_test(pdfsim_sample_scene_tests LABEL cpu
    SOURCES
        sample_scene_support.cpp
        test_animation.cpp
        test_brdf.cpp
        test_bvh.cpp
        test_export.cpp
        test_fuzz.cpp
        test_lights.cpp
        test_loader.cpp
    LIBS vgb_scene nlohmann_json::nlohmann_json)

# The same headers as GLSL and HLSL: built and validated (spirv-val) with the project's HLSL
# compilers; a header outside the portable subset fails the build.
set(_vgb_shader_dir "${PROJECT_SOURCE_DIR}/integration_samples/vulkan_gbuffer/shaders")
pdfsim_add_shader(pdfsim_sample_scene_headers_glsl SOURCE scene_headers.comp LANG GLSL STAGE comp
    OUTPUT spv/scene_headers_glsl.spv INCLUDE_DIRS "${_vgb_shader_dir}")
pdfsim_add_shader(pdfsim_sample_scene_headers_hlsl SOURCE scene_headers.hlsl LANG HLSL STAGE comp
    OUTPUT spv/scene_headers_hlsl.spv INCLUDE_DIRS "${_vgb_shader_dir}"
    COMPILERS ${PDFSIM_HLSL_COMPILERS} DXC_FLAGS ${PDFSIM_TEST_DXC_FLAGS} SLANG_FLAGS ${PDFSIM_TEST_SLANG_FLAGS})

# GPU: the same headers run on the device (lavapipe in CI) against their C++ build.
pdfsim_add_shader(pdfsim_sample_scene_parity_glsl SOURCE scene_parity.comp LANG GLSL STAGE comp
    OUTPUT spv/scene_parity_glsl.spv INCLUDE_DIRS "${_vgb_shader_dir}" "${CMAKE_CURRENT_SOURCE_DIR}")
pdfsim_add_shader(pdfsim_sample_scene_parity_hlsl SOURCE scene_parity.hlsl LANG HLSL STAGE comp
    OUTPUT spv/scene_parity_hlsl.spv INCLUDE_DIRS "${_vgb_shader_dir}" "${CMAKE_CURRENT_SOURCE_DIR}"
    COMPILERS ${PDFSIM_HLSL_COMPILERS} DXC_FLAGS ${PDFSIM_TEST_DXC_FLAGS} SLANG_FLAGS ${PDFSIM_TEST_SLANG_FLAGS})
pdfsim_add_catch_test(pdfsim_sample_scene_gpu_tests LABEL gpu
    SOURCES sample_scene_support.cpp test_gpu_parity.cpp
    LIBS vgb_scene pdfsim_vk_test_support)
if(TARGET pdfsim_sample_scene_gpu_tests)
    add_dependencies(pdfsim_sample_scene_gpu_tests pdfsim_sample_scene_parity_glsl pdfsim_sample_scene_parity_hlsl)
    set(_dxc_spv "")
    if("DXC" IN_LIST PDFSIM_HLSL_COMPILERS)
        set(_dxc_spv "$<TARGET_PROPERTY:pdfsim_sample_scene_parity_hlsl,PDFSIM_SPIRV_FILE_DXC>")
    endif()
    target_compile_definitions(pdfsim_sample_scene_gpu_tests PRIVATE
        "SCENE_PARITY_GLSL_SPV=\"$<TARGET_PROPERTY:pdfsim_sample_scene_parity_glsl,PDFSIM_SPIRV_FILE>\""
        "SCENE_PARITY_HLSL_SPV=\"$<TARGET_PROPERTY:pdfsim_sample_scene_parity_hlsl,PDFSIM_SPIRV_FILE_GLSLANG>\""
        "SCENE_PARITY_DXC_SPV=\"${_dxc_spv}\"")
endif()
