#version 450
// GLSL entry of the spatial-stage benchmark (bridge and body: spatial_stage_bench.h). Compiled once
// per mode with -DPDFSIM_BRIDGE_PACKED_LOBES=0|1.
#extension GL_GOOGLE_include_directive : require
#include "pdfsim/pdfsim.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(std430, set = 0, binding = 0) readonly buffer GBuffer { uvec4 gbuffer[]; };
layout(std430, set = 0, binding = 1) readonly buffer Reservoirs { PdfsimPackedReservoir reservoirs[]; };
layout(std430, set = 0, binding = 2) readonly buffer Lobes { uint lobes[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Out { uvec4 out_reservoir[]; };
layout(std430, set = 0, binding = 4) writeonly buffer OutSum { float out_sum[]; };

layout(push_constant) uniform Push { PdfsimParams params; } pc;

#define BENCH_GBUFFER(i) gbuffer[(i)]
#define BENCH_RESERVOIR(i) reservoirs[(i)]
#define BENCH_LOBE(i) lobes[(i)]
#define BENCH_ALPHA pc.params.vmf_alpha
#define BENCH_WIDTH pc.params.viewport_width
#include "spatial_stage_bench.h"

void main()
{
    PdfsimParams p = pc.params;
    uvec2 pixel = gl_GlobalInvocationID.xy;
    if (pixel.x >= p.viewport_width || pixel.y >= p.viewport_height) return;
    PdfsimSpatialResult o = bench_spatial_pixel(pixel, p);
    uint i = pixel.y * p.viewport_width + pixel.x;
    out_reservoir[i] = pdfsim_reservoir_pack(o.reservoir).data;
    out_sum[i] = o.acceptance_sum;
}
