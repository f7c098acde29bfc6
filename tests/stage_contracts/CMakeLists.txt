# Stage-level checks of documented behaviour (estimator weight and random stream of the initial
# stage, the moving-light reduction of the temporal merge, Lin gating and the geometric test in the
# spatial merge, the spatial offsets' distribution), through a small configurable C++ bridge.
pdfsim_add_catch_test(stage_contracts_tests LABEL cpu SOURCES test_stage_contracts.cpp)
