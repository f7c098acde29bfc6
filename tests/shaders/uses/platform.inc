// Uses of platform.h: every type and intrinsic macro (T_F/T_U read the input buffer).
{
    pdfsim_float x = T_F(0);
    pdfsim_float2 v2 = pdfsim_float2(x, T_F(1));
    pdfsim_float3 v3 = pdfsim_float3(v2.x, v2.y, T_F(2));
    pdfsim_float4 v4 = pdfsim_float4(v3.x, v3.y, v3.z, T_F(3));
    pdfsim_int i = pdfsim_int(T_U(0));
    pdfsim_int2 i2 = pdfsim_int2(i, i + 1);
    pdfsim_uint2 u2 = pdfsim_uint2(T_U(1), T_U(2));
    pdfsim_uint3 u3 = pdfsim_uint3(u2.x, u2.y, T_U(3));
    pdfsim_uint4 u4 = pdfsim_uint4(u3.x, u3.y, u3.z, T_U(4));
    pdfsim_bool b = x > 0.0f;
    acc_f += pdfsim_lerp(v2.x, v2.y, v4.w) + pdfsim_lerp(v3, v4.xyz, x).y;
    acc_f += pdfsim_saturate(x) + pdfsim_fract(v3.z) + pdfsim_rsqrt(v4.w) + pdfsim_atan2(v2.y, v2.x);
    acc_f += pdfsim_asfloat(u4.w) + pdfsim_float(i2.y) + (b ? 1.0f : 0.0f);
    acc_u += pdfsim_asuint(x) + u4.x + pdfsim_uint(i2.x);
}
