// HLSL entry of the spatial-stage benchmark (bridge and body: spatial_stage_bench.h). Compiled once
// per mode with -DPDFSIM_BRIDGE_PACKED_LOBES=0|1.
#include "pdfsim/pdfsim.hlsli"

struct Push
{
    PdfsimParams params;
};
[[vk::push_constant]] ConstantBuffer<Push> pc;
[[vk::binding(0, 0)]] RWStructuredBuffer<uint4> gbuffer : register(u0, space0);
[[vk::binding(1, 0)]] RWStructuredBuffer<PdfsimPackedReservoir> reservoirs : register(u1, space0);
[[vk::binding(2, 0)]] RWStructuredBuffer<uint> lobes : register(u2, space0);
[[vk::binding(3, 0)]] RWStructuredBuffer<uint4> out_reservoir : register(u3, space0);
[[vk::binding(4, 0)]] RWStructuredBuffer<float> out_sum : register(u4, space0);

#define BENCH_GBUFFER(i) gbuffer[(i)]
#define BENCH_RESERVOIR(i) reservoirs[(i)]
#define BENCH_LOBE(i) lobes[(i)]
#define BENCH_ALPHA pc.params.vmf_alpha
#define BENCH_WIDTH pc.params.viewport_width
#include "spatial_stage_bench.h"

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    PdfsimParams p = pc.params;
    uint2 pixel = id.xy;
    if (pixel.x >= p.viewport_width || pixel.y >= p.viewport_height) return;
    PdfsimSpatialResult o = bench_spatial_pixel(pixel, p);
    uint i = pixel.y * p.viewport_width + pixel.x;
    out_reservoir[i] = pdfsim_reservoir_pack(o.reservoir).data;
    out_sum[i] = o.acceptance_sum;
}
