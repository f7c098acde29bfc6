// tests/gpu_parity/parity_bridge.h - an analytic engine bridge in the portable subset, used by the
// GLSL and HLSL parity shaders and by the C++ mirror, so the whole stage code path runs the same
// text in the three languages.
//
// Scene: a pinhole camera at the origin looking down +z sees a 16x16 G-buffer: a floor at
// y = -1 and, for x >= 10, a raised step at y = -0.7 (a depth discontinuity); rows whose rays
// miss both are sky (no surface). Normals are tilted per pixel (polynomials, no transcendental
// functions). The previous frame's camera sat 0.37 pixels to the left. Two rectangular lights:
// light 0 faces down, light 1 faces -z and moved by +0.2 in x since the previous frame. A sphere
// occludes some connections. Reservoirs and lobe states of other pixels are read from the scene
// buffer (binding 2 on the GPU, a std::vector in C++) through PARITY_SCENE(i).
//
// The includer defines PARITY_SCENE(i) before including parity_bridge_bodies.h.
#ifndef PARITY_BRIDGE_H
#define PARITY_BRIDGE_H

struct PdfsimBridgeSurface
{
    pdfsim_float3 position;  // world space
    pdfsim_float3 normal;    // unit shading normal
    pdfsim_float3 view;      // unit, surface -> camera
    pdfsim_float roughness;  // linear roughness
    pdfsim_float albedo;     // grey diffuse albedo
    pdfsim_uint light_mask;  // bit i: light i can be sampled (0: pdfsim_bridge_sample_light fails)
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1

#endif
