// Uses of bridge.h: every bridge function, called directly.
{
    PdfsimBridgeSurface s = pdfsim_test_surface_default();
    pdfsim_int2 px = pdfsim_int2(pdfsim_int(T_U(18)), pdfsim_int(T_U(19)));
    acc_u += pdfsim_bridge_load_surface(px, T_U(20) != 0u, s) ? 1u : 0u;
    PdfsimSurfaceInfo info = pdfsim_bridge_surface_info(s);
    pdfsim_uint id = 0u;
    pdfsim_float2 uv = pdfsim_float2(0.0f, 0.0f);
    pdfsim_float pdf = 0.0f;
    acc_u += pdfsim_bridge_sample_light(s, pdfsim_float3(T_F(53), T_F(54), T_F(55)), id, uv, pdf) ? 2u : 0u;
    acc_f += info.linear_depth + pdf + pdfsim_bridge_target(s, id, uv, false);
    acc_f += pdfsim_bridge_sample_vector(s, id, uv, true).z;
    acc_u += pdfsim_bridge_visible(s, id, uv) ? 4u : 0u;
    acc_u += pdfsim_bridge_visible_conservative(s, id, uv, T_U(20) != 0u) ? 32u : 0u;
    PdfsimReservoir r = pdfsim_reservoir_empty();
    PdfsimLobeState l = pdfsim_lobe_state_reset();
    acc_u += pdfsim_bridge_load_reservoir(px, r) ? 8u : 0u;
#if PDFSIM_BRIDGE_PACKED_LOBES
    PdfsimPackedLobeState pl;
    pl.data = 0u;
    acc_u += pdfsim_bridge_load_packed_lobe_state(px, pl) ? 16u : 0u;
    acc_f += pdfsim_lobe_state_packed_count(pl);
#else
    acc_u += pdfsim_bridge_load_lobe_state(px, l) ? 16u : 0u;
#endif
    acc_f += r.W + l.count;
    acc_f += pdfsim_bridge_motion_vector(px, s).y;
    acc_u += pdfsim_bridge_load_history(px, r, l) ? 32u : 0u;
    acc_f += r.M + l.weight;
}
