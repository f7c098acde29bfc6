// tests/gpu_parity/parity_bridge_bodies.h - bodies of every pdfsim_bridge_* function of the
// analytic parity bridge (see parity_bridge.h). Portable subset; the C++ mirror includes it in
// its own namespace after <pdfsim/stages.hpp>.
#ifndef PARITY_BRIDGE_BODIES_H
#define PARITY_BRIDGE_BODIES_H

PDFSIM_CONST pdfsim_uint PARITY_LIGHT_COUNT = 2u;

PDFSIM_FUNC pdfsim_float3 parity_light_center(pdfsim_uint id, pdfsim_bool previous_frame)
{
    if (id == 0u) return pdfsim_float3(-1.0f, 1.5f, 4.0f);
    return pdfsim_float3(previous_frame ? 1.3f : 1.5f, 0.25f, 6.0f);
}
PDFSIM_FUNC pdfsim_float3 parity_light_edge_u(pdfsim_uint id)
{
    return id == 0u ? pdfsim_float3(0.5f, 0.0f, 0.0f) : pdfsim_float3(0.3f, 0.0f, 0.0f);
}
PDFSIM_FUNC pdfsim_float3 parity_light_edge_v(pdfsim_uint id)
{
    return id == 0u ? pdfsim_float3(0.0f, 0.0f, 0.5f) : pdfsim_float3(0.0f, 0.3f, 0.0f);
}
PDFSIM_FUNC pdfsim_float3 parity_light_normal(pdfsim_uint id)
{
    return id == 0u ? pdfsim_float3(0.0f, -1.0f, 0.0f) : pdfsim_float3(0.0f, 0.0f, -1.0f);
}
PDFSIM_FUNC pdfsim_float parity_light_area(pdfsim_uint id)
{
    return id == 0u ? 1.0f : 0.36f;  // 4 |e_u| |e_v|
}
PDFSIM_FUNC pdfsim_float parity_light_radiance(pdfsim_uint id)
{
    return id == 0u ? 10.0f : 6.0f;
}
PDFSIM_FUNC pdfsim_float3 parity_light_point(pdfsim_uint id, pdfsim_float2 uv, pdfsim_bool previous_frame)
{
    return parity_light_center(id, previous_frame) + parity_light_edge_u(id) * (2.0f * uv.x - 1.0f) +
           parity_light_edge_v(id) * (2.0f * uv.y - 1.0f);
}

// The G-buffer: ray through pixel (x, y) (sub-pixel shift `shift` in x) against the floor/step.
PDFSIM_FUNC pdfsim_bool parity_surface_at(pdfsim_int2 pixel, pdfsim_float shift, PDFSIM_OUT(PdfsimBridgeSurface) s)
{
    s.position = pdfsim_float3(0.0f, 0.0f, 0.0f);
    s.normal = pdfsim_float3(0.0f, 1.0f, 0.0f);
    s.view = pdfsim_float3(0.0f, 0.0f, -1.0f);
    s.roughness = 0.5f;
    s.albedo = 0.5f;
    s.light_mask = 0u;
    if (pixel.x < 0 || pixel.y < 0 || pixel.x >= PARITY_GB_SIZE || pixel.y >= PARITY_GB_SIZE) return false;
    pdfsim_float fx = pdfsim_float(pixel.x) + 0.5f + shift;
    pdfsim_float fy = pdfsim_float(pixel.y) + 0.5f;
    pdfsim_float3 d = pdfsim_float3((fx - 8.0f) * 0.075f, (fy - 8.0f) * 0.075f - 0.3f, 1.0f);
    if (!(d.y < 0.0f)) return false;  // sky
    pdfsim_float plane = pixel.x >= 10 ? -0.7f : -1.0f;
    pdfsim_float t = plane / d.y;
    s.position = d * t;
    if (s.position.z > 30.0f) return false;  // beyond the far plane: sky
    pdfsim_float tx = pdfsim_float((pixel.x * 7 + pixel.y * 3) % 9 - 4) * 0.06f;
    pdfsim_float tz = pdfsim_float((pixel.x * 5 + pixel.y * 11) % 7 - 3) * 0.05f;
    s.normal = pdfsim_safe_normalize(pdfsim_float3(tx, 1.0f, tz), pdfsim_float3(0.0f, 1.0f, 0.0f));
    s.view = pdfsim_safe_normalize(-s.position, pdfsim_float3(0.0f, 0.0f, -1.0f));
    s.roughness = 0.05f + 0.1f * pdfsim_float((pixel.x * 3 + pixel.y * 5) % 10);
    s.albedo = 0.2f + 0.07f * pdfsim_float((pixel.x * 13 + pixel.y * 7) % 11);
    s.light_mask = 3u;
    if (pixel.x == 3 && pixel.y == 5) s.light_mask = 0u;  // no light can be sampled here
    if (pixel.x == 6 && pixel.y == 2) s.light_mask = 2u;  // only light 1
    return true;
}

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool previous_frame, PDFSIM_OUT(PdfsimBridgeSurface) surface)
{
    return parity_surface_at(pixel, previous_frame ? -0.37f : 0.0f, surface);
}

PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface surface)
{
    PdfsimSurfaceInfo i;
    i.normal = surface.normal;
    i.linear_depth = surface.position.z;
    i.roughness = surface.roughness;
    i.albedo_luminance = surface.albedo;
    return i;
}

pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface surface, pdfsim_float3 u, PDFSIM_OUT(pdfsim_uint) light_id,
                                       PDFSIM_OUT(pdfsim_float2) light_uv, PDFSIM_OUT(pdfsim_float) source_pdf)
{
    light_id = PDFSIM_INVALID_LIGHT;
    light_uv = pdfsim_float2(0.0f, 0.0f);
    source_pdf = 0.0f;
    if (surface.light_mask == 0u) return false;
    pdfsim_float choose = 1.0f;
    if (surface.light_mask == 3u)
    {
        light_id = u.x < 0.5f ? 0u : 1u;
        choose = 0.5f;
    }
    else
        light_id = (surface.light_mask & 1u) != 0u ? 0u : 1u;
    light_uv = pdfsim_float2(u.y, u.z);
    source_pdf = choose / parity_light_area(light_id);  // area measure, like the target
    return true;
}

// Luminance of (diffuse + a Blinn-like lobe) * radiance * geometry term, in area measure.
pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                  pdfsim_bool previous_frame)
{
    if (light_id >= PARITY_LIGHT_COUNT) return 0.0f;
    pdfsim_float3 l = parity_light_point(light_id, light_uv, previous_frame) - surface.position;
    pdfsim_float d2 = dot(l, l);
    if (!(d2 > 1e-8f)) return 0.0f;
    pdfsim_float3 wi = l * (1.0f / sqrt(d2));
    pdfsim_float cos_s = dot(surface.normal, wi);
    pdfsim_float cos_l = -dot(parity_light_normal(light_id), wi);
    if (!(cos_s > 0.0f) || !(cos_l > 0.0f)) return 0.0f;
    pdfsim_float3 h = pdfsim_safe_normalize(wi + surface.view, surface.normal);
    pdfsim_float nh = max(dot(surface.normal, h), 0.0f);
    pdfsim_float nh2 = nh * nh;
    pdfsim_float nh4 = nh2 * nh2;
    pdfsim_float nh8 = nh4 * nh4;
    pdfsim_float nh16 = nh8 * nh8;
    pdfsim_float brdf = surface.albedo * PDFSIM_INV_TWO_PI * 2.0f + (1.0f - surface.roughness) * 2.0f * nh16;
    return parity_light_radiance(light_id) * brdf * cos_s * cos_l / d2;
}

pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                          pdfsim_bool previous_frame)
{
    if (light_id >= PARITY_LIGHT_COUNT) return pdfsim_float3(0.0f, 0.0f, 0.0f);
    return parity_light_point(light_id, light_uv, previous_frame) - surface.position;
}

// Segment from the surface (offset along the normal) to the light point against the sphere
// centre (0.2, -0.55, 5), radius 0.4.
pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv)
{
    if (light_id >= PARITY_LIGHT_COUNT) return false;
    pdfsim_float3 o = surface.position + surface.normal * 1e-3f;
    pdfsim_float3 d = parity_light_point(light_id, light_uv, false) - o;
    pdfsim_float3 oc = o - pdfsim_float3(0.2f, -0.55f, 5.0f);
    pdfsim_float a = dot(d, d);
    pdfsim_float b = dot(oc, d);
    pdfsim_float c = dot(oc, oc) - 0.16f;
    pdfsim_float disc = b * b - a * c;
    if (!(disc > 0.0f) || !(a > 0.0f)) return true;
    pdfsim_float sq = sqrt(disc);
    pdfsim_float t0 = (-b - sq) / a;
    pdfsim_float t1 = (-b + sq) / a;
    return !(t1 > 0.0f && t0 < 1.0f);
}

