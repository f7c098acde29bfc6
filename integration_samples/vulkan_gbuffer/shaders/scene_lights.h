// scene_lights.h - rectangle area lights as virtual point lights (VPLs), sampled by power through
// an alias table. One text for GLSL, HLSL and C++ (include pdfsim's entry, scene_layout.h and
// scene_brdf.h first). The functions take the loaded structs, so each language binds its own
// buffers: the caller loads SceneAliasEntry / SceneVpl / SceneRectLight by index.
//
// Measure convention (what the SDK's bridge sees, pdfsim/bridge.h):
//   light_id = the VPL index i; light_uv = the VPL's (s, t) on its rectangle (informative only);
//   VPL i of light l stands for the area A_l / N_l around the point x_i(s, t);
//   contribution_i = f(v, l) * L_l * (A_l / N_l) * cos_l * cos_s / d^2        (W m^-2 * BRDF; RGB)
//     (cos_s inside scene_brdf_cos, cos_l = max(0, n_l . -l) on the emitting side only);
//   target p^(i) = luminance(contribution_i) (no visibility);
//   source pmf_i = power_i / total power, power_i = luminance(L_l) * (A_l / N_l) * pi
//     (the Lambertian emitter's flux per unit radiance: pi A), stored in SceneVpl::pmf;
// both in the discrete VPL measure, so target / pmf is the RIS weight and f(y) W estimates
// sum_i contribution_i * V_i: the light's integral over its N_l-point discretization (with the
// host's stratified VPL points, docs/scenes.md).
#ifndef SCENE_LIGHTS_H
#define SCENE_LIGHTS_H

#ifndef SCENE_BRDF_H
#error "scene_lights.h: include scene_layout.h and scene_brdf.h first"
#endif

// The light's rectangle at the current (previous = false) or previous frame.
PDFSIM_FUNC void scene_rect_light_pose(SceneRectLight light, pdfsim_bool previous, PDFSIM_OUT(pdfsim_float3) corner,
                                       PDFSIM_OUT(pdfsim_float3) edge_u, PDFSIM_OUT(pdfsim_float3) edge_v)
{
    if (previous)
    {
        corner = pdfsim_float3(light.prev_corner.x, light.prev_corner.y, light.prev_corner.z);
        edge_u = pdfsim_float3(light.prev_edge_u.x, light.prev_edge_u.y, light.prev_edge_u.z);
        edge_v = pdfsim_float3(light.prev_edge_v.x, light.prev_edge_v.y, light.prev_edge_v.z);
    }
    else
    {
        corner = pdfsim_float3(light.corner.x, light.corner.y, light.corner.z);
        edge_u = pdfsim_float3(light.edge_u.x, light.edge_u.y, light.edge_u.z);
        edge_v = pdfsim_float3(light.edge_v.x, light.edge_v.y, light.edge_v.z);
    }
}

// The emitting side's unit normal, normalize(cross(edge_u, edge_v)).
PDFSIM_FUNC pdfsim_float3 scene_rect_light_normal(SceneRectLight light, pdfsim_bool previous)
{
    pdfsim_float3 c;
    pdfsim_float3 eu;
    pdfsim_float3 ev;
    scene_rect_light_pose(light, previous, c, eu, ev);
    return pdfsim_safe_normalize(cross(eu, ev), pdfsim_float3(0.0f, -1.0f, 0.0f));
}

// A VPL's world position with its light's current or previous pose.
PDFSIM_FUNC pdfsim_float3 scene_vpl_position(SceneRectLight light, SceneVpl vpl, pdfsim_bool previous)
{
    pdfsim_float3 c;
    pdfsim_float3 eu;
    pdfsim_float3 ev;
    scene_rect_light_pose(light, previous, c, eu, ev);
    return c + eu * vpl.s + ev * vpl.t;
}

// The area one VPL stands for: A_l / N_l (m^2); 0 for a light without VPLs.
PDFSIM_FUNC pdfsim_float scene_vpl_area(SceneRectLight light)
{
    pdfsim_uint count = light.vpls.y;
    if (count == 0u) return 0.0f;
    return light.corner.w / pdfsim_float(count);
}

// The radiance of a VPL's light (W m^-2 sr^-1, RGB).
PDFSIM_FUNC pdfsim_float3 scene_vpl_radiance(SceneRectLight light)
{
    return pdfsim_float3(light.radiance.x, light.radiance.y, light.radiance.z);
}

