// tests/stage_contracts/packed_lobes_bridge_common.inc - the bridge bodies that do not read a lobe,
// shared by packed_lobes_packed.cpp and packed_lobes_unpacked.cpp. Each includes this inside its
// own bridge namespace after <pdfsim/stages.hpp> (with or without PDFSIM_BRIDGE_PACKED_LOBES) and
// then defines its own lobe load, so the two builds differ in exactly that.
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

packed_lobes::SpatialOut out_of(const PdfsimSpatialResult& r)
{
    packed_lobes::SpatialOut o;
    o.reservoir = r.reservoir;
    o.neighbors_used = r.neighbors_used;
    o.acceptance_sum = r.acceptance_sum;
    o.shadow_rays = r.shadow_rays;
    return o;
}
