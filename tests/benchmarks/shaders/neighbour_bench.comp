#version 450
// GLSL entry of the neighbour-rejection benchmark (body: neighbour_bench.h). Compiled once per
// variant with -DPDFSIM_BENCH_VARIANT=0|1|2 (geometric, similarity, hybrid).
#extension GL_GOOGLE_include_directive : require
#include "pdfsim/pdfsim.glsl"

#ifndef PDFSIM_BENCH_VARIANT
#error "define PDFSIM_BENCH_VARIANT (0 geometric, 1 similarity, 2 hybrid)"
#endif

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(std430, set = 0, binding = 0) readonly buffer GBuffer { uvec4 gbuffer[]; };
layout(std430, set = 0, binding = 1) readonly buffer Lobes { uint lobes[]; };
layout(std430, set = 0, binding = 2) writeonly buffer AcceptanceSum { float acceptance_sum[]; };

// One PdfsimParams (at most 128 bytes); viewport_width/height give the image size.
layout(push_constant) uniform Push { PdfsimParams params; } pc;

uvec4 bench_load_gbuffer(uint i) { return gbuffer[i]; }
uint bench_load_lobe(uint i) { return lobes[i]; }

#include "neighbour_bench.h"

void main()
{
    PdfsimParams p = pc.params;
    uvec2 pixel = gl_GlobalInvocationID.xy;
    if (pixel.x >= p.viewport_width || pixel.y >= p.viewport_height) return;
    acceptance_sum[pixel.y * p.viewport_width + pixel.x] = bench_pixel(pixel, p, uint(PDFSIM_BENCH_VARIANT));
}
