// Uses of direction_estimator.h: every function and constant.
{
    PdfsimLobeState s = pdfsim_lobe_state_reset();
    s.count = T_F(31);
    s = pdfsim_lobe_state_sanitize(s);
    pdfsim_lobe_state_update(s, pdfsim_float3(T_F(32), T_F(33), T_F(34)), T_F(35), T_F(36));
    pdfsim_float f = pdfsim_moving_light_factor(pdfsim_float3(T_F(37), T_F(38), T_F(39)), s.mean, T_F(40));
    pdfsim_lobe_state_reduce(s, f);
    pdfsim_lobe_state_cap(s, T_F(45));
    PdfsimVmf l = pdfsim_lobe_state_to_vmf(s);
    pdfsim_uint w = pdfsim_lobe_pack_weight(s.weight);
    PdfsimPackedLobeState8 p8 = pdfsim_lobe_state_pack8(s);
    PdfsimLobeState q8 = pdfsim_lobe_state_unpack8(p8);
    PdfsimPackedLobeState p = pdfsim_lobe_state_pack(s, T_F(41));
    PdfsimLobeState q = pdfsim_lobe_state_unpack(p, T_F(42));
    acc_u += w + p.data + p8.data.x + p8.data.y + PDFSIM_LOBE_AXIS_BITS;
    acc_f += pdfsim_lobe_unpack_weight(w) + l.sharpness + q.mean.x + q.weight + q.count + q8.weight;
    acc_f += pdfsim_lobe_state_packed_count(p) + pdfsim_lobe_mean_length_from_sharpness(T_F(43));
    acc_f += pdfsim_lobe_packed_sharpness(p.data >> 20, pdfsim_lobe_code_step(T_F(44))) + PDFSIM_LOBE_SHARPNESS_KNEE;
    acc_f += PDFSIM_LOBE_MAX_COUNT + PDFSIM_LOBE_MIN_WEIGHT + PDFSIM_LOBE_MAX_WEIGHT;
}
