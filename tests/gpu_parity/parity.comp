#version 450
#extension GL_GOOGLE_include_directive : require
// tests/gpu_parity/parity.comp - GLSL entry of the parity shader: one invocation per
// (table row, function id); the evaluation itself is parity_body.h, shared with parity.hlsl
// and the C++ mirror.
#include "pdfsim/pdfsim.glsl"
#include "parity_layout.h"

layout(local_size_x = 64) in;  // PARITY_GROUP_SIZE
layout(std430, set = 0, binding = 0) readonly buffer ParityIn { uint parity_in[]; };
layout(std430, set = 0, binding = 1) buffer ParityOut { uint parity_out[]; };
layout(std430, set = 0, binding = 2) readonly buffer ParityScene { uint parity_scene[]; };
layout(push_constant) uniform ParityPush
{
    uint rows;
    uint functions;
} pc;

#define PARITY_IN(i) parity_in[(i)]
#define PARITY_SCENE(i) parity_scene[(i)]
#define PARITY_STORE_U(i, u) parity_out[(i)] = (u)
#define PARITY_STORE_X(i, f) parity_out[(i)] = floatBitsToUint(f)
#define PARITY_STORE_F(i, f) parity_out[(i)] = floatBitsToUint(f)

#include "parity_bridge.h"
#include "pdfsim/stages.h"
#include "parity_bridge_bodies.h"
#include "parity_body.h"

void main()
{
    uint row = gl_GlobalInvocationID.x;
    uint fn = gl_GlobalInvocationID.y;
    if (row >= pc.rows || fn >= pc.functions) return;
    parity_eval(fn, row, pc.rows);
}
