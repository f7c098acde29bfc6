// Uses of temporal_resampling.h: the reprojection helpers, the merge and the temporal stage.
{
    PdfsimParams p = pdfsim_params_default();
    p.frame_index = T_U(24);
    p.viewport_width = 16u;
    p.viewport_height = 16u;
    p.temporal_search_radius = T_U(29) & 3u;
    PdfsimBridgeSurface s = pdfsim_test_surface_default();
    pdfsim_uint2 px = pdfsim_uint2(T_U(25), T_U(26));
    pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
    pdfsim_float3 mv = pdfsim_float3(T_F(62), T_F(63), T_F(64));
    pdfsim_int2 q = pdfsim_int2(0, 0);
    acc_u += pdfsim_reprojected_pixel(px, mv, p, q) ? 1u : 0u;
    acc_u += pdfsim_uint(q.x + q.y);
    PdfsimSurfaceInfo si = pdfsim_bridge_surface_info(s);
    acc_u += pdfsim_temporal_surface_match(si, mv, si, p) ? 2u : 0u;
    pdfsim_int2 off = pdfsim_temporal_search_offset(T_U(30), T_U(31));
    acc_u += pdfsim_uint(off.x * 5 + off.y);
    PdfsimTemporalInput ti;
    ti.history_valid = T_U(28) != 0u;
    ti.estimator_dir = pdfsim_float3(T_F(58), T_F(59), T_F(60));
    ti.estimator_weight = T_F(61);
    PdfsimReservoir cur = pdfsim_reservoir_empty();
    cur.M = 1.0f;
    PdfsimTemporalHistory th = pdfsim_temporal_reproject(s, px, p);
    acc_u += th.surfaces_loaded + (th.found ? 4u : 0u) + pdfsim_uint(th.pixel.x);
    th.reservoir.light_id = T_U(27);
    th.reservoir.W = T_F(56);
    th.reservoir.M = T_F(57);
    PdfsimTemporalResult tm = pdfsim_temporal_merge(cur, s, th, ti, px, p);
    acc_f += tm.reservoir.W + tm.lobe.count;
    PdfsimTemporalResult tr = pdfsim_temporal_resampling(cur, s, ti, px, p);
    acc_u += tr.reservoir.light_id + (tr.disoccluded ? 1u : 0u) + pdfsim_uint(tr.previous_pixel.y) + tr.shadow_rays;
    acc_f += tr.reservoir.W + tr.lobe.mean.x + tr.lobe.count;
}
