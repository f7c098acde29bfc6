// Uses of vmf.h: every function and constant.
{
    PdfsimVmf a = pdfsim_vmf_make(pdfsim_float3(T_F(16), T_F(17), T_F(18)), T_F(19));
    PdfsimVmf b = pdfsim_vmf_from_mean_direction(pdfsim_float3(T_F(20), T_F(21), T_F(22)));
    PdfsimVmf u = pdfsim_vmf_uniform();
    acc_f += pdfsim_vmf_clamp_sharpness(T_F(23)) + pdfsim_vmf_a(a.sharpness) + pdfsim_vmf_a_trusted(a.sharpness) + pdfsim_vmf_log_normalization(a.sharpness);
    acc_f += pdfsim_vmf_normalization(b.sharpness) + pdfsim_one_minus_cos(a.axis, b.axis) + pdfsim_vmf_eval(a, b.axis);
    acc_f += pdfsim_vmf_sharpness_from_mean_length(T_F(24)) + pdfsim_vmf_mean_cosine(a.sharpness);
    acc_f += pdfsim_vmf_product_integral(a, b) + pdfsim_vmf_similarity(a, u) + pdfsim_vmf_pair(a, b).exponent;
    acc_f += pdfsim_vmf_similarity_large_sharpness(a, b) + pdfsim_vmf_smooth(a, T_F(25)).sharpness;
    acc_f += pdfsim_vmf_acceptance(T_F(26), T_F(27), T_U(16) != 0u, T_F(28));
    acc_f += pdfsim_vmf_sample(a, pdfsim_float2(T_F(29), T_F(30))).x;
    acc_f += PDFSIM_VMF_MAX_SHARPNESS + PDFSIM_VMF_SMALL_SHARPNESS;
}
