#version 460
// GPU parity of the scene headers, GLSL build (tests/sample_scene/test_gpu_parity.cpp).
#extension GL_GOOGLE_include_directive : require
#include "pdfsim/pdfsim.glsl"
#include "scene_layout.h"
#include "scene_brdf.h"
#include "scene_lights.h"
#include "scene_bvh.h"
#include "scene_parity_body.h"
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer B0 { SceneBvhNode g_nodes[]; };
layout(std430, binding = 1) buffer B1 { SceneBvhTriangle g_tris[]; };
layout(std430, binding = 2) buffer B2 { SceneRectLight g_lights[]; };
layout(std430, binding = 3) buffer B3 { SceneVpl g_vpls[]; };
layout(std430, binding = 4) buffer B4 { SceneAliasEntry g_alias[]; };
layout(std430, binding = 5) buffer B5 { SceneMaterial g_materials[]; };
layout(std430, binding = 6) buffer B6 { SceneParityQuery g_queries[]; };
layout(std430, binding = 7) buffer B7 { SceneParityResult g_results[]; };
SceneBvhNode scene_load_bvh_node(uint i) { return g_nodes[i]; }
SceneBvhTriangle scene_load_bvh_triangle(uint i) { return g_tris[i]; }
void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(g_queries.length())) return;
    SceneParityQuery q = g_queries[i];
    SceneVpl vpl = g_vpls[q.ids.x];
    uint bin = scene_alias_bin(q.random.x, q.ids.w);
    uint chosen = scene_alias_choose(g_alias[bin], bin, q.random.y);
    g_results[i] = scene_parity_eval(q, g_lights[vpl.light], vpl, g_materials[q.ids.y], chosen);
}
