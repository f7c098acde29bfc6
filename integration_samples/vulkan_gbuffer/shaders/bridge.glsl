// ============================================================================================
// bridge.glsl - THE SAMPLE'S pdfsim BRIDGE, GLSL side: the buffers (set 0, frame_constants.h)
// and then the bridge bodies, which are one text for both languages (sample_bridge.h).
// Included by every GLSL shader of the sample; the HLSL twin is bridge.hlsl.
// Define VGB_READ_ONLY before including it in raster stages (no stores there).
// ============================================================================================
#extension GL_GOOGLE_include_directive : require
// The spatial pass reads the 4-byte lobe states as stored (pdfsim/bridge.h): set before the SDK.
#define PDFSIM_BRIDGE_PACKED_LOBES 1
#include "pdfsim/pdfsim.glsl"
#include "scene_layout.h"
#include "frame_constants.h"
#include "gbuffer_layout.h"

#ifdef VGB_READ_ONLY
#define VGB_ACCESS readonly
#else
#define VGB_ACCESS
#endif
#define VGB_DECLARE(b, T, name) layout(std430, set = 0, binding = b) VGB_ACCESS buffer name##_block { T name[]; };
#define VGB_GLOBAL  // a per-invocation global variable needs no qualifier in GLSL

VGB_DECLARE(VGB_B_FRAME, VgbFrameConstants, g_frame)
VGB_DECLARE(VGB_B_VERTICES, SceneVertex, g_vertices)
VGB_DECLARE(VGB_B_TRIANGLES, SceneTriangle, g_triangles)
VGB_DECLARE(VGB_B_BVH_NODES, SceneBvhNode, g_bvh_nodes)
VGB_DECLARE(VGB_B_BVH_TRIANGLES, SceneBvhTriangle, g_bvh_triangles)
VGB_DECLARE(VGB_B_MATERIALS, SceneMaterial, g_materials)
VGB_DECLARE(VGB_B_LIGHTS, SceneRectLight, g_lights)
VGB_DECLARE(VGB_B_VPLS, SceneVpl, g_vpls)
VGB_DECLARE(VGB_B_ALIAS, SceneAliasEntry, g_alias)
VGB_DECLARE(VGB_B_LIGHT_TILES, SceneLightTileEntry, g_light_tiles)
VGB_DECLARE(VGB_B_GBUFFER + 0, vec4, g_gbuffer0)
VGB_DECLARE(VGB_B_GBUFFER + 1, vec4, g_gbuffer1)
VGB_DECLARE(VGB_B_GBUFFER + 2, vec4, g_gbuffer2)
VGB_DECLARE(VGB_B_GBUFFER + 3, vec4, g_gbuffer3)
VGB_DECLARE(VGB_B_GBUFFER + 4, vec4, g_gbuffer4)
VGB_DECLARE(VGB_B_GBUFFER_PREV + 0, vec4, g_gbuffer_prev0)
VGB_DECLARE(VGB_B_GBUFFER_PREV + 1, vec4, g_gbuffer_prev1)
VGB_DECLARE(VGB_B_GBUFFER_PREV + 2, vec4, g_gbuffer_prev2)
VGB_DECLARE(VGB_B_GBUFFER_PREV + 3, vec4, g_gbuffer_prev3)
VGB_DECLARE(VGB_B_GBUFFER_PREV + 4, vec4, g_gbuffer_prev4)
#ifndef VGB_READ_ONLY
VGB_DECLARE(VGB_B_INITIAL, PdfsimPackedReservoir, g_initial)
VGB_DECLARE(VGB_B_ESTIMATOR, vec4, g_estimator)
VGB_DECLARE(VGB_B_TEMPORAL, PdfsimPackedReservoir, g_temporal)
VGB_DECLARE(VGB_B_LOBES, PdfsimPackedLobeState, g_lobes)
VGB_DECLARE(VGB_B_LOBES_PREV, PdfsimPackedLobeState, g_lobes_prev)
VGB_DECLARE(VGB_B_RESERVOIRS, PdfsimPackedReservoir, g_reservoirs)
VGB_DECLARE(VGB_B_RESERVOIRS_PREV, PdfsimPackedReservoir, g_reservoirs_prev)
VGB_DECLARE(VGB_B_BEAUTY, vec4, g_beauty)
VGB_DECLARE(VGB_B_DEBUG, vec4, g_debug)
VGB_DECLARE(VGB_B_REFERENCE, vec4, g_reference)
#endif

#if defined(VGB_RAY_QUERY) && !defined(VGB_READ_ONLY)
// The ray-query build (--shadow-rays ray-query; compute.comp enables GL_EXT_ray_query): shadow rays
// go through the device's acceleration structure over the BVH's own triangle buffer (primitive i of
// the one geometry is g_bvh_triangles[i], so the same triangles and the same skip rule as
// scene_bvh_any_hit). The geometry is not opaque, so every candidate is seen here and the origin's
// own triangle can be skipped; the first other candidate ends the query.
layout(set = 0, binding = VGB_B_TLAS) uniform accelerationStructureEXT g_tlas;
bool vgb_ray_query_any_hit(vec3 o, vec3 d, float tmax, uint skip)
{
    rayQueryEXT q;
    rayQueryInitializeEXT(q, g_tlas, gl_RayFlagsNoneEXT, 0xffu, o, 0.0f, d, tmax);
    for (uint i = 0u; i < VGB_RAY_QUERY_MAX_CANDIDATES; ++i)
    {
        if (!rayQueryProceedEXT(q)) return false;
        uint prim = uint(rayQueryGetIntersectionPrimitiveIndexEXT(q, false));
        if (floatBitsToUint(g_bvh_triangles[prim].v0.w) == skip) continue;
        rayQueryTerminateEXT(q);
        return true;
    }
    return true;  // the bound reached (conservative, as scene_bvh_any_hit's step bound)
}
#define SCENE_ANY_HIT vgb_ray_query_any_hit
#endif

#include "sample_bridge.h"
