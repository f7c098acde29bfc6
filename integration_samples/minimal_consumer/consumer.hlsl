#include "pdfsim/pdfsim.hlsli"

RWStructuredBuffer<float> out_values : register(u0);

[numthreads(1, 1, 1)]
void main() {
    out_values[0] = pdfsim_vmf_similarity(pdfsim_vmf_make(float3(0, 0, 1), 10.0),
                                          pdfsim_vmf_make(float3(0, 1, 0), 5.0));
}
