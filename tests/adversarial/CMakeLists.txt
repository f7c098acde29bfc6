# Adversarial (fuzz-style) tests: >= 10^6 random and edge-case inputs into every public
# function of the core and into the three resampling stages through a hostile bridge.
# PDFSIM_ADV_SCALE=<factor> in the environment scales the input counts (default 1).
pdfsim_add_catch_test(pdfsim_adversarial_core LABEL cpu SOURCES
    adv_math_packing.cpp
    adv_vmf_estimator.cpp
    adv_reservoir_heuristics.cpp
    adv_lobe_dispatch.cpp)
pdfsim_add_catch_test(pdfsim_adversarial_stages LABEL cpu SOURCES
    adv_stages.cpp
    adv_host.cpp)
