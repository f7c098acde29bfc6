// pdfsim/pdfsim.glsl - GLSL entry point (Vulkan GLSL 4.50+, glslang --target-env vulkan1.2).
// Your shader needs `#extension GL_GOOGLE_include_directive : require` before including this.
// It includes the core (math, packing, random streams, parameters, reservoirs, vMF lobes, the
// mean-direction estimator, heuristics). For the resampling stages define the bridge and
// include "pdfsim/stages.h" afterwards.
#ifndef PDFSIM_ENTRY_GLSL
#define PDFSIM_ENTRY_GLSL
#define PDFSIM_LANG_GLSL 1
#include "core.h"
#endif
