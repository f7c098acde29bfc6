// tests/stage_contracts/packed_lobes_packed.cpp - the spatial stage built with the scene's bridge,
// with PDFSIM_BRIDGE_PACKED_LOBES = 1 (the bridge hands over the 4-byte lobe states).
#include "packed_lobes_scene.hpp"

namespace packed_bridge {
using namespace pdfsim;
using packed_lobes::scene;

struct PdfsimBridgeSurface
{
    packed_lobes::Surface s;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#define PDFSIM_BRIDGE_PACKED_LOBES 1
#include <pdfsim/stages.hpp>

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool, PdfsimBridgeSurface& surface)
{
    if (!scene().inside(pixel)) return false;
    surface.s = scene().surfaces[size_t(scene().index(pixel))];
    return surface.s.valid;
}
PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface surface)
{
    PdfsimSurfaceInfo i;
    i.normal = surface.s.normal;
    i.linear_depth = surface.s.depth;
    i.roughness = surface.s.roughness;
    i.albedo_luminance = surface.s.albedo;
    return i;
}
pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface, pdfsim_float3, pdfsim_uint& light_id, pdfsim_float2& light_uv,
                                       pdfsim_float& source_pdf)
{
    light_id = PDFSIM_INVALID_LIGHT;
    light_uv = pdfsim_float2(0.0f);
    source_pdf = 0.0f;
    return false;  // (the spatial stage never samples lights)
}
pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2, pdfsim_bool)
{
    return packed_lobes::scene_target(surface.s, light_id);
}
pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2, pdfsim_bool)
{
    return packed_lobes::scene_sample_vector(surface.s, light_id);
}
pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2)
{
    return packed_lobes::scene_visible(surface.s, light_id);
}
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2, pdfsim_bool)
{
    return packed_lobes::scene_visible(surface.s, light_id);
}
pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2 pixel, PdfsimReservoir& reservoir)
{
    reservoir = pdfsim_reservoir_empty();
    if (!scene().inside(pixel) || !scene().has_reservoir[size_t(scene().index(pixel))]) return false;
    reservoir = scene().reservoirs[size_t(scene().index(pixel))];
    return true;
}
pdfsim_bool pdfsim_bridge_load_packed_lobe_state(pdfsim_int2 pixel, PdfsimPackedLobeState& lobe)
{
    lobe.data = 0u;
    if (!scene().inside(pixel) || !scene().has_lobe[size_t(scene().index(pixel))]) return false;
    lobe.data = scene().lobes[size_t(scene().index(pixel))];
    return true;
}
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2, PdfsimBridgeSurface) { return pdfsim_float3(0.0f); }
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2, PdfsimReservoir& reservoir, PdfsimLobeState& lobe)
{
    reservoir = pdfsim_reservoir_empty();
    lobe = pdfsim_lobe_state_reset();
    return false;
}

PdfsimBridgeSurface own_surface(pdfsim_uint2 pixel)
{
    PdfsimBridgeSurface s;
    s.s = scene().surfaces[size_t(scene().index(pdfsim_int2(pixel)))];
    return s;
}

}  // namespace packed_bridge

namespace {
packed_lobes::SpatialOut out(const packed_bridge::PdfsimSpatialResult& r)
{
    packed_lobes::SpatialOut o;
    o.reservoir = r.reservoir;
    o.neighbors_used = r.neighbors_used;
    o.acceptance_sum = r.acceptance_sum;
    o.shadow_rays = r.shadow_rays;
    return o;
}
}  // namespace

namespace packed_lobes {
SpatialOut spatial_packed_state(pdfsim::PdfsimReservoir canonical, pdfsim::PdfsimLobeState own,
                                                 pdfsim::pdfsim_uint2 pixel, pdfsim::PdfsimParams p)
{
    return out(packed_bridge::pdfsim_spatial_resampling(canonical, packed_bridge::own_surface(pixel), own, pixel, p));
}
SpatialOut spatial_packed_bits(pdfsim::PdfsimReservoir canonical, pdfsim::PdfsimPackedLobeState own,
                                                pdfsim::pdfsim_uint2 pixel, pdfsim::PdfsimParams p)
{
    return out(packed_bridge::pdfsim_spatial_resampling_packed(canonical, packed_bridge::own_surface(pixel), own, pixel, p));
}
}  // namespace packed_lobes
