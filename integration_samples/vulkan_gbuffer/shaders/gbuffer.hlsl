// gbuffer.hlsl - HLSL entry of the G-buffer raster pass: -DVGB_VERTEX (stage vert) or
// -DVGB_FRAGMENT (stage frag), entry main. The work is in gbuffer_raster.h.
#define VGB_READ_ONLY 1
#include "bridge.hlsl"
#include "gbuffer_raster.h"

struct VgbVaryings
{
    float4 position : SV_Position;
    float3 world : TEXCOORD0;
    float3 prev_world : TEXCOORD1;
    float3 normal : TEXCOORD2;
    float4 tangent : TEXCOORD3;
    float2 uv : TEXCOORD4;
    nointerpolation uint triangle_index : TEXCOORD5;
};

#ifdef VGB_VERTEX
VgbVaryings main(uint vertex_index : SV_VertexID)
{
    VgbVertexOut v = vgb_vertex(vertex_index);
    VgbVaryings o;
    o.position = v.clip;
    o.world = v.world;
    o.prev_world = v.prev_world;
    o.normal = v.normal;
    o.tangent = v.tangent;
    o.uv = v.uv;
    o.triangle_index = v.triangle_index;
    return o;
}
#else
struct VgbTargets
{
    float4 plane0 : SV_Target0;
    float4 plane1 : SV_Target1;
    float4 plane2 : SV_Target2;
    float4 plane3 : SV_Target3;
    float4 plane4 : SV_Target4;
};
VgbTargets main(VgbVaryings i)
{
    VgbGbufferOut g = vgb_fragment(i.world, i.prev_world, i.normal, i.tangent, i.uv, i.triangle_index);
    VgbTargets o;
    o.plane0 = g.plane0;
    o.plane1 = g.plane1;
    o.plane2 = g.plane2;
    o.plane3 = g.plane3;
    o.plane4 = g.plane4;
    return o;
}
#endif
