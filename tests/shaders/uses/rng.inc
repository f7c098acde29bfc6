// Uses of rng.h: every function and stream constant.
{
    PdfsimRng r = pdfsim_rng_init(pdfsim_uint2(T_U(10), T_U(11)), T_U(12), PDFSIM_RNG_STREAM_INITIAL);
    acc_u += pdfsim_hash_u32(T_U(13)) + pdfsim_rng_next_u32(r);
    acc_f += pdfsim_rng_next(r);
    acc_u += PDFSIM_RNG_STREAM_TEMPORAL + PDFSIM_RNG_STREAM_SPATIAL + PDFSIM_RNG_STREAM_SIMILARITY + PDFSIM_RNG_STREAM_REPROJECTION + PDFSIM_RNG_STREAM_USER;
}
