# Statistical tests of the resampling math: selection frequencies (chi-square) and
# unbiasedness of RIS, the reservoir combine and the temporal/spatial stages (mean within
# 4 sigma of closed-form integrals). Every test uses fixed seeds, so results are deterministic.
pdfsim_add_catch_test(statistics_tests LABEL cpu SOURCES
    reservoir_selection.cpp
    ris_unbiased.cpp
    initial_sampling_unbiased.cpp
    spatial_unbiased.cpp
    temporal_unbiased.cpp
    temporal_bias.cpp)
