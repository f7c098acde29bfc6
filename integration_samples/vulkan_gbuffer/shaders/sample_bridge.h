// ============================================================================================
// sample_bridge.h - THE SAMPLE'S pdfsim BRIDGE BODIES (pdfsim/bridge.h), one text for GLSL and
// HLSL. bridge.glsl / bridge.hlsl declare the buffers (g_*) and include this file.
//
// What the SDK sees:
//   - a surface is one G-buffer texel (gbuffer_layout.h) of this or the previous frame;
//   - light_id is a VPL index and light_uv its (s, t) on its rectangle; target, source pdf and
//     contribution are scene_lights.h's (discrete VPL measure: target / pmf is the RIS weight);
//   - a shadow ray is scene_visible() through the BVH (scene_bvh.h, same triangles as raster).
// Nothing here repeats an SDK or a scene formula: the stages and the scene headers are included.
// ============================================================================================
#ifndef VGB_SAMPLE_BRIDGE_H
#define VGB_SAMPLE_BRIDGE_H

#include "scene_brdf.h"
#include "scene_lights.h"
#include "scene_bvh.h"

SceneBvhNode scene_load_bvh_node(pdfsim_uint i) { return g_bvh_nodes[i]; }
SceneBvhTriangle scene_load_bvh_triangle(pdfsim_uint i) { return g_bvh_triangles[i]; }

// The vertex / material reads of the raster pass.
SceneVertex vgb_load_vertex(pdfsim_uint i) { return g_vertices[i]; }
SceneTriangle vgb_load_triangle(pdfsim_uint i) { return g_triangles[i]; }
SceneMaterial vgb_load_material(pdfsim_uint i) { return g_materials[i]; }

pdfsim_uint vgb_width() { return g_frame[0].sizes.x; }
pdfsim_uint vgb_height() { return g_frame[0].sizes.y; }
pdfsim_uint vgb_pixel_count() { return g_frame[0].sizes.x * g_frame[0].sizes.y; }
pdfsim_uint vgb_pixel_index(pdfsim_uint2 pixel) { return pixel.y * g_frame[0].sizes.x + pixel.x; }

// Clip-space position of a world point under the current or the previous camera.
pdfsim_float4 vgb_project(pdfsim_float3 p, pdfsim_bool previous)
{
    if (previous)
        return g_frame[0].prev_view_proj[0] * p.x + g_frame[0].prev_view_proj[1] * p.y + g_frame[0].prev_view_proj[2] * p.z +
               g_frame[0].prev_view_proj[3];
    return g_frame[0].view_proj[0] * p.x + g_frame[0].view_proj[1] * p.y + g_frame[0].view_proj[2] * p.z + g_frame[0].view_proj[3];
}

#ifndef VGB_READ_ONLY

