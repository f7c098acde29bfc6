#version 460
#extension GL_GOOGLE_include_directive : require
#include "pdfsim/pdfsim.glsl"

layout(local_size_x = 1, local_size_y = 1, local_size_z = 1) in;

layout(std430, set = 0, binding = 0) buffer OutValues {
    float out_values[];
};

void main() {
    out_values[0] = pdfsim_vmf_similarity(pdfsim_vmf_make(vec3(0, 0, 1), 10.0),
                                          pdfsim_vmf_make(vec3(0, 1, 0), 5.0));
}
