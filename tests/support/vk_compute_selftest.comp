#version 450
// Self-test shader for tests/support/vk_compute.cpp (compiled twice: with and without
// PDFSIM_SELFTEST_PUSH). Scales values[] (by 2, or by the push constant) and writes each
// invocation's gl_GlobalInvocationID.x into ids[].
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) buffer Values { float values[]; };
layout(std430, set = 0, binding = 1) buffer Ids { uint ids[]; };

#ifdef PDFSIM_SELFTEST_PUSH
layout(push_constant) uniform Push {
    float scale;  // factor applied to values[i]
    uint count;   // number of elements to touch
} pc;
#endif

void main() {
    uint i = gl_GlobalInvocationID.x;
#ifdef PDFSIM_SELFTEST_PUSH
    float scale = pc.scale;
    uint count = pc.count;
#else
    float scale = 2.0;
    uint count = uint(values.length());
#endif
    // length() covers the 16-byte padding the harness adds; never write past either buffer.
    if (i >= count || i >= uint(values.length()) || i >= uint(ids.length())) return;
    values[i] *= scale;
    ids[i] = i;
}