// The engine's surface: everything shading and the heuristics need, read from one G-buffer texel.
struct PdfsimBridgeSurface
{
    pdfsim_float3 position;    // world (m)
    pdfsim_float depth;        // linear view depth (m)
    pdfsim_float3 normal;      // unit shading normal, facing the camera
    pdfsim_float3 geo_normal;  // unit geometric normal, facing the camera (ray offsets)
    pdfsim_float3 view;        // unit direction to the camera that saw it
    SceneShadingMaterial material;
    pdfsim_uint triangle_index;      // SceneTriangle index (the shadow ray skips it)
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include "pdfsim/stages.h"

// The per-pixel lobe state as stored (the SDK's packed form with the comparison's alpha).
PdfsimPackedLobeState vgb_lobe_pack(PdfsimLobeState s) { return pdfsim_lobe_state_pack(s, g_frame[0].params.vmf_alpha); }
PdfsimLobeState vgb_lobe_unpack(PdfsimPackedLobeState p) { return pdfsim_lobe_state_unpack(p, g_frame[0].params.vmf_alpha); }

// Shadow rays traced by this invocation (every bridge visibility call), for the rays-per-pixel count.
VGB_GLOBAL pdfsim_uint g_vgb_rays = 0u;

// Presampled light tiles (--light-tiles, scene_lights.h "Light tiles"): the tile this invocation's
// light sampling reads, set by the initial pass; VGB_NO_LIGHT_TILE (every other pass, and with
// tiles off) samples the alias table. The reference never uses tiles.
#define VGB_NO_LIGHT_TILE 0xffffffffu
VGB_GLOBAL pdfsim_uint g_vgb_light_tile = VGB_NO_LIGHT_TILE;
// The VPL of the last tile entry drawn (a copy of g_vpls[g_vgb_cached_vpl_id]): the target and
// the visibility test that follow a draw read it here instead of from g_vpls again, which is the
// random read the tiles exist to avoid.
VGB_GLOBAL pdfsim_uint g_vgb_cached_vpl_id = PDFSIM_INVALID_LIGHT;
VGB_GLOBAL SceneVpl g_vgb_cached_vpl;

// One G-buffer plane (gbuffer_layout.h) at pixel index i of this or the previous frame.
pdfsim_float4 vgb_gbuffer_plane(pdfsim_bool previous, pdfsim_uint plane, pdfsim_uint i)
{
    if (previous)
    {
        if (plane == 0u) return g_gbuffer_prev0[i];
        if (plane == 1u) return g_gbuffer_prev1[i];
        if (plane == 2u) return g_gbuffer_prev2[i];
        if (plane == 3u) return g_gbuffer_prev3[i];
        return g_gbuffer_prev4[i];
    }
    if (plane == 0u) return g_gbuffer0[i];
    if (plane == 1u) return g_gbuffer1[i];
    if (plane == 2u) return g_gbuffer2[i];
    if (plane == 3u) return g_gbuffer3[i];
    return g_gbuffer4[i];
}

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool previous_frame, PDFSIM_OUT(PdfsimBridgeSurface) surface)
{
    surface.position = pdfsim_float3(0.0f, 0.0f, 0.0f);
    surface.depth = 0.0f;
    surface.normal = pdfsim_float3(0.0f, 0.0f, 1.0f);
    surface.geo_normal = surface.normal;
    surface.view = surface.normal;
    surface.material.base_color = pdfsim_float3(0.0f, 0.0f, 0.0f);
    surface.material.roughness = 1.0f;
    surface.material.metallic = 0.0f;
    surface.material.f0 = 0.0f;
    surface.triangle_index = SCENE_BVH_NO_TRIANGLE;
    if (pixel.x < 0 || pixel.y < 0 || pdfsim_uint(pixel.x) >= vgb_width() || pdfsim_uint(pixel.y) >= vgb_height()) return false;
    pdfsim_uint i = vgb_pixel_index(pdfsim_uint2(pixel));
    pdfsim_float4 p0 = vgb_gbuffer_plane(previous_frame, 0u, i);
    if (!(p0.w > 0.0f)) return false;  // sky (or no previous frame yet: the buffer starts zeroed)
    pdfsim_float4 p1 = vgb_gbuffer_plane(previous_frame, 1u, i);
    pdfsim_float4 p2 = vgb_gbuffer_plane(previous_frame, 2u, i);
    pdfsim_float4 p3 = vgb_gbuffer_plane(previous_frame, 3u, i);
    pdfsim_float4 p4 = vgb_gbuffer_plane(previous_frame, 4u, i);
    surface.position = pdfsim_float3(p0.x, p0.y, p0.z);
    surface.depth = p0.w;
    surface.normal = pdfsim_float3(p1.x, p1.y, p1.z);
    surface.geo_normal = pdfsim_float3(p4.x, p4.y, p4.z);
    pdfsim_float4 eye = previous_frame ? g_frame[0].prev_camera_position : g_frame[0].camera_position;
    surface.view = pdfsim_safe_normalize(pdfsim_float3(eye.x, eye.y, eye.z) - surface.position, surface.normal);
    surface.material.base_color = pdfsim_float3(p2.x, p2.y, p2.z);
    surface.material.roughness = p1.w;
    surface.material.metallic = p2.w;
    surface.material.f0 = p3.z;
    surface.triangle_index = pdfsim_uint(p4.w);
    return true;
}

PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface surface)
{
    PdfsimSurfaceInfo s;
    s.normal = surface.normal;
    s.linear_depth = surface.depth;
    s.roughness = surface.material.roughness;
    // The diffuse albedo's luminance (what the material heuristic compares [RTXDI sample]).
    s.albedo_luminance = pdfsim_luminance(surface.material.base_color * (1.0f - surface.material.metallic));
    return s;
}

