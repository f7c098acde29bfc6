#version 460
// Compiles every scene header of the Vulkan sample as GLSL (glslang + spirv-val, at build time),
// binding scene_bvh.h's load functions to storage buffers and calling each public function, so
// a construct outside the portable subset fails the build. The HLSL twin: scene_headers.hlsl.
#extension GL_GOOGLE_include_directive : require
#include "pdfsim/pdfsim.glsl"
#include "scene_layout.h"
#include "scene_brdf.h"
#include "scene_lights.h"
#include "scene_bvh.h"
layout(local_size_x = 8) in;
layout(std430, binding = 0) readonly buffer B0 { SceneBvhNode g_nodes[]; };
layout(std430, binding = 1) readonly buffer B1 { SceneBvhTriangle g_tris[]; };
layout(std430, binding = 2) readonly buffer B2 { SceneRectLight g_lights[]; };
layout(std430, binding = 3) readonly buffer B3 { SceneVpl g_vpls[]; };
layout(std430, binding = 4) readonly buffer B4 { SceneAliasEntry g_alias[]; };
layout(std430, binding = 5) readonly buffer B5 { SceneMaterial g_materials[]; };
layout(std430, binding = 6) readonly buffer B6 { SceneVertex g_vertices[]; };
layout(std430, binding = 7) readonly buffer B7 { SceneTriangle g_triangles[]; };
layout(std430, binding = 8) buffer B8 { vec4 g_result[]; };
SceneBvhNode scene_load_bvh_node(uint i) { return g_nodes[i]; }
SceneBvhTriangle scene_load_bvh_triangle(uint i) { return g_tris[i]; }
void main()
{
    uint id = gl_GlobalInvocationID.x;
    uint bin = scene_alias_bin(float(id) / 64.0f, uint(g_alias.length()));
    uint i = scene_alias_choose(g_alias[bin], bin, 0.7f);
    SceneVpl vpl = g_vpls[i];
    SceneRectLight light = g_lights[vpl.light];
    SceneTriangle tri = g_triangles[id];
    SceneVertex v0 = g_vertices[tri.data.x];
    vec3 p = vec3(v0.position.x, v0.position.y, v0.position.z);
    vec3 n0 = vec3(v0.normal.x, v0.normal.y, v0.normal.z);
    vec3 t0 = vec3(v0.tangent.x, v0.tangent.y, v0.tangent.z);
    SceneMaterial mat = g_materials[tri.data.w];
    SceneShadingMaterial m = scene_material_at(mat, v0.position.w, v0.prev_position.w);
    vec3 n = scene_perturbed_normal(mat, v0.position.w, v0.prev_position.w, n0, t0, v0.tangent.w);
    vec3 c = scene_vpl_contribution(light, vpl, false, p, n, vec3(0.0f, 1.0f, 0.0f), m);
    float target = scene_vpl_target(light, vpl, true, p, n, vec3(0.0f, 1.0f, 0.0f), m);
    vec3 ng = scene_triangle_normal(p, vec3(g_vertices[tri.data.y].position.x, 0.0f, 0.0f), vec3(0.0f, 0.0f, 1.0f));
    bool vis = scene_visible(p, ng, id, scene_vpl_position(light, vpl, false));
    g_result[id] = vec4(c, (vis ? 1.0f : 0.0f) + target + vpl.pmf);
}
