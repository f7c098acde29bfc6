# Stage-level checks of documented behaviour (estimator weight and random stream of the initial
# stage, the moving-light reduction of the temporal merge, Lin gating and the geometric test in the
# spatial merge, the spatial offsets' distribution), through a small configurable C++ bridge.
pdfsim_add_catch_test(stage_contracts_tests LABEL cpu SOURCES test_stage_contracts.cpp)
# The spatial stage with PDFSIM_BRIDGE_PACKED_LOBES (bridge.h) against the unpacked path: two
# builds of the stage (one bridge per translation unit) over one scene.
pdfsim_add_catch_test(stage_contracts_packed_lobes LABEL cpu
    SOURCES test_packed_lobes.cpp packed_lobes_scene.cpp packed_lobes_unpacked.cpp packed_lobes_packed.cpp)
