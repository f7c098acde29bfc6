// tests/tools/data/broken.hlsl - a compile error on line 5 (tools.*_reports_errors).
#include "pdfsim/pdfsim.hlsli"
[[vk::binding(0, 0)]] RWStructuredBuffer<uint> t_out : register(u0, space0);
[numthreads(1, 1, 1)] void main(uint3 tid : SV_DispatchThreadID)
{ t_out[0] = pdfsim_no_such_function(tid.x); }
