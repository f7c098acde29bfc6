// spatial_stage_bench.h - the engine side of the spatial-stage benchmark (bench_spatial_stage.cpp):
// a bridge over three buffers, in the portable subset, and the per-pixel body. The includer
// defines, before including it:
//   BENCH_GBUFFER(i)   uint4 texel of pixel i: x oct-packed normal (pdfsim_pack_oct, 16 bits),
//                      y linear depth (float bits), z roughness, w albedo luminance (float bits)
//   BENCH_RESERVOIR(i) PdfsimPackedReservoir of pixel i (the temporal pass's output)
//   BENCH_LOBE(i)      PdfsimPackedLobeState.data of pixel i (written with the params' alpha)
//   BENCH_ALPHA        the alpha the lobes were packed with (the push constants' vmf_alpha)
//   BENCH_WIDTH        the image width in pixels
// and PDFSIM_BRIDGE_PACKED_LOBES 0 or 1: the variant. Lights: two points at fixed positions,
// target luminance * max(n.l, 0) / d^2; visibility is never asked (bias correction off).
#ifndef PDFSIM_SPATIAL_STAGE_BENCH_H
#define PDFSIM_SPATIAL_STAGE_BENCH_H

struct PdfsimBridgeSurface
{
    pdfsim_float3 position;
    pdfsim_float3 normal;
    pdfsim_float depth;
    pdfsim_float roughness;
    pdfsim_float albedo;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include "pdfsim/stages.h"

PDFSIM_FUNC pdfsim_float3 bench_light_position(pdfsim_uint id)
{
    return id == 0u ? pdfsim_float3(-6.0f, 8.0f, 4.0f) : pdfsim_float3(7.0f, 5.0f, 9.0f);
}

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool previous_frame, PDFSIM_OUT(PdfsimBridgeSurface) surface)
{
    pdfsim_uint i = pdfsim_uint(pixel.y) * BENCH_WIDTH + pdfsim_uint(pixel.x);
    pdfsim_uint4 t = BENCH_GBUFFER(i);
    surface.normal = pdfsim_unpack_oct(t.x, 16u);
    surface.depth = pdfsim_asfloat(t.y);
    surface.roughness = pdfsim_asfloat(t.z);
    surface.albedo = pdfsim_asfloat(t.w);
    surface.position = pdfsim_float3(0.01f * pdfsim_float(pixel.x), 0.0f, surface.depth);
    return !previous_frame && surface.depth > 0.0f;
}
PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface surface)
{
    PdfsimSurfaceInfo o;
    o.normal = surface.normal;
    o.linear_depth = surface.depth;
    o.roughness = surface.roughness;
    o.albedo_luminance = surface.albedo;
    return o;
}
pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface surface, pdfsim_float3 u, PDFSIM_OUT(pdfsim_uint) light_id,
                                       PDFSIM_OUT(pdfsim_float2) light_uv, PDFSIM_OUT(pdfsim_float) source_pdf)
{
    light_id = u.x < 0.5f ? 0u : 1u;
    light_uv = pdfsim_float2(u.y, u.z);
    source_pdf = surface.depth > 0.0f ? 0.5f : 0.0f;
    return true;
}
pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                  pdfsim_bool previous_frame)
{
    if (light_id > 1u || previous_frame) return 0.0f;
    pdfsim_float3 l = bench_light_position(light_id) + pdfsim_float3(light_uv.x, light_uv.y, 0.0f) - surface.position;
    pdfsim_float d2 = max(dot(l, l), 1e-4f);
    return max(dot(surface.normal, l), 0.0f) * pdfsim_rsqrt(d2) / d2 * (light_id == 0u ? 40.0f : 60.0f);
}
pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                          pdfsim_bool previous_frame)
{
    pdfsim_float3 p = bench_light_position(light_id) + pdfsim_float3(light_uv.x, light_uv.y, previous_frame ? 1.0f : 0.0f);
    return p - surface.position;
}
pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv)
{
    return surface.depth > 0.0f && light_id <= 1u && light_uv.x >= 0.0f;
}
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                               pdfsim_bool previous_frame)
{
    return pdfsim_bridge_visible(surface, light_id, light_uv) || previous_frame;
}
pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimReservoir) reservoir)
{
    reservoir = pdfsim_reservoir_unpack(BENCH_RESERVOIR(pdfsim_uint(pixel.y) * BENCH_WIDTH + pdfsim_uint(pixel.x)));
    return true;
}
#if PDFSIM_BRIDGE_PACKED_LOBES
pdfsim_bool pdfsim_bridge_load_packed_lobe_state(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimPackedLobeState) lobe)
{
    lobe.data = BENCH_LOBE(pdfsim_uint(pixel.y) * BENCH_WIDTH + pdfsim_uint(pixel.x));
    return true;
}
#else
pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimLobeState) lobe)
{
    PdfsimPackedLobeState b;
    b.data = BENCH_LOBE(pdfsim_uint(pixel.y) * BENCH_WIDTH + pdfsim_uint(pixel.x));
    lobe = pdfsim_lobe_state_unpack(b, BENCH_ALPHA);
    return true;
}
#endif
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2 pixel, PdfsimBridgeSurface surface)
{
    return pdfsim_float3(0.0f, 0.0f, 0.0f * surface.depth * pdfsim_float(pixel.x));
}
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimReservoir) reservoir, PDFSIM_OUT(PdfsimLobeState) lobe)
{
    reservoir = pdfsim_reservoir_empty();
    lobe = pdfsim_lobe_state_reset();
    return pixel.x < 0;
}

// One pixel of the spatial pass, as an engine writes it in each mode: today's path unpacks the
// pixel's own state and calls pdfsim_spatial_resampling; the packed one hands the bits to
// pdfsim_spatial_resampling_packed.
PDFSIM_FUNC PdfsimSpatialResult bench_spatial_pixel(pdfsim_uint2 pixel, PdfsimParams p)
{
    pdfsim_uint i = pixel.y * BENCH_WIDTH + pixel.x;
    PdfsimBridgeSurface s;
    s.position = pdfsim_float3(0.0f, 0.0f, 0.0f);
    s.normal = pdfsim_float3(0.0f, 0.0f, 1.0f);
    s.depth = 0.0f;
    s.roughness = 0.0f;
    s.albedo = 0.0f;
    pdfsim_bool ok = pdfsim_bridge_load_surface(pdfsim_int2(pixel), false, s);
    PdfsimReservoir r = pdfsim_reservoir_unpack(BENCH_RESERVOIR(i));
    PdfsimPackedLobeState own;
    own.data = BENCH_LOBE(i);
#if PDFSIM_BRIDGE_PACKED_LOBES
    PdfsimSpatialResult o = pdfsim_spatial_resampling_packed(r, s, own, pixel, p);
#else
    PdfsimSpatialResult o = pdfsim_spatial_resampling(r, s, pdfsim_lobe_state_unpack(own, p.vmf_alpha), pixel, p);
#endif
    if (!ok) o.acceptance_sum = -1.0f;
    return o;
}

#endif
