// tests/gpu_parity/parity.hlsl - HLSL entry of the parity shader (glslang -D, vulkan1.1): one
// invocation per (table row, function id); the evaluation itself is parity_body.h, shared with
// parity.comp and the C++ mirror.
#include "pdfsim/pdfsim.hlsli"
#include "parity_layout.h"

[[vk::binding(0, 0)]] RWStructuredBuffer<uint> parity_in : register(u0, space0);  // Vulkan; D3D12
[[vk::binding(1, 0)]] RWStructuredBuffer<uint> parity_out : register(u1, space0);
[[vk::binding(2, 0)]] RWStructuredBuffer<uint> parity_scene : register(u2, space0);
struct ParityPush
{
    uint rows;
    uint functions;
};
[[vk::push_constant]] ConstantBuffer<ParityPush> pc;

#define PARITY_IN(i) parity_in[(i)]
#define PARITY_SCENE(i) parity_scene[(i)]
#define PARITY_STORE_U(i, u) parity_out[(i)] = (u)
#define PARITY_STORE_X(i, f) parity_out[(i)] = asuint(f)
#define PARITY_STORE_F(i, f) parity_out[(i)] = asuint(f)

#include "parity_bridge.h"
#include "pdfsim/stages.h"
#include "parity_bridge_bodies.h"
#include "parity_body.h"

[numthreads(64, 1, 1)]  // PARITY_GROUP_SIZE
void main(uint3 id : SV_DispatchThreadID)
{
    uint row = id.x;
    uint fn = id.y;
    if (row >= pc.rows || fn >= pc.functions) return;
    parity_eval(fn, row, pc.rows);
}
