// Uses of temporal_resampling.h: the temporal stage.
{
    PdfsimParams p = pdfsim_params_default();
    p.frame_index = T_U(24);
    PdfsimBridgeSurface s = pdfsim_test_surface_default();
    PdfsimBridgeSurface sp = pdfsim_test_surface_default();
    pdfsim_uint2 px = pdfsim_uint2(T_U(25), T_U(26));
    pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
    pdfsim_bridge_load_surface(pdfsim_int2(px), true, sp);
    PdfsimTemporalInput ti;
    ti.history = pdfsim_reservoir_empty();
    ti.history.light_id = T_U(27);
    ti.history.W = T_F(56);
    ti.history.M = T_F(57);
    ti.history_lobe = pdfsim_lobe_state_reset();
    ti.history_valid = T_U(28) != 0u;
    ti.estimator_dir = pdfsim_float3(T_F(58), T_F(59), T_F(60));
    ti.estimator_weight = T_F(61);
    PdfsimReservoir cur = pdfsim_reservoir_empty();
    cur.M = 1.0f;
    PdfsimTemporalResult tr = pdfsim_temporal_resampling(cur, s, sp, ti, px, p);
    acc_u += tr.reservoir.light_id + (tr.disoccluded ? 1u : 0u);
    acc_f += tr.reservoir.W + tr.lobe.mean.x + tr.lobe.count;
}
