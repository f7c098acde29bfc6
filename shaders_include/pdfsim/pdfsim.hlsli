// pdfsim/pdfsim.hlsli - HLSL entry point (glslang -D -V --target-env vulkan1.1; the code is
// plain SM 5/6 HLSL without 16-bit types or templates, so DXC compiles it too).
// It includes the core (math, packing, random streams, parameters, reservoirs, vMF lobes, the
// mean-direction estimator, heuristics). For the resampling stages define the bridge and
// include "pdfsim/stages.h" afterwards.
#ifndef PDFSIM_ENTRY_HLSLI
#define PDFSIM_ENTRY_HLSLI
#define PDFSIM_LANG_HLSL 1
#include "core.h"
#endif
