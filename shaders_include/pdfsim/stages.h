// pdfsim/stages.h - the three resampling stages. Include it after defining the engine bridge
// (struct PdfsimBridgeSurface, PDFSIM_BRIDGE_SURFACE_DEFINED; see bridge.h).
#ifndef PDFSIM_STAGES_H
#define PDFSIM_STAGES_H
#include "bridge.h"
#include "initial_sampling.h"
#include "temporal_resampling.h"
#include "spatial_resampling.h"
#endif  // PDFSIM_STAGES_H
