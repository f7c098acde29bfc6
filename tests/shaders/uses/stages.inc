// Uses of stages.h: all three stages.
#include "uses/bridge.inc"
#include "uses/initial_sampling.inc"
#include "uses/temporal_resampling.inc"
#include "uses/spatial_resampling.inc"
