// Uses of reservoir.h: every function.
{
    PdfsimReservoir r = pdfsim_reservoir_empty();
    pdfsim_reservoir_stream(r, T_U(15), pdfsim_float2(T_F(8), T_F(9)), T_F(10), T_F(11), 1.0f, T_F(12));
    PdfsimReservoir s = r;
    acc_u += pdfsim_reservoir_combine(r, s, T_F(13), 1.0f, 1.0f, T_F(14)) ? 1u : 0u;
    pdfsim_reservoir_finalize(r, r.M);
    pdfsim_reservoir_cap_m(r, T_F(15));
    acc_u += pdfsim_reservoir_has_sample(r) ? 2u : 0u;
    r = pdfsim_reservoir_sanitize(r);
    PdfsimPackedReservoir p = pdfsim_reservoir_pack(r);
    PdfsimReservoir q = pdfsim_reservoir_unpack(p);
    acc_u += p.data.x + p.data.y + p.data.z + p.data.w + q.light_id + (PDFSIM_INVALID_LIGHT & 1u);
    acc_f += q.light_uv.x + q.target + q.weight_sum + q.W + q.M + PDFSIM_RESERVOIR_MAX_M;
}
