// tests/shaders/minimal_bridge_bodies.h - bodies of every pdfsim_bridge_* function for the
// header compile tests. Each body can be left out by defining PDFSIM_TEST_OMIT_<function name>:
// the negative test (expect_missing_body.cmake) does that and expects glslang to name the
// function. The values are simple but depend on the inputs, so nothing folds away.
#ifndef PDFSIM_TEST_MINIMAL_BRIDGE_BODIES_H
#define PDFSIM_TEST_MINIMAL_BRIDGE_BODIES_H

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_load_surface
pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool previous_frame, PDFSIM_OUT(PdfsimBridgeSurface) surface)
{
    surface.position = pdfsim_float3(pdfsim_float(pixel.x), pdfsim_float(pixel.y), previous_frame ? 1.0f : 0.0f);
    surface.normal = pdfsim_float3(0.0f, 0.0f, 1.0f);
    surface.roughness = 0.5f;
    return pixel.x >= 0 && pixel.y >= 0;
}
#endif

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_surface_info
PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface surface)
{
    PdfsimSurfaceInfo s;
    s.normal = surface.normal;
    s.linear_depth = 1.0f + surface.position.z;
    s.roughness = surface.roughness;
    s.albedo_luminance = 0.5f;
    return s;
}
#endif

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_sample_light
pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface surface, pdfsim_float3 u, PDFSIM_OUT(pdfsim_uint) light_id,
                                       PDFSIM_OUT(pdfsim_float2) light_uv, PDFSIM_OUT(pdfsim_float) source_pdf)
{
    light_id = u.x < 0.5f ? 0u : 1u;
    light_uv = pdfsim_float2(u.y, u.z);
    source_pdf = 0.5f + surface.roughness;
    return true;
}
#endif

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_target
pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                  pdfsim_bool previous_frame)
{
    return (previous_frame ? 0.5f : 1.0f) * (pdfsim_float(light_id) + light_uv.x + light_uv.y) * surface.normal.z;
}
#endif

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_sample_vector
pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                          pdfsim_bool previous_frame)
{
    pdfsim_float3 p = pdfsim_float3(light_uv.x, light_uv.y, 4.0f + pdfsim_float(light_id) + (previous_frame ? 0.1f : 0.0f));
    return p - surface.position;
}
#endif

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_visible
pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv)
{
    return light_id == 0u || light_uv.x > surface.roughness;
}
#endif

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_visible_conservative
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                               pdfsim_bool previous_frame)
{
    return previous_frame || light_id == 0u || light_uv.x > surface.roughness;
}
#endif

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_load_reservoir
pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimReservoir) reservoir)
{
    reservoir = pdfsim_reservoir_empty();
    reservoir.light_id = pdfsim_uint(pixel.x) & 1u;
    reservoir.target = 1.0f;
    reservoir.W = 1.0f;
    reservoir.M = 1.0f;
    return pixel.y >= 0;
}
#endif

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_load_lobe_state
pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimLobeState) lobe)
{
    lobe = pdfsim_lobe_state_reset();
    lobe.mean = pdfsim_float3(0.0f, 0.0f, 0.5f);
    lobe.weight = 1.0f;
    lobe.count = pdfsim_float(pixel.x & 7);
    return true;
}
#endif

// With PDFSIM_BRIDGE_PACKED_LOBES = 1 the stages read this one instead of the one above (the packed
// header tests leave the one above out, so that they prove it is not needed then).
#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_load_packed_lobe_state
pdfsim_bool pdfsim_bridge_load_packed_lobe_state(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimPackedLobeState) lobe)
{
    // Axis bits from the pixel, sharpness code 40, count (pixel.x & 7).
    lobe.data = (pdfsim_uint(pixel.x * 37 + pixel.y) & 0xfffffu) | (40u << 20) | ((pdfsim_uint(pixel.x) & 7u) << 27);
    return pixel.y >= 0;
}
#endif

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_motion_vector
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2 pixel, PdfsimBridgeSurface surface)
{
    return pdfsim_float3(0.25f * pdfsim_float(pixel.x & 3), -0.5f, 0.1f * surface.position.z);
}
#endif

#ifndef PDFSIM_TEST_OMIT_pdfsim_bridge_load_history
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimReservoir) reservoir, PDFSIM_OUT(PdfsimLobeState) lobe)
{
    reservoir = pdfsim_reservoir_empty();
    reservoir.light_id = pdfsim_uint(pixel.y) & 1u;
    reservoir.target = 2.0f;
    reservoir.W = 0.5f;
    reservoir.M = 4.0f;
    lobe = pdfsim_lobe_state_reset();
    lobe.count = pdfsim_float(pixel.y & 7);
    return pixel.x >= 1;
}
#endif

#endif