// Conservative visibility: the exact segment test (the sphere does not move between frames, so
// previous_frame changes nothing).
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                               pdfsim_bool previous_frame)
{
    pdfsim_bool v = pdfsim_bridge_visible(surface, light_id, light_uv);
    return previous_frame ? v : v;  // (uses the parameter: C++ -Wunused-parameter, no (void) in shaders)
}

PDFSIM_FUNC pdfsim_int parity_scene_base(pdfsim_int2 pixel)
{
    return (pixel.y * PARITY_GB_SIZE + pixel.x) * PARITY_SCENE_WORDS;
}

pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimReservoir) reservoir)
{
    reservoir = pdfsim_reservoir_empty();
    if (pixel.x < 0 || pixel.y < 0 || pixel.x >= PARITY_GB_SIZE || pixel.y >= PARITY_GB_SIZE) return false;
    pdfsim_int b = parity_scene_base(pixel);
    if ((PARITY_SCENE(b + 6) & 1u) == 0u) return false;
    PdfsimPackedReservoir p;
    p.data = pdfsim_uint4(PARITY_SCENE(b), PARITY_SCENE(b + 1), PARITY_SCENE(b + 2), PARITY_SCENE(b + 3));
    reservoir = pdfsim_reservoir_unpack(p);
    return true;
}

pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimLobeState) lobe)
{
    lobe = pdfsim_lobe_state_reset();
    if (pixel.x < 0 || pixel.y < 0 || pixel.x >= PARITY_GB_SIZE || pixel.y >= PARITY_GB_SIZE) return false;
    pdfsim_int b = parity_scene_base(pixel);
    if ((PARITY_SCENE(b + 6) & 2u) == 0u) return false;
    PdfsimPackedLobeState p;
    p.data = PARITY_SCENE(b + 4);  // (b + 5 is unused: the lobe state is 4 bytes)
    lobe = pdfsim_lobe_state_unpack(p, pdfsim_params_default().vmf_alpha);
    return true;
}

// With PDFSIM_BRIDGE_PACKED_LOBES = 1 (the packed parity build) the spatial stage reads the same
// word as stored, and decodes it with the params' alpha (the unpacking body above uses the default
// alpha 100, so the two builds differ on rows with another alpha: each build is compared only with
// its own C++ mirror).
pdfsim_bool pdfsim_bridge_load_packed_lobe_state(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimPackedLobeState) lobe)
{
    lobe.data = 0u;
    if (pixel.x < 0 || pixel.y < 0 || pixel.x >= PARITY_GB_SIZE || pixel.y >= PARITY_GB_SIZE) return false;
    pdfsim_int b = parity_scene_base(pixel);
    if ((PARITY_SCENE(b + 6) & 2u) == 0u) return false;
    lobe.data = PARITY_SCENE(b + 4);
    return true;
}

// Motion back to the previous frame: the previous camera sat 0.37 pixels to the left, so a point
// lay 0.37 pixels further right last frame (depth unchanged: the shift is sideways). A per-pixel
// term of -0.5 .. +1 pixels moves some reprojections across a pixel border or the step's edge
// (x = 10), so the search runs; two pixels send non-finite and off-screen motion.
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2 pixel, PdfsimBridgeSurface surface)
{
    if (pixel.x == 7 && pixel.y == 13) return pdfsim_float3(pdfsim_asfloat(0x7fc00000u), 0.0f, 0.0f);
    if (pixel.x == 4 && pixel.y == 12) return pdfsim_float3(1e30f, 0.0f, 0.0f);
    pdfsim_float jitter = 0.5f * pdfsim_float((pixel.x * 3 + pixel.y * 5) % 4 - 1);
    return pdfsim_float3(0.37f + jitter, 0.0f, 0.01f * surface.position.x);  // z: a small depth change, well inside 10 %
}

// The previous frame's reservoir and lobe state come from the same scene buffer as the current
// frame's (bit 0 of the flags: available; a missing lobe state reads as reset).
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimReservoir) reservoir, PDFSIM_OUT(PdfsimLobeState) lobe)
{
    lobe = pdfsim_lobe_state_reset();
    if (!pdfsim_bridge_load_reservoir(pixel, reservoir)) return false;
    PdfsimLobeState l = pdfsim_lobe_state_reset();
    if (pdfsim_bridge_load_lobe_state(pixel, l)) lobe = l;
    return true;
}

#endif
