# Stability study of the method's math (issue 7; docs/failure_modes.md): false positives of the
# lobe comparison, counts of 1, young pixels, moving lights. CPU only, through the C++ header;
# every expectation is recomputed in double in stability_reference.hpp (closed forms, sphere
# quadrature, the estimator's recurrence). PDFSIM_TEST_VERBOSE=1 prints the tables of the doc.
pdfsim_add_catch_test(pdfsim_stability_math_tests LABEL cpu SOURCES
    test_false_positives.cpp
    test_few_samples.cpp
    test_young_pixels.cpp
    test_moving_light.cpp)
if(TARGET pdfsim_stability_math_tests)
    # vmf_reference.hpp: the Gauss-Legendre rule of tests/vmf, shared instead of written twice.
    target_include_directories(pdfsim_stability_math_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests/vmf")
endif()
