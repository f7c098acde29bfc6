// ============================================================================================
// bridge.hlsl - THE SAMPLE'S pdfsim BRIDGE, HLSL side: the buffers (set 0, frame_constants.h)
// and then the bridge bodies, which are one text for both languages (sample_bridge.h).
// Included by every HLSL shader of the sample; the GLSL twin is bridge.glsl.
// Define VGB_READ_ONLY before including it in raster stages (no stores there).
// ============================================================================================
// The spatial pass reads the 4-byte lobe states as stored (pdfsim/bridge.h): set before the SDK.
#define PDFSIM_BRIDGE_PACKED_LOBES 1
#include "pdfsim/pdfsim.hlsli"
#include "scene_layout.h"
#include "frame_constants.h"
#include "gbuffer_layout.h"

// register() as well as vk::binding, so a DXIL build binds the same slots.
#ifdef VGB_READ_ONLY
#define VGB_DECLARE(b, T, name) [[vk::binding(b, 0)]] StructuredBuffer<T> name : register(t##b);
#else
#define VGB_DECLARE(b, T, name) [[vk::binding(b, 0)]] RWStructuredBuffer<T> name : register(u##b);
#endif
#define VGB_GLOBAL static  // a per-invocation global variable

VGB_DECLARE(0, VgbFrameConstants, g_frame)
VGB_DECLARE(1, SceneVertex, g_vertices)
VGB_DECLARE(2, SceneTriangle, g_triangles)
VGB_DECLARE(3, SceneBvhNode, g_bvh_nodes)
VGB_DECLARE(4, SceneBvhTriangle, g_bvh_triangles)
VGB_DECLARE(5, SceneMaterial, g_materials)
VGB_DECLARE(6, SceneRectLight, g_lights)
VGB_DECLARE(7, SceneVpl, g_vpls)
VGB_DECLARE(8, SceneAliasEntry, g_alias)
VGB_DECLARE(29, SceneLightTileEntry, g_light_tiles)
VGB_DECLARE(9, float4, g_gbuffer0)
VGB_DECLARE(10, float4, g_gbuffer1)
VGB_DECLARE(11, float4, g_gbuffer2)
VGB_DECLARE(12, float4, g_gbuffer3)
VGB_DECLARE(13, float4, g_gbuffer4)
VGB_DECLARE(14, float4, g_gbuffer_prev0)
VGB_DECLARE(15, float4, g_gbuffer_prev1)
VGB_DECLARE(16, float4, g_gbuffer_prev2)
VGB_DECLARE(17, float4, g_gbuffer_prev3)
VGB_DECLARE(18, float4, g_gbuffer_prev4)
#ifndef VGB_READ_ONLY
VGB_DECLARE(19, PdfsimPackedReservoir, g_initial)
VGB_DECLARE(20, float4, g_estimator)
VGB_DECLARE(21, PdfsimPackedReservoir, g_temporal)
VGB_DECLARE(22, PdfsimPackedLobeState, g_lobes)
VGB_DECLARE(23, PdfsimPackedLobeState, g_lobes_prev)
VGB_DECLARE(24, PdfsimPackedReservoir, g_reservoirs)
VGB_DECLARE(25, PdfsimPackedReservoir, g_reservoirs_prev)
VGB_DECLARE(26, float4, g_beauty)
VGB_DECLARE(27, float4, g_debug)
VGB_DECLARE(28, float4, g_reference)
#endif
// The literal slots above are VGB_B_* (frame_constants.h); register(u##b) needs literals.
#if VGB_B_REFERENCE != 28 || VGB_B_LIGHT_TILES != 29 || VGB_B_GBUFFER != 9 || VGB_B_GBUFFER_PREV != 14 || VGB_B_INITIAL != 19
#error "bridge.hlsl: binding numbers out of step with frame_constants.h"
#endif

#if defined(VGB_RAY_QUERY) && !defined(VGB_READ_ONLY)
// The ray-query build (--shadow-rays ray-query; DXC -T cs_6_5 and Slang; glslang's HLSL front end
// has no RayQuery): as in bridge.glsl, shadow rays go through the device's acceleration structure
// over g_bvh_triangles (primitive i is g_bvh_triangles[i]); the geometry is not opaque, so every
// candidate comes here and the origin's own triangle is skipped.
[[vk::binding(30, 0)]] RaytracingAccelerationStructure g_tlas : register(t30);
#if VGB_B_TLAS != 30
#error "bridge.hlsl: the acceleration structure's binding is out of step with frame_constants.h"
#endif
bool vgb_ray_query_any_hit(float3 o, float3 d, float tmax, uint skip)
{
    RayDesc ray;
    ray.Origin = o;
    ray.TMin = 0.0f;
    ray.Direction = d;
    ray.TMax = tmax;
    RayQuery<RAY_FLAG_NONE> q;
    q.TraceRayInline(g_tlas, RAY_FLAG_NONE, 0xff, ray);
    for (uint i = 0u; i < VGB_RAY_QUERY_MAX_CANDIDATES; ++i)
    {
        if (!q.Proceed()) return false;
        if (asuint(g_bvh_triangles[q.CandidatePrimitiveIndex()].v0.w) == skip) continue;
        q.Abort();
        return true;
    }
    return true;  // the bound reached (conservative, as scene_bvh_any_hit's step bound)
}
#define SCENE_ANY_HIT vgb_ray_query_any_hit
#endif

#include "sample_bridge.h"
