// tests/tools/data/debug_info.hlsl - built with pdfsim_add_shader(... DEBUG_INFO) by every
// compiler; tools.debug_info checks that the SPIR-V maps instructions to this file's lines.
#include "pdfsim/pdfsim.hlsli"
[[vk::binding(0, 0)]] RWStructuredBuffer<uint> t_in : register(u0, space0);
[[vk::binding(1, 0)]] RWStructuredBuffer<uint> t_out : register(u1, space0);
[numthreads(1, 1, 1)] void main(uint3 tid : SV_DispatchThreadID)
{
    pdfsim_float x = pdfsim_asfloat(t_in[tid.x]);
    t_out[tid.x] = pdfsim_asuint(pdfsim_safe_sqrt(x) + 1.0f);
}
