// Bridge bodies appended to the README's HLSL example by tests/docs so that it compiles as a
// whole. A toy engine: a flat floor, one point light, no occluders.
bool pdfsim_bridge_load_surface(int2 pixel, bool previous_frame, out PdfsimBridgeSurface s)
{
    s.position = float3(float(pixel.x), float(pixel.y), 0.0);
    s.normal = float3(0.0, 0.0, 1.0);
    s.depth = 5.0;
    s.roughness = 0.5;
    s.albedo = float3(0.5, 0.5, 0.5);
    return pixel.x >= 0 && pixel.y >= 0;
}
PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface s)
{
    PdfsimSurfaceInfo i;
    i.normal = s.normal;
    i.linear_depth = s.depth;
    i.roughness = s.roughness;
    i.albedo_luminance = pdfsim_luminance(s.albedo);
    return i;
}
bool pdfsim_bridge_sample_light(PdfsimBridgeSurface s, float3 u, out uint light_id, out float2 light_uv, out float source_pdf)
{
    light_id = 0u;
    light_uv = float2(u.x, u.y);
    source_pdf = 1.0;
    return true;
}
float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface s, uint light_id, float2 light_uv, bool previous_frame)
{
    return float3(light_uv.x, light_uv.y, 10.0) - s.position;
}
float pdfsim_bridge_target(PdfsimBridgeSurface s, uint light_id, float2 light_uv, bool previous_frame)
{
    float3 v = pdfsim_bridge_sample_vector(s, light_id, light_uv, previous_frame);
    return max(dot(normalize(v), s.normal), 0.0) / max(dot(v, v), 1e-4);
}
bool pdfsim_bridge_visible(PdfsimBridgeSurface s, uint light_id, float2 light_uv) { return true; }
bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface s, uint light_id, float2 light_uv, bool previous_frame) { return true; }
bool pdfsim_bridge_load_reservoir(int2 pixel, out PdfsimReservoir r)
{
    r = pdfsim_reservoir_unpack(g_temporal[pixel.y * g.params.viewport_width + pixel.x]);
    return true;
}
bool pdfsim_bridge_load_lobe_state(int2 pixel, out PdfsimLobeState l)
{
    l = pdfsim_lobe_state_unpack(g_lobes[pixel.y * g.params.viewport_width + pixel.x], g.params.vmf_alpha);
    return true;
}
// The temporal pass's inputs (unused by the README's spatial pass): a static camera, no history.
float3 pdfsim_bridge_motion_vector(int2 pixel, PdfsimBridgeSurface s) { return float3(0.0, 0.0, 0.0); }
bool pdfsim_bridge_load_history(int2 pixel, out PdfsimReservoir r, out PdfsimLobeState l)
{
    r = pdfsim_reservoir_empty();
    l = pdfsim_lobe_state_reset();
    return false;
}
