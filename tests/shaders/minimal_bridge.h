// tests/shaders/minimal_bridge.h - the smallest engine bridge the stage headers accept, written
// in the portable subset (GLSL and HLSL here). Included before a stage header; the bodies are in
// minimal_bridge_bodies.h, included after it.
#ifndef PDFSIM_TEST_MINIMAL_BRIDGE_H
#define PDFSIM_TEST_MINIMAL_BRIDGE_H
#include "pdfsim/platform.h"

struct PdfsimBridgeSurface
{
    pdfsim_float3 position;
    pdfsim_float3 normal;
    pdfsim_float roughness;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1

// A defined surface for locals that are then passed to `out` parameters (DXC -Wall warns on
// uninitialized ones; docs/portability.md).
PDFSIM_FUNC PdfsimBridgeSurface pdfsim_test_surface_default()
{
    PdfsimBridgeSurface s;
    s.position = pdfsim_float3(0.0f, 0.0f, 0.0f);
    s.normal = pdfsim_float3(0.0f, 0.0f, 1.0f);
    s.roughness = 0.5f;
    return s;
}

#endif
