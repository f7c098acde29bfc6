// Uses of math.h: every function and constant.
{
    pdfsim_float x = T_F(0);
    pdfsim_float3 v = pdfsim_float3(T_F(1), T_F(2), T_F(3));
    acc_u += pdfsim_is_finite(x) ? 1u : 0u;
    acc_u += pdfsim_is_finite3(v) ? 2u : 0u;
    acc_f += pdfsim_finite_or(x, 1.0f) + pdfsim_clamp_finite(x, -1.0f, 1.0f) + pdfsim_sanitize_weight(x);
    pdfsim_float scale;
    acc_f += pdfsim_safe_normalize(v, pdfsim_float3(0.0f, 0.0f, 1.0f)).x + pdfsim_safe_length(v) + pdfsim_prescale(v, scale).y + scale;
    acc_f += pdfsim_safe_sqrt(x) + pdfsim_expm1(x) + pdfsim_log1p(x) + pdfsim_luminance(v);
    pdfsim_float3 t;
    pdfsim_float3 b;
    pdfsim_orthonormal_basis(pdfsim_safe_normalize(v, pdfsim_float3(0.0f, 0.0f, 1.0f)), t, b);
    acc_f += t.y + b.z + PDFSIM_PI + PDFSIM_TWO_PI + PDFSIM_INV_TWO_PI + PDFSIM_INV_FOUR_PI + (x > PDFSIM_FLT_MAX ? 1.0f : 0.0f);
}
