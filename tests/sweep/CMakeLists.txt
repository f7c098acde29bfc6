# tests/sweep: scripts/sweep.py, issue 7's study driver.
#   sweep.aggregate  plan, run summaries, pooling over seeds, CSV and targets on synthetic records  label cpu
#   sweep.tiny       `sweep.py --mode tiny` with the sample on the Vulkan device (lavapipe here): the CSV's
#                    columns, one row per configuration, finite numbers, the sample's trace summary
#                    recomputed, the charts, resume, bad command lines                            label gpu
#   sweep.devices    scripts/sweep_devices.py over sweep.tiny's output (Debian's lavapipe) and a tiny
#                    sweep run on the lavapipe with ray queries (PDFSIM_RAY_QUERY_ICD, from
#                    scripts/install-deps.sh): chart, table, both devices named, SMAPE agreement,
#                    bad command lines                                                           label gpu
# The scripts need /usr/bin/python3 (numpy and matplotlib; a pyenv python3 on PATH lacks them).
set(_sweep_python /usr/bin/python3)
if(NOT EXISTS "${_sweep_python}")
    message(STATUS "tests/sweep: no /usr/bin/python3, sweep tests left out")
    return()
endif()

add_test(NAME sweep.aggregate COMMAND "${_sweep_python}" "${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_aggregate.py")
set_tests_properties(sweep.aggregate PROPERTIES LABELS cpu TIMEOUT 60)

if(TARGET pdfsim_vulkan_gbuffer AND PDFSIM_GPU_TESTS)
    add_test(NAME sweep.tiny
        COMMAND "${_sweep_python}" "${CMAKE_CURRENT_SOURCE_DIR}/check_sweep.py"
            --sample "$<TARGET_FILE:pdfsim_vulkan_gbuffer>" --out "${CMAKE_CURRENT_BINARY_DIR}/tiny")
    # REQUIRED_FILES: ctest reports the test as not run, rather than failed, before the sample is built.
    set_tests_properties(sweep.tiny PROPERTIES LABELS gpu TIMEOUT 600
        REQUIRED_FILES "$<TARGET_FILE:pdfsim_vulkan_gbuffer>" FIXTURES_SETUP sweep_tiny_output)
    # The second device: a missing ICD fails the test with the install hint (not a skip).
    add_test(NAME sweep.devices
        COMMAND "${_sweep_python}" "${CMAKE_CURRENT_SOURCE_DIR}/check_sweep_devices.py"
            --sample "$<TARGET_FILE:pdfsim_vulkan_gbuffer>" --first "${CMAKE_CURRENT_BINARY_DIR}/tiny"
            --icd "${PDFSIM_RAY_QUERY_ICD}" --out "${CMAKE_CURRENT_BINARY_DIR}/devices")
    set_tests_properties(sweep.devices PROPERTIES LABELS gpu TIMEOUT 600
        REQUIRED_FILES "$<TARGET_FILE:pdfsim_vulkan_gbuffer>" FIXTURES_REQUIRED sweep_tiny_output)
endif()