// Alias-table sampling, step 1: the bin that u in [0, 1) falls in (0 .. count - 1; 0 when count is 0).
PDFSIM_FUNC pdfsim_uint scene_alias_bin(pdfsim_float u, pdfsim_uint count)
{
    if (count == 0u) return 0u;
    pdfsim_float uc = pdfsim_clamp_finite(u, 0.0f, 1.0f);
    pdfsim_uint bin = pdfsim_uint(uc * pdfsim_float(count));
    return min(bin, count - 1u);
}

// Alias-table sampling, step 2: with the bin's entry loaded, the VPL chosen by u2 in [0, 1).
// pmf(i) = (keep_i + sum over bins j aliasing to i of (1 - keep_j)) / count = SceneVpl::pmf.
PDFSIM_FUNC pdfsim_uint scene_alias_choose(SceneAliasEntry entry, pdfsim_uint bin, pdfsim_float u2)
{
    return (u2 < entry.keep) ? bin : entry.alias;
}

// The contribution of one VPL at a surface point (no visibility), the measure convention above:
// f * L * (A/N) * cos_l * cos_s / d^2 (RGB). `position` is the shading point, `n` its unit shading
// normal, `v` the unit direction to the viewer. Zero behind the light, below the surface's horizon
// or for a VPL closer than 1e-4 m (no 1/d^2 blow-up; the scenes keep lights away from geometry).
PDFSIM_FUNC pdfsim_float3 scene_vpl_contribution(SceneRectLight light, SceneVpl vpl, pdfsim_bool previous,
                                                 pdfsim_float3 position, pdfsim_float3 n, pdfsim_float3 v,
                                                 SceneShadingMaterial material)
{
    pdfsim_float3 to_light = scene_vpl_position(light, vpl, previous) - position;
    pdfsim_float d2 = dot(to_light, to_light);
    if (!(d2 > 1e-8f) || !pdfsim_is_finite(d2)) return pdfsim_float3(0.0f, 0.0f, 0.0f);
    pdfsim_float3 l = to_light * pdfsim_rsqrt(d2);
    pdfsim_float cos_l = -dot(scene_rect_light_normal(light, previous), l);
    if (!(cos_l > 0.0f)) return pdfsim_float3(0.0f, 0.0f, 0.0f);
    pdfsim_float3 fcos = scene_brdf_cos(material, n, v, l);
    return fcos * scene_vpl_radiance(light) * (scene_vpl_area(light) * cos_l / d2);
}

// The target function p^ of a VPL: luminance of its contribution (no visibility).
PDFSIM_FUNC pdfsim_float scene_vpl_target(SceneRectLight light, SceneVpl vpl, pdfsim_bool previous,
                                          pdfsim_float3 position, pdfsim_float3 n, pdfsim_float3 v,
                                          SceneShadingMaterial material)
{
    return pdfsim_luminance(scene_vpl_contribution(light, vpl, previous, position, n, v, material));
}

// ---- Light tiles (--light-tiles) --------------------------------------------------------------
// Presampling [Wyman and Panteleev 2021, "Rearchitecting Spatiotemporal Resampling for
// Production", HPG]: a pass draws T tiles of S VPLs each from the alias table (pmf_i) and copies
// each VPL's data into its entry; the initial pass of a block of pixels then takes its candidates
// uniformly from one tile. Every entry is an independent draw from pmf, and the tile and the entry
// are chosen independently of it, so each candidate is distributed by pmf_i exactly as a direct
// alias-table draw and its RIS weight keeps target / pmf_i: the estimator stays unbiased.
// The candidates of one pixel now share a tile (two of them may be the same entry), which adds
// correlation, not bias; S = 1024 entries against 32 candidates keeps repeats rare (39 % of
// pixels draw some entry twice in a frame: 1 - prod over k < 32 of (1 - k / 1024)). What it buys: the
// initial pass reads T S entries' worth of light data per frame at random addresses (in the
// presampling pass) instead of two random reads per candidate, and its own reads stay inside
// one tile of 20 S bytes.

// The tile (0 .. tile_count - 1) that u in [0, 1) picks; 0 when tile_count is 0.
PDFSIM_FUNC pdfsim_uint scene_light_tile_pick(pdfsim_float u, pdfsim_uint tile_count)
{
    return scene_alias_bin(u, tile_count);
}

// The buffer index of the entry that u in [0, 1) picks in tile `tile` of `tile_size` entries
// (entries of tile t are t * tile_size .. t * tile_size + tile_size - 1).
PDFSIM_FUNC pdfsim_uint scene_light_tile_slot(pdfsim_uint tile, pdfsim_float u, pdfsim_uint tile_size)
{
    return tile * tile_size + scene_alias_bin(u, tile_size);
}

#endif  // SCENE_LIGHTS_H