// A VPL and its light, or false for an out-of-range id (never trust an id from a buffer).
pdfsim_bool vgb_load_vpl(pdfsim_uint light_id, PDFSIM_OUT(SceneVpl) vpl, PDFSIM_OUT(SceneRectLight) light)
{
    pdfsim_uint safe = min(light_id, max(g_frame[0].sizes.z, 1u) - 1u);
    if (light_id == g_vgb_cached_vpl_id && light_id < g_frame[0].sizes.z)
        vpl = g_vgb_cached_vpl;
    else
        vpl = g_vpls[safe];
    light = g_lights[min(vpl.light, max(g_frame[0].sizes.w, 1u) - 1u)];
    return light_id < g_frame[0].sizes.z && vpl.light < g_frame[0].sizes.w;
}

// The alias table's draw (scene_lights.h) for u0, u1 in [0, 1): a VPL index; VPLs must exist.
// Shared by the direct draws below and the presampling pass (passes.h).
pdfsim_uint vgb_alias_draw(pdfsim_float u0, pdfsim_float u1)
{
    pdfsim_uint bin = scene_alias_bin(u0, g_frame[0].sizes.z);
    return scene_alias_choose(g_alias[bin], bin, u1);
}

pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface surface, pdfsim_float3 u, PDFSIM_OUT(pdfsim_uint) light_id,
                                       PDFSIM_OUT(pdfsim_float2) light_uv, PDFSIM_OUT(pdfsim_float) source_pdf)
{
    light_id = PDFSIM_INVALID_LIGHT;
    light_uv = pdfsim_float2(0.0f, 0.0f);
    source_pdf = 0.0f;
    if (g_frame[0].sizes.z == 0u) return false;
    pdfsim_uint id;
    pdfsim_uint tile_size = g_frame[0].options.z;
    if (g_vgb_light_tile != VGB_NO_LIGHT_TILE && tile_size > 0u)
    {
        // A presampled draw: the entry already holds an alias-table draw and its VPL (scene_lights.h),
        // kept for the target and the shadow ray that follow (vgb_load_vpl).
        SceneLightTileEntry e = g_light_tiles[scene_light_tile_slot(g_vgb_light_tile, u.x, tile_size)];
        id = e.id;
        g_vgb_cached_vpl_id = e.id;
        g_vgb_cached_vpl = e.vpl;
    }
    else
        id = vgb_alias_draw(u.x, u.y);
    SceneVpl vpl;
    SceneRectLight light;
    if (!vgb_load_vpl(id, vpl, light)) return false;  // also an out-of-range id from a buffer
    light_id = id;
    light_uv = pdfsim_float2(vpl.s, vpl.t);
    source_pdf = vpl.pmf;
    return true;
}

pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv)
{
    SceneVpl vpl;
    SceneRectLight light;
    if (!vgb_load_vpl(light_id, vpl, light)) return false;
    g_vgb_rays = g_vgb_rays + 1u;
    return scene_visible(surface.position, surface.geo_normal, surface.triangle_index, scene_vpl_position(light, vpl, false));
}

// The contribution f L (A/N) cos cos / d^2 (RGB) of a VPL, without visibility.
pdfsim_float3 vgb_contribution(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_bool previous_frame)
{
    SceneVpl vpl;
    SceneRectLight light;
    if (!vgb_load_vpl(light_id, vpl, light)) return pdfsim_float3(0.0f, 0.0f, 0.0f);
    return scene_vpl_contribution(light, vpl, previous_frame, surface.position, surface.normal, surface.view, surface.material);
}

pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv, pdfsim_bool previous_frame)
{
    pdfsim_float t = pdfsim_luminance(vgb_contribution(surface, light_id, previous_frame));
    // --no-visibility-reuse: the target includes visibility, so every resampled candidate is
    // shadow-tested (this frame's geometry only: the previous frame's BVH is not kept).
    if (g_frame[0].modes.w != 0u && !previous_frame && t > 0.0f && !pdfsim_bridge_visible(surface, light_id, light_uv)) t = 0.0f;
    return t;
}

pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                          pdfsim_bool previous_frame)
{
    SceneVpl vpl;
    SceneRectLight light;
    if (!vgb_load_vpl(light_id, vpl, light)) return pdfsim_float3(0.0f, 0.0f, 0.0f);
    return scene_vpl_position(light, vpl, previous_frame) - surface.position;
}

// Visibility for the bias correction's MIS weights: the exact test (always conservative), with
// the light's previous pose for previous-frame surfaces, traced against this frame's geometry
// (the previous frame's BVH is not kept; bridge.h states what that costs).
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                               pdfsim_bool previous_frame)
{
    SceneVpl vpl;
    SceneRectLight light;
    if (!vgb_load_vpl(light_id, vpl, light)) return false;
    g_vgb_rays = g_vgb_rays + 1u;
    return scene_visible(surface.position, surface.geo_normal, surface.triangle_index, scene_vpl_position(light, vpl, previous_frame));
}

// G-buffer plane 3: xy motion in pixels (previous minus current), w previous minus current depth.
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2 pixel, PdfsimBridgeSurface surface)
{
    if (pixel.x < 0 || pixel.y < 0 || pdfsim_uint(pixel.x) >= vgb_width() || pdfsim_uint(pixel.y) >= vgb_height())
        return pdfsim_float3(0.0f, 0.0f, 0.0f);
    pdfsim_float4 p3 = vgb_gbuffer_plane(false, 3u, vgb_pixel_index(pdfsim_uint2(pixel)));
    // The first frame has no history: a non-finite motion says so.
    if (g_frame[0].reference.z == 0u) return pdfsim_float3(PDFSIM_FLT_MAX, PDFSIM_FLT_MAX, 0.0f) * 2.0f;
    return pdfsim_float3(p3.x, p3.y, p3.w);
}

// The previous frame's final reservoir and lobe state (the other ping-pong half).
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimReservoir) reservoir, PDFSIM_OUT(PdfsimLobeState) lobe)
{
    reservoir = pdfsim_reservoir_empty();
    lobe = pdfsim_lobe_state_reset();
    if (g_frame[0].reference.z == 0u) return false;
    if (pixel.x < 0 || pixel.y < 0 || pdfsim_uint(pixel.x) >= vgb_width() || pdfsim_uint(pixel.y) >= vgb_height()) return false;
    pdfsim_uint j = vgb_pixel_index(pdfsim_uint2(pixel));
    reservoir = pdfsim_reservoir_unpack(g_reservoirs_prev[j]);
    lobe = vgb_lobe_unpack(g_lobes_prev[j]);
    return true;
}

pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimReservoir) reservoir)
{
    reservoir = pdfsim_reservoir_empty();
    if (pixel.x < 0 || pixel.y < 0 || pdfsim_uint(pixel.x) >= vgb_width() || pdfsim_uint(pixel.y) >= vgb_height()) return false;
    reservoir = pdfsim_reservoir_unpack(g_temporal[vgb_pixel_index(pdfsim_uint2(pixel))]);
    return true;
}

// The lobe state the spatial pass compares at pixel index i: this frame's (VGB_B_LOBES, written by
// this frame's temporal pass) or, with --spatial-lobes previous, the previous frame's
// (VGB_B_LOBES_PREV, the temporal pass's history slot: FrameContext::slots(Pass::spatial).lobe_read).
PdfsimPackedLobeState vgb_spatial_lobe(pdfsim_uint i)
{
    if (g_frame[0].options.x != 0u) return g_lobes_prev[i];
    return g_lobes[i];
}

// The spatial pass reads each neighbour's 4-byte lobe state as stored (PDFSIM_BRIDGE_PACKED_LOBES,
// set in bridge.glsl / bridge.hlsl): the stage decodes the comparison lobe straight from the bits.
pdfsim_bool pdfsim_bridge_load_packed_lobe_state(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimPackedLobeState) lobe)
{
    lobe.data = 0u;
    if (pixel.x < 0 || pixel.y < 0 || pdfsim_uint(pixel.x) >= vgb_width() || pdfsim_uint(pixel.y) >= vgb_height()) return false;
    lobe = vgb_spatial_lobe(vgb_pixel_index(pdfsim_uint2(pixel)));
    return true;
}

#endif  // !VGB_READ_ONLY
#endif  // VGB_SAMPLE_BRIDGE_H
