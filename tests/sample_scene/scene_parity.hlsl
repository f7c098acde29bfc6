// GPU parity of the scene headers, HLSL build (glslang, and DXC where the build has it).
#include "pdfsim/pdfsim.hlsli"
#include "scene_layout.h"
#include "scene_brdf.h"
#include "scene_lights.h"
#include "scene_bvh.h"
#include "scene_parity_body.h"
[[vk::binding(0)]] RWStructuredBuffer<SceneBvhNode> g_nodes : register(u0);
[[vk::binding(1)]] RWStructuredBuffer<SceneBvhTriangle> g_tris : register(u1);
[[vk::binding(2)]] RWStructuredBuffer<SceneRectLight> g_lights : register(u2);
[[vk::binding(3)]] RWStructuredBuffer<SceneVpl> g_vpls : register(u3);
[[vk::binding(4)]] RWStructuredBuffer<SceneAliasEntry> g_alias : register(u4);
[[vk::binding(5)]] RWStructuredBuffer<SceneMaterial> g_materials : register(u5);
[[vk::binding(6)]] RWStructuredBuffer<SceneParityQuery> g_queries : register(u6);
[[vk::binding(7)]] RWStructuredBuffer<SceneParityResult> g_results : register(u7);
SceneBvhNode scene_load_bvh_node(uint i) { return g_nodes[i]; }
SceneBvhTriangle scene_load_bvh_triangle(uint i) { return g_tris[i]; }
[numthreads(64, 1, 1)] void main(uint3 gid : SV_DispatchThreadID)
{
    uint i = gid.x;
    uint count;
    uint stride;
    g_queries.GetDimensions(count, stride);
    if (i >= count) return;
    SceneParityQuery q = g_queries[i];
    SceneVpl vpl = g_vpls[q.ids.x];
    uint bin = scene_alias_bin(q.random.x, q.ids.w);
    uint chosen = scene_alias_choose(g_alias[bin], bin, q.random.y);
    g_results[i] = scene_parity_eval(q, g_lights[vpl.light], vpl, g_materials[q.ids.y], chosen);
}
