// HLSL entry of the neighbour-rejection benchmark (body: neighbour_bench.h). Compiled once per
// variant with -DPDFSIM_BENCH_VARIANT=0|1|2 (geometric, similarity, hybrid).
#include "pdfsim/pdfsim.hlsli"

#ifndef PDFSIM_BENCH_VARIANT
#error "define PDFSIM_BENCH_VARIANT (0 geometric, 1 similarity, 2 hybrid)"
#endif

[[vk::binding(0, 0)]] StructuredBuffer<uint4> gbuffer : register(t0, space0);  // Vulkan; D3D12
[[vk::binding(1, 0)]] StructuredBuffer<uint> lobes : register(t1, space0);
[[vk::binding(2, 0)]] RWStructuredBuffer<float> acceptance_sum : register(u0, space0);

// One PdfsimParams (at most 128 bytes); viewport_width/height give the image size. (ConstantBuffer<T>: a plain
// `[[vk::push_constant]] Push pc;` would land in the $Global uniform buffer. The wrapper struct
// lets the whole PdfsimParams be copied out in one assignment.)
struct Push
{
    PdfsimParams params;
};
[[vk::push_constant]] ConstantBuffer<Push> pc;

uint4 bench_load_gbuffer(uint i) { return gbuffer[i]; }
uint bench_load_lobe(uint i) { return lobes[i]; }

#include "neighbour_bench.h"

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    PdfsimParams p = pc.params;
    uint2 pixel = id.xy;
    if (pixel.x >= p.viewport_width || pixel.y >= p.viewport_height) return;
    acceptance_sum[pixel.y * p.viewport_width + pixel.x] = bench_pixel(pixel, p, uint(PDFSIM_BENCH_VARIANT));
}
