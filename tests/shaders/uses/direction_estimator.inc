// Uses of direction_estimator.h: every function and constant.
{
    PdfsimLobeState s = pdfsim_lobe_state_reset();
    s.count = T_F(31);
    s = pdfsim_lobe_state_sanitize(s);
    pdfsim_lobe_state_update(s, pdfsim_float3(T_F(32), T_F(33), T_F(34)), T_F(35), T_F(36));
    pdfsim_float f = pdfsim_moving_light_factor(pdfsim_float3(T_F(37), T_F(38), T_F(39)), s.mean, T_F(40));
    pdfsim_lobe_state_reduce(s, f);
    PdfsimVmf l = pdfsim_lobe_state_to_vmf(s);
    pdfsim_uint w = pdfsim_lobe_pack_weight(s.weight);
    PdfsimPackedLobeState p = pdfsim_lobe_state_pack(s);
    PdfsimLobeState q = pdfsim_lobe_state_unpack(p);
    acc_u += w + p.data.x + p.data.y;
    acc_f += pdfsim_lobe_unpack_weight(w) + l.sharpness + q.mean.x + q.weight + q.count;
    acc_f += PDFSIM_LOBE_MAX_COUNT + PDFSIM_LOBE_MIN_WEIGHT + PDFSIM_LOBE_MAX_WEIGHT;
}
