// Uses of initial_sampling.h: the initial stage (and through it every bridge function it calls).
{
    PdfsimParams p = pdfsim_params_default();
    p.frame_index = T_U(21);
    PdfsimBridgeSurface s = pdfsim_test_surface_default();
    pdfsim_uint2 px = pdfsim_uint2(T_U(22), T_U(23));
    pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
    PdfsimInitialResult ir = pdfsim_initial_sampling(s, px, p);
    acc_u += ir.reservoir.light_id + ir.shadow_rays;
    acc_f += ir.reservoir.W + ir.estimator_dir.x + ir.estimator_weight;
}
