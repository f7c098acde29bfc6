// Uses of heuristics.h: every function.
{
    PdfsimParams p = pdfsim_params_default();
    p.heuristic = T_U(17);
    PdfsimNeighborInfo a;
    a.surface.normal = pdfsim_float3(T_F(41), T_F(42), T_F(43));
    a.surface.linear_depth = T_F(44);
    a.surface.roughness = T_F(45);
    a.surface.albedo_luminance = T_F(46);
    a.lobe = pdfsim_lobe_state_reset();
    a.reservoir_m = T_F(47);
    a.connection_length = T_F(48);
    PdfsimNeighborInfo b = a;
    b.surface.linear_depth = T_F(49);
    b.lobe.count = T_F(50);
    PdfsimVmf la = pdfsim_lobe_state_to_vmf(a.lobe);
    PdfsimVmf lb = pdfsim_lobe_state_to_vmf(b.lobe);
    acc_f += pdfsim_accept_geometric(a.surface, b.surface, p.normal_threshold, p.depth_threshold);
    acc_f += pdfsim_accept_material(a.surface, b.surface, p.roughness_threshold, p.albedo_threshold);
    acc_f += pdfsim_accept_lin(a.surface, b.surface, b.connection_length, p);
    acc_f += pdfsim_lobe_similarity(la, lb, p) + pdfsim_accept_similarity(la, lb, p);
    acc_f += pdfsim_accept_hybrid(T_F(51), T_F(52), pdfsim_hybrid_factor(a.lobe.count, b.lobe.count, p.hybrid_count_scale));
    acc_f += pdfsim_acceptance(a, b, p);
    PdfsimVmf ca = pdfsim_comparison_lobe(a.lobe, p);
    acc_f += pdfsim_acceptance_with_lobes(a, b, ca, pdfsim_comparison_lobe(b.lobe, p), p) + pdfsim_comparison_similarity(ca, ca, p);
    acc_f += pdfsim_heuristic_uses_lobes(p) ? 1.0f : 0.0f;
    acc_f += pdfsim_dark_history_test_active(p) ? 1.0f : 0.0f;
    acc_f += pdfsim_lin_connection_gate(a.connection_length, p);
    PdfsimPackedLobeState pk;
    pk.data = T_U(18);
    PdfsimVmf cu = pdfsim_comparison_lobe_unpack(pk, p);
    acc_f += pdfsim_comparison_acceptance(ca, cu, p);
}
