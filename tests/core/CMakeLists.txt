# tests/core: CPU tests of the portable core headers (packing, rng, reservoir, direction
# estimator, heuristics), compiled as C++ through include/pdfsim/pdfsim.hpp.
pdfsim_add_catch_test(core_packing LABEL cpu SOURCES test_packing.cpp)
pdfsim_add_catch_test(core_rng LABEL cpu SOURCES test_rng.cpp)
pdfsim_add_catch_test(core_reservoir LABEL cpu SOURCES test_reservoir.cpp)
pdfsim_add_catch_test(core_direction_estimator LABEL cpu SOURCES test_direction_estimator.cpp)
pdfsim_add_catch_test(core_heuristics LABEL cpu SOURCES test_heuristics.cpp)
# The temporal pass's reprojection on hand-computed cases (a small C++ bridge).
pdfsim_add_catch_test(core_temporal_reprojection LABEL cpu SOURCES test_temporal_reprojection.cpp)
