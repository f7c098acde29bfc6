// tests/gpu_parity/params_layout.hlsl - HLSL twin of params_layout.comp: PdfsimParams as a push
// constant (ConstantBuffer, see docs/toolchain notes) and as a structured buffer element, every
// field written back by name (words 0..31: push constant, 32..63: buffer).
#include "pdfsim/pdfsim.hlsli"
#include "params_fields.h"

[[vk::binding(0, 0)]] RWStructuredBuffer<PdfsimParams> params_buf : register(u0, space0);  // Vulkan; D3D12
[[vk::binding(1, 0)]] RWStructuredBuffer<uint> fields_out : register(u1, space0);
// glslang cannot convert ConstantBuffer<PdfsimParams> itself to a PdfsimParams value ("cannot
// convert from ... uniform block"), so the block wraps the struct, as an engine's would.
struct ParamsPush
{
    PdfsimParams params;
};
[[vk::push_constant]] ConstantBuffer<ParamsPush> pc;

#define PARAMS_STORE(i, u) fields_out[(i)] = (u)
#define PARAMS_BITS(f) asuint(f)

[numthreads(1, 1, 1)]
void main()
{
    PdfsimParams p = pc.params;  // a copy, as passed to the pdfsim functions
    PARAMS_WRITE_FIELDS(p, 0u);
    PdfsimParams b = params_buf[0];
    PARAMS_WRITE_FIELDS(b, 32u);
}
