// Compiles every scene header of the Vulkan sample as HLSL (glslang, and DXC and Slang where the
// build has them), the twin of scene_headers.comp.
#include "pdfsim/pdfsim.hlsli"
#include "scene_layout.h"
#include "scene_brdf.h"
#include "scene_lights.h"
#include "scene_bvh.h"
[[vk::binding(0)]] StructuredBuffer<SceneBvhNode> g_nodes : register(t0);
[[vk::binding(1)]] StructuredBuffer<SceneBvhTriangle> g_tris : register(t1);
[[vk::binding(2)]] StructuredBuffer<SceneRectLight> g_lights : register(t2);
[[vk::binding(3)]] StructuredBuffer<SceneVpl> g_vpls : register(t3);
[[vk::binding(4)]] StructuredBuffer<SceneAliasEntry> g_alias : register(t4);
[[vk::binding(5)]] StructuredBuffer<SceneMaterial> g_materials : register(t5);
[[vk::binding(6)]] StructuredBuffer<SceneVertex> g_vertices : register(t6);
[[vk::binding(7)]] StructuredBuffer<SceneTriangle> g_triangles : register(t7);
[[vk::binding(8)]] RWStructuredBuffer<float4> g_result : register(u8);
SceneBvhNode scene_load_bvh_node(uint i) { return g_nodes[i]; }
SceneBvhTriangle scene_load_bvh_triangle(uint i) { return g_tris[i]; }
[numthreads(8, 1, 1)] void main(uint3 gid : SV_DispatchThreadID)
{
    uint id = gid.x;
    uint alias_count;
    uint stride;
    g_alias.GetDimensions(alias_count, stride);
    uint bin = scene_alias_bin(float(id) / 64.0f, alias_count);
    uint i = scene_alias_choose(g_alias[bin], bin, 0.7f);
    SceneVpl vpl = g_vpls[i];
    SceneRectLight light = g_lights[vpl.light];
    SceneTriangle tri = g_triangles[id];
    SceneVertex v0 = g_vertices[tri.data.x];
    float3 p = float3(v0.position.x, v0.position.y, v0.position.z);
    float3 n0 = float3(v0.normal.x, v0.normal.y, v0.normal.z);
    float3 t0 = float3(v0.tangent.x, v0.tangent.y, v0.tangent.z);
    SceneMaterial mat = g_materials[tri.data.w];
    SceneShadingMaterial m = scene_material_at(mat, v0.position.w, v0.prev_position.w);
    float3 n = scene_perturbed_normal(mat, v0.position.w, v0.prev_position.w, n0, t0, v0.tangent.w);
    float3 c = scene_vpl_contribution(light, vpl, false, p, n, float3(0.0f, 1.0f, 0.0f), m);
    float target = scene_vpl_target(light, vpl, true, p, n, float3(0.0f, 1.0f, 0.0f), m);
    float3 ng = scene_triangle_normal(p, float3(g_vertices[tri.data.y].position.x, 0.0f, 0.0f), float3(0.0f, 0.0f, 1.0f));
    bool vis = scene_visible(p, ng, id, scene_vpl_position(light, vpl, false));
    g_result[id] = float4(c, (vis ? 1.0f : 0.0f) + target + vpl.pmf);
}
