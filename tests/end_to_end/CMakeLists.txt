# End-to-end tests: the pdfsim stages through a C++ bridge on the synthetic scene of
# integration_samples/cpu_frame (pdfsim_cpu_scene), against its brute-force reference.
if(NOT TARGET pdfsim_cpu_scene)
    # Samples are off: take the scene library (and the demo) from its folder anyway.
    add_subdirectory("${PROJECT_SOURCE_DIR}/integration_samples/cpu_frame"
                     "${CMAKE_CURRENT_BINARY_DIR}/cpu_frame")
endif()

pdfsim_add_catch_test(pdfsim_end_to_end_tests LABEL cpu
    SOURCES test_end_to_end.cpp
    LIBS pdfsim_cpu_scene)

# Bias with visibility reuse: the bias-correction mode through the real stages (test_bias.cpp).
pdfsim_add_catch_test(pdfsim_bias_tests LABEL cpu
    SOURCES test_bias.cpp
    LIBS pdfsim_cpu_scene)

# Temporal reprojection with a moving camera: the stage's disocclusions against the geometry.
pdfsim_add_catch_test(pdfsim_reprojection_tests LABEL cpu
    SOURCES test_reprojection.cpp
    LIBS pdfsim_cpu_scene)

# The demo's command line: a tiny run succeeds and writes images; bad arguments exit 2.
add_test(NAME "e2e: pdfsim_cpu_frame command line"
    COMMAND "${CMAKE_COMMAND}"
        "-DEXE=$<TARGET_FILE:pdfsim_cpu_frame>"
        "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_out"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake")
set_tests_properties("e2e: pdfsim_cpu_frame command line" PROPERTIES LABELS cpu TIMEOUT 300)
