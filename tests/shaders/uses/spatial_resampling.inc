// Uses of spatial_resampling.h: the spatial stage and its helpers.
{
    PdfsimParams p = pdfsim_params_default();
    p.frame_index = T_U(29);
    p.viewport_width = 16u;
    p.viewport_height = 16u;
    PdfsimBridgeSurface s = pdfsim_test_surface_default();
    pdfsim_uint2 px = pdfsim_uint2(T_U(30), T_U(31));
    pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
    PdfsimReservoir c = pdfsim_reservoir_empty();
    c.M = T_F(62);
    PdfsimLobeState l = pdfsim_lobe_state_reset();
    PdfsimSpatialResult sr = pdfsim_spatial_resampling(c, s, l, px, p);
    PdfsimPackedLobeState pk;
    pk.data = T_U(35);
    PdfsimSpatialResult sp = pdfsim_spatial_resampling_packed(c, s, pk, px, p);
    PdfsimVmf own = pdfsim_vmf_make(pdfsim_float3(T_F(67), T_F(68), T_F(69)), T_F(70));
    PdfsimSpatialResult sw = pdfsim_spatial_resampling_with_lobe(c, s, own, T_F(71), px, p);
    acc_u += sp.neighbors_used + sw.shadow_rays;
    acc_f += sp.acceptance_sum + sw.reservoir.W;
    pdfsim_int2 off = pdfsim_spatial_offset(T_U(32), T_U(33), T_F(63), T_F(64));
    acc_u += sr.reservoir.light_id + sr.neighbors_used + sr.shadow_rays + pdfsim_uint(off.x + off.y);
    acc_f += pdfsim_spatial_lin_gate(s, c.light_id, c.light_uv, p);
    acc_f += sr.reservoir.W + sr.acceptance_sum + pdfsim_effective_confidence(T_F(65), T_F(66), T_U(34));
}
