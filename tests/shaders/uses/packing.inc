// Uses of packing.h: every function.
{
    pdfsim_float x = T_F(4);
    pdfsim_float3 v = pdfsim_float3(T_F(5), T_F(6), T_F(7));
    pdfsim_uint bits = 2u + (T_U(5) % 15u);
    acc_u += pdfsim_f32_to_f16(x) + pdfsim_pack_half2(x, v.x) + pdfsim_pack_unorm(x, bits) + pdfsim_pack_oct(v, bits);
    acc_f += pdfsim_f16_to_f32(T_U(6)) + pdfsim_unpack_half2(T_U(7)).y + pdfsim_unpack_unorm(T_U(8), bits);
    acc_f += pdfsim_oct_encode(v).x;
    acc_f += pdfsim_oct_decode(pdfsim_float2(x, v.y)).z + pdfsim_unpack_oct(T_U(9), bits).x;
}
