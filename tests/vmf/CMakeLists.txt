# vMF lobe math (shaders_include/pdfsim/vmf.h) and the scalar helpers it uses (math.h),
# against references computed inside the tests: closed forms in double / long double,
# Gauss-Legendre quadrature over the sphere, bisection for the ML sharpness, chi-square
# tests of the sampler. Set PDFSIM_TEST_VERBOSE=1 to print the measured maxima.
pdfsim_add_catch_test(pdfsim_vmf_tests LABEL cpu SOURCES
    test_vmf_closed_forms.cpp
    test_vmf_quadrature.cpp
    test_vmf_fit_smooth.cpp
    test_vmf_sample.cpp
    test_vmf_math.cpp)
