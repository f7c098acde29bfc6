# tests/stability_sample: issue 7's stability study on the Vulkan G-buffer sample
# (integration_samples/vulkan_gbuffer) on lavapipe: the sample runs as a subprocess at 96 x 64 with
# its error trace (--trace-reference: per-frame SMAPE / bias against a converged reference at every
# frame's primary hits) on the scenes in scenes/ (disocclusion, moving occluder, moving light,
# camera over a glossy floor, a camera that disoccludes everything every frame) and the built-in
# contact scene; each case compares the hybrid (as shipped and the talk's version) with geometric
# over several seeds with a stated margin.                                              label gpu
# The trace's references go to one cache folder here (reference_cache/), shared by every run
# and test process: rendered once per build folder.
if(NOT TARGET pdfsim_vulkan_gbuffer OR NOT TARGET sample_vulkan_support)
    return()
endif()

pdfsim_add_catch_test(stability_sample_tests LABEL gpu
    SOURCES stability_support.cpp test_disocclusion.cpp test_moving.cpp test_few_samples.cpp test_contact_darkening.cpp
    LIBS sample_vulkan_support)
if(TARGET stability_sample_tests)
    add_dependencies(stability_sample_tests pdfsim_vulkan_gbuffer)
    target_compile_definitions(stability_sample_tests PRIVATE
        "VGB_STAB_SCENES=\"${CMAKE_CURRENT_SOURCE_DIR}/scenes\""
        "VGB_STAB_OUT=\"${CMAKE_CURRENT_BINARY_DIR}/runs\""
        "VGB_STAB_CACHE=\"${CMAKE_CURRENT_BINARY_DIR}/reference_cache\"")
endif()
