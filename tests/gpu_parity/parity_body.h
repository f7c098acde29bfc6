// tests/gpu_parity/parity_body.h - the one evaluation routine of the parity test, in the
// portable subset: parity_eval(function, row) calls one public pdfsim function on one row of the
// input table and stores its results. The GLSL and HLSL entries (parity.comp, parity.hlsl) run it
// once per (row, function) invocation; the C++ mirror (parity_mirror.cpp) runs the same text with
// pdfsim:: (GLM) over the same table.
//
// The includer defines, before including this file:
//   PARITY_IN(i)          input word i (binding 0)
//   PARITY_STORE_U(i, u)  output word i := u, compared bit for bit (integers, bools, packed data)
//   PARITY_STORE_X(i, f)  output word i := bits of float f, compared bit for bit (floats that are
//                         exact by construction: half -> float, bit-built weights, constants)
//   PARITY_STORE_F(i, f)  output word i := bits of float f, compared with a tolerance
// The GPU entries store the bits for all three; the C++ mirror also records which kind it was.
//
// Row words: f(k) = float bits in word k (k < 24), u(k) = word 24 + k. Each case below says which
// words it reads; the host's table (make_table in parity_mirror.cpp) mixes ordinary values and edge cases
// (0, -0, denormals, huge values, +-Inf, NaN, zero vectors) in every word.
#ifndef PARITY_BODY_H
#define PARITY_BODY_H

// The GPU builds compile the cases in PARITY_PARTS parts (PARITY_PART = 0 .. PARITY_PARTS - 1),
// one pipeline each: lavapipe's compile time grows much faster than linearly with the size of
// one shader (all cases in one pipeline: about 50 s and 1.1 GB; five parts: about 15 s in
// all). Without PARITY_PART (the C++ mirror) every case is compiled.
#ifndef PARITY_PART
#define PARITY_PART_ALL 1
#define PARITY_PART 0
#endif

PDFSIM_FUNC pdfsim_float parity_f(pdfsim_uint row, pdfsim_uint k)
{
    return pdfsim_asfloat(PARITY_IN(row * PARITY_ROW_WORDS + k));
}
PDFSIM_FUNC pdfsim_uint parity_u(pdfsim_uint row, pdfsim_uint k)
{
    return PARITY_IN(row * PARITY_ROW_WORDS + PARITY_ROW_FLOATS + k);
}
PDFSIM_FUNC pdfsim_float3 parity_f3(pdfsim_uint row, pdfsim_uint k)
{
    return pdfsim_float3(parity_f(row, k), parity_f(row, k + 1u), parity_f(row, k + 2u));
}
PDFSIM_FUNC pdfsim_float parity_nan()
{
    return pdfsim_asfloat(0x7fc00000u);
}
PDFSIM_FUNC pdfsim_float parity_inf()
{
    return pdfsim_asfloat(0x7f800000u);
}

// A lobe straight from the row (axis f(k..k+2), sharpness f(k+3)), not sanitized.
PDFSIM_FUNC PdfsimVmf parity_vmf(pdfsim_uint row, pdfsim_uint k)
{
    PdfsimVmf l;
    l.axis = parity_f3(row, k);
    l.sharpness = parity_f(row, k + 3u);
    return l;
}
// A reservoir straight from the row: light_id u(id_word), uv f(k, k+1), target f(k+2),
// weight_sum f(k+3), W f(k+4), M f(k+5).
PDFSIM_FUNC PdfsimReservoir parity_reservoir(pdfsim_uint row, pdfsim_uint id_word, pdfsim_uint k)
{
    PdfsimReservoir r;
    r.light_id = parity_u(row, id_word);
    r.light_uv = pdfsim_float2(parity_f(row, k), parity_f(row, k + 1u));
    r.target = parity_f(row, k + 2u);
    r.weight_sum = parity_f(row, k + 3u);
    r.W = parity_f(row, k + 4u);
    r.M = parity_f(row, k + 5u);
    return r;
}
// A lobe state straight from the row: mean f(k..k+2), weight f(k+3), count f(k+4).
PDFSIM_FUNC PdfsimLobeState parity_lobe(pdfsim_uint row, pdfsim_uint k)
{
    PdfsimLobeState s;
    s.mean = parity_f3(row, k);
    s.weight = parity_f(row, k + 3u);
    s.count = parity_f(row, k + 4u);
    return s;
}
// A surface straight from the row: normal f(k..k+2), depth f(k+3), roughness f(r), albedo f(r+1).
PDFSIM_FUNC PdfsimSurfaceInfo parity_surface(pdfsim_uint row, pdfsim_uint k, pdfsim_uint r)
{
    PdfsimSurfaceInfo s;
    s.normal = parity_f3(row, k);
    s.linear_depth = parity_f(row, k + 3u);
    s.roughness = parity_f(row, r);
    s.albedo_luminance = parity_f(row, r + 1u);
    return s;
}

// Parameter choices by index (3 bits), ordinary values first, then edge cases.
PDFSIM_FUNC pdfsim_float parity_pick_alpha(pdfsim_uint i)
{
    if (i == 0u) return 100.0f;
    if (i == 1u) return 10.0f;
    if (i == 2u) return 1000.0f;
    if (i == 3u) return 0.0f;
    if (i == 4u) return -1.0f;
    if (i == 5u) return 1.0e6f;
    if (i == 6u) return parity_nan();
    return parity_inf();
}
PDFSIM_FUNC pdfsim_float parity_pick_beta(pdfsim_uint i)
{
    if (i == 0u) return 30.0f;
    if (i == 1u) return 10.0f;
    if (i == 2u) return 1.0f;
    if (i == 3u) return 2.5f;
    if (i == 4u) return 0.0f;
    if (i == 5u) return 100.0f;
    if (i == 6u) return parity_nan();
    return parity_inf();
}
PDFSIM_FUNC pdfsim_float parity_pick_count_scale(pdfsim_uint i)
{
    if (i == 0u) return 20.0f;
    if (i == 1u) return 5.0f;
    if (i == 2u) return 1.0f;
    if (i == 3u) return 50.0f;
    if (i == 4u) return 0.0f;
    if (i == 5u) return -3.0f;
    if (i == 6u) return parity_nan();
    return parity_inf();
}
PDFSIM_FUNC pdfsim_float parity_pick_radius(pdfsim_uint i)
{
    if (i == 0u) return 30.0f;
    if (i == 1u) return 4.0f;
    if (i == 2u) return 8.5f;
    if (i == 3u) return 1.0f;
    if (i == 4u) return 0.25f;
    if (i == 5u) return 4096.0f;
    if (i == 6u) return parity_nan();
    return 1.0e9f;
}
PDFSIM_FUNC pdfsim_float parity_pick_cap(pdfsim_uint i)
{
    if (i == 0u) return 20.0f;
    if (i == 1u) return 5.0f;
    if (i == 2u) return 1.0f;
    if (i == 3u) return 30.75f;
    if (i == 4u) return 0.0f;
    if (i == 5u) return 100.0f;
    if (i == 6u) return parity_nan();
    return parity_inf();
}
PDFSIM_FUNC pdfsim_float parity_pick_lambda(pdfsim_uint i)
{
    if (i == 0u) return 1000.0f;
    if (i == 1u) return 0.0f;
    if (i == 2u) return 10.0f;
    if (i == 3u) return 1.0e5f;
    if (i == 4u) return -5.0f;
    if (i == 5u) return 1.0f;
    if (i == 6u) return parity_nan();
    return parity_inf();
}

// ---- output helpers ----------------------------------------------------------------------------
PDFSIM_FUNC void parity_out_v3(pdfsim_uint o, pdfsim_float3 v)
{
    PARITY_STORE_F(o, v.x);
    PARITY_STORE_F(o + 1u, v.y);
    PARITY_STORE_F(o + 2u, v.z);
}
PDFSIM_FUNC void parity_out_vmf(pdfsim_uint o, PdfsimVmf l)
{
    parity_out_v3(o, l.axis);
    PARITY_STORE_F(o + 3u, l.sharpness);
}
PDFSIM_FUNC void parity_out_reservoir(pdfsim_uint o, PdfsimReservoir r)
{
    PARITY_STORE_U(o, r.light_id);
    PARITY_STORE_F(o + 1u, r.light_uv.x);
    PARITY_STORE_F(o + 2u, r.light_uv.y);
    PARITY_STORE_F(o + 3u, r.target);
    PARITY_STORE_F(o + 4u, r.weight_sum);
    PARITY_STORE_F(o + 5u, r.W);
    PARITY_STORE_F(o + 6u, r.M);
}
PDFSIM_FUNC void parity_out_lobe(pdfsim_uint o, PdfsimLobeState s)
{
    parity_out_v3(o, s.mean);
    PARITY_STORE_F(o + 3u, s.weight);
    PARITY_STORE_F(o + 4u, s.count);
}
PDFSIM_FUNC pdfsim_uint parity_bool(pdfsim_bool b)
{
    return b ? 1u : 0u;
}

// Parameters of the stage cases from the row's uint words (discrete choices incl. edge values).
PDFSIM_FUNC PdfsimParams parity_stage_params(pdfsim_uint row)
{
    PdfsimParams p = pdfsim_params_default();
    pdfsim_uint a = parity_u(row, 2u);
    pdfsim_uint b = parity_u(row, 3u);
    p.frame_index = parity_u(row, 1u);
    p.heuristic = a % 7u;  // 6: an unknown heuristic (accepts)
    p.normalization = (a >> 3u) % 3u;
    p.acceptance = (a >> 5u) & 1u;
    p.hybrid_count = (a >> 6u) & 1u;
    p.large_sharpness_approx = (a >> 7u) & 1u;
    // Off for half the rows; else ON, DARK_HISTORY or DARK_HISTORY_ALL (from the frame index's bits).
    p.visibility_reuse = ((a >> 8u) & 1u) == 0u ? PDFSIM_VISIBILITY_REUSE_OFF : 1u + (p.frame_index >> 7u) % 3u;
    p.estimator_sample = (a >> 9u) & 1u;
    p.initial_candidates = (a >> 10u) % 70u;  // 0 and > 64 test the clamp
    p.spatial_samples = (a >> 17u) % 18u;     // 16, 17 test the clamp
    p.vmf_alpha = parity_pick_alpha(b & 7u);
    p.vmf_beta = parity_pick_beta((b >> 3u) & 7u);
    p.hybrid_count_scale = parity_pick_count_scale((b >> 6u) & 7u);
    p.spatial_radius = parity_pick_radius((b >> 9u) & 7u);
    p.estimator_cap = parity_pick_cap((b >> 12u) & 7u);
    p.history_cap = parity_pick_cap((b >> 15u) & 7u);
    p.moving_light_lambda = parity_pick_lambda((b >> 18u) & 7u);
    p.viewport_width = ((b >> 21u) & 1u) != 0u ? 12u : 16u;
    p.bias_correction = (b >> 22u) & 1u;
    p.viewport_height = 16u;
    p.temporal_search_radius = (b >> 23u) & 3u;  // 3 tests the clamp
    pdfsim_uint dt = (b >> 25u) & 3u;
    p.temporal_depth_threshold = dt == 0u ? 0.1f : (dt == 1u ? 0.02f : (dt == 2u ? 0.0f : 0.5f));
    pdfsim_uint vc = (b >> 27u) & 3u;  // 1: off (the talk's behaviour); 0, 0.5, 0.25: the visibility-change reduction
    p.visibility_change_factor = vc == 0u ? 1.0f : (vc == 1u ? 0.0f : (vc == 2u ? 0.5f : 0.25f));
    pdfsim_uint hr = (b >> 29u) & 3u;  // the history rise: 2 (default), 0 (off), 1, 1.5
    p.history_rise_ratio = hr == 0u ? 2.0f : (hr == 1u ? 0.0f : (hr == 2u ? 1.0f : 1.5f));
    return p;
}
PDFSIM_FUNC pdfsim_uint2 parity_stage_pixel(pdfsim_uint row)
{
    pdfsim_uint w = parity_u(row, 0u);
    return pdfsim_uint2(w & 15u, (w >> 4u) & 15u);
}
// A reservoir as a stage input: light id from u(4) (0, 1, 2 = unknown to the bridge, invalid),
// the rest from f(8..13).
PDFSIM_FUNC PdfsimReservoir parity_stage_reservoir(pdfsim_uint row)
{
    PdfsimReservoir r = parity_reservoir(row, 4u, 8u);
    pdfsim_uint sel = r.light_id % 4u;
    r.light_id = sel == 3u ? PDFSIM_INVALID_LIGHT : sel;
    return r;
}

PDFSIM_FUNC void parity_eval(pdfsim_uint fn, pdfsim_uint row, pdfsim_uint rows)
{
    pdfsim_uint o = (fn * rows + row) * PARITY_OUT_WORDS;
    switch (fn)
    {
#if defined(PARITY_PART_ALL) || PARITY_PART == 0
    // ---- platform.h intrinsics (f0, f1, f2, f4..6) ----
    case 0u: PARITY_STORE_F(o, pdfsim_lerp(parity_f(row, 0u), parity_f(row, 1u), parity_f(row, 2u))); break;
    case 1u: parity_out_v3(o, pdfsim_lerp(parity_f3(row, 0u), parity_f3(row, 4u), parity_f(row, 3u))); break;
    case 2u: PARITY_STORE_F(o, pdfsim_saturate(parity_f(row, 0u))); break;
    case 3u: PARITY_STORE_F(o, pdfsim_fract(parity_f(row, 0u))); break;
    case 4u: PARITY_STORE_F(o, pdfsim_rsqrt(parity_f(row, 0u))); break;
    case 5u: PARITY_STORE_F(o, pdfsim_atan2(parity_f(row, 0u), parity_f(row, 1u))); break;
    case 6u: PARITY_STORE_U(o, pdfsim_asuint(pdfsim_asfloat(parity_u(row, 0u)))); break;
    // ---- math.h ----
    case 7u: PARITY_STORE_U(o, parity_bool(pdfsim_is_finite(parity_f(row, 0u)))); break;
    case 8u: PARITY_STORE_F(o, pdfsim_finite_or(parity_f(row, 0u), parity_f(row, 1u))); break;
    case 9u: PARITY_STORE_U(o, parity_bool(pdfsim_is_finite3(parity_f3(row, 0u)))); break;
    case 10u: PARITY_STORE_F(o, pdfsim_clamp_finite(parity_f(row, 0u), -1.5f, 2.5f)); break;
    case 11u: PARITY_STORE_F(o, pdfsim_sanitize_weight(parity_f(row, 0u))); break;
    case 12u: parity_out_v3(o, pdfsim_safe_normalize(parity_f3(row, 0u), pdfsim_float3(0.0f, 0.0f, 1.0f))); break;
    case 13u: PARITY_STORE_F(o, pdfsim_safe_length(parity_f3(row, 0u))); break;
    case 14u: PARITY_STORE_F(o, pdfsim_safe_sqrt(parity_f(row, 0u))); break;
    case 15u: PARITY_STORE_F(o, pdfsim_expm1(parity_f(row, 0u))); break;
    case 16u: PARITY_STORE_F(o, pdfsim_log1p(parity_f(row, 0u))); break;
    case 17u: PARITY_STORE_F(o, pdfsim_luminance(parity_f3(row, 0u))); break;
    case 18u:
    {
        pdfsim_float3 t;
        pdfsim_float3 b;
        pdfsim_orthonormal_basis(pdfsim_safe_normalize(parity_f3(row, 0u), pdfsim_float3(0.0f, 0.0f, 1.0f)), t, b);
        parity_out_v3(o, t);
        parity_out_v3(o + 3u, b);
        break;
    }
    // ---- packing.h ----
    case 19u: PARITY_STORE_U(o, pdfsim_f32_to_f16(parity_f(row, 0u))); break;
    case 20u: PARITY_STORE_X(o, pdfsim_f16_to_f32(parity_u(row, 0u) & 0xffffu)); break;
    case 21u: PARITY_STORE_U(o, pdfsim_pack_half2(parity_f(row, 0u), parity_f(row, 1u))); break;
    case 22u:
    {
        pdfsim_float2 h = pdfsim_unpack_half2(parity_u(row, 0u));
        PARITY_STORE_X(o, h.x);
        PARITY_STORE_X(o + 1u, h.y);
        break;
    }
    case 23u: PARITY_STORE_U(o, pdfsim_pack_unorm(parity_f(row, 0u), 1u + parity_u(row, 1u) % 24u)); break;
    case 24u:
    {
        pdfsim_uint bits = 1u + parity_u(row, 1u) % 24u;
        PARITY_STORE_F(o, pdfsim_unpack_unorm(parity_u(row, 0u) & ((1u << bits) - 1u), bits));
        break;
    }
    case 25u: PARITY_STORE_U(o, pdfsim_pack_unorm(parity_f(row, 0u), 24u)); break;
    case 26u:
    {
        pdfsim_float2 e = pdfsim_oct_encode(parity_f3(row, 0u));
        PARITY_STORE_F(o, e.x);
        PARITY_STORE_F(o + 1u, e.y);
        break;
    }
    case 27u: parity_out_v3(o, pdfsim_oct_decode(pdfsim_float2(parity_f(row, 0u), parity_f(row, 1u)))); break;
    case 28u: PARITY_STORE_U(o, pdfsim_pack_oct(parity_f3(row, 0u), 2u + parity_u(row, 1u) % 15u)); break;
    case 29u: PARITY_STORE_U(o, pdfsim_pack_oct(parity_f3(row, 0u), 16u)); break;
    case 30u: parity_out_v3(o, pdfsim_unpack_oct(parity_u(row, 0u), 2u + parity_u(row, 1u) % 15u)); break;
    // ---- rng.h (u0..u3) ----
    case 31u: PARITY_STORE_U(o, pdfsim_hash_u32(parity_u(row, 0u))); break;
    case 32u:
    {
        PdfsimRng r = pdfsim_rng_init(pdfsim_uint2(parity_u(row, 0u), parity_u(row, 1u)), parity_u(row, 2u), parity_u(row, 3u));
        PARITY_STORE_U(o, r.state);
        for (pdfsim_uint i = 0u; i < 4u; ++i) PARITY_STORE_U(o + 1u + i, pdfsim_rng_next_u32(r));
        PARITY_STORE_U(o + 5u, r.state);
        break;
    }
    case 33u:
    {
        PdfsimRng r;
        r.state = parity_u(row, 0u);
        for (pdfsim_uint i = 0u; i < 8u; ++i) PARITY_STORE_X(o + i, pdfsim_rng_next(r));
        PARITY_STORE_U(o + 8u, r.state);
        break;
    }
    // ---- params.h: every field of the defaults ----
    case 34u:
    {
        PdfsimParams p = pdfsim_params_default();
        PARITY_STORE_U(o + 0u, p.heuristic);
        PARITY_STORE_U(o + 1u, p.normalization);
        PARITY_STORE_U(o + 2u, p.acceptance);
        PARITY_STORE_U(o + 3u, p.hybrid_count);
        PARITY_STORE_X(o + 4u, p.normal_threshold);
        PARITY_STORE_X(o + 5u, p.depth_threshold);
        PARITY_STORE_X(o + 6u, p.roughness_threshold);
        PARITY_STORE_X(o + 7u, p.albedo_threshold);
        PARITY_STORE_X(o + 8u, p.lin_min_roughness);
        PARITY_STORE_X(o + 9u, p.lin_min_distance);
        PARITY_STORE_X(o + 10u, p.vmf_alpha);
        PARITY_STORE_X(o + 11u, p.vmf_beta);
        PARITY_STORE_X(o + 12u, p.hard_threshold);
        PARITY_STORE_U(o + 13u, p.large_sharpness_approx);
        PARITY_STORE_X(o + 14u, p.hybrid_count_scale);
        PARITY_STORE_X(o + 15u, p.estimator_cap);
        PARITY_STORE_X(o + 16u, p.moving_light_lambda);
        PARITY_STORE_X(o + 17u, p.history_cap);
        PARITY_STORE_U(o + 18u, p.initial_candidates);
        PARITY_STORE_U(o + 19u, p.spatial_samples);
        PARITY_STORE_X(o + 20u, p.spatial_radius);
        PARITY_STORE_U(o + 21u, p.visibility_reuse);
        PARITY_STORE_U(o + 22u, p.estimator_sample);
        PARITY_STORE_U(o + 23u, p.frame_index);
        PARITY_STORE_U(o + 24u, p.viewport_width);
        PARITY_STORE_U(o + 25u, p.viewport_height);
        PARITY_STORE_U(o + 26u, p.bias_correction);
        PARITY_STORE_U(o + 27u, p.temporal_search_radius);
        PARITY_STORE_X(o + 28u, p.temporal_normal_threshold);
        PARITY_STORE_X(o + 29u, p.temporal_depth_threshold);
        PARITY_STORE_X(o + 30u, p.visibility_change_factor);
        PARITY_STORE_X(o + 31u, p.history_rise_ratio);
        break;
    }
    // ---- reservoir.h (reservoir r: id u4, f8..13; second reservoir: id u5, f14..19) ----
    case 35u: parity_out_reservoir(o, pdfsim_reservoir_empty()); break;
    case 36u: PARITY_STORE_U(o, parity_bool(pdfsim_reservoir_has_sample(parity_reservoir(row, 4u, 8u)))); break;
    case 37u:
    {
        PdfsimReservoir r = parity_reservoir(row, 4u, 8u);
        pdfsim_bool take = pdfsim_reservoir_stream(r, parity_u(row, 5u), pdfsim_float2(parity_f(row, 0u), parity_f(row, 1u)),
                                                   parity_f(row, 2u), parity_f(row, 3u), parity_f(row, 4u), parity_f(row, 5u));
        parity_out_reservoir(o, r);
        PARITY_STORE_U(o + 7u, parity_bool(take));
        break;
    }
    case 38u:
    {
        PdfsimReservoir r = parity_reservoir(row, 4u, 8u);
        PdfsimReservoir s = parity_reservoir(row, 5u, 14u);
        pdfsim_bool take = pdfsim_reservoir_combine(r, s, parity_f(row, 2u), parity_f(row, 3u), parity_f(row, 4u), parity_f(row, 5u));
        parity_out_reservoir(o, r);
        PARITY_STORE_U(o + 7u, parity_bool(take));
        break;
    }
    case 39u:
    {
        PdfsimReservoir r = parity_reservoir(row, 4u, 8u);
        pdfsim_reservoir_finalize(r, parity_f(row, 0u));
        parity_out_reservoir(o, r);
        break;
    }
    case 40u:
    {
        PdfsimReservoir r = parity_reservoir(row, 4u, 8u);
        pdfsim_reservoir_cap_m(r, parity_f(row, 0u));
        parity_out_reservoir(o, r);
        break;
    }
#endif
#if defined(PARITY_PART_ALL) || PARITY_PART == 1
    case 41u:
    {
        PdfsimPackedReservoir p = pdfsim_reservoir_pack(parity_reservoir(row, 4u, 8u));
        PARITY_STORE_U(o, p.data.x);
        PARITY_STORE_U(o + 1u, p.data.y);
        PARITY_STORE_U(o + 2u, p.data.z);
        PARITY_STORE_U(o + 3u, p.data.w);
        break;
    }
    case 42u:
    {
        PdfsimPackedReservoir p;
        p.data = pdfsim_uint4(parity_u(row, 0u), parity_u(row, 1u), parity_u(row, 2u), parity_u(row, 3u));
        parity_out_reservoir(o, pdfsim_reservoir_unpack(p));
        break;
    }
    case 43u:
    {
        // A whole RIS pass: 6 candidates (weights f0..5, targets f6..11, uv f12..23), uniform
        // numbers from the row's random stream, finalize with M. (The composite cases do not
        // pack their computed results: a value one ulp apart may round to the next code, which
        // is no disagreement. Packing is compared bit for bit on the row inputs, cases 41, 69.)
        PdfsimReservoir r = pdfsim_reservoir_empty();
        PdfsimRng rng;
        rng.state = parity_u(row, 0u);
        pdfsim_uint taken = 0u;
        for (pdfsim_uint i = 0u; i < 6u; ++i)
        {
            pdfsim_float2 uv = pdfsim_float2(parity_f(row, 12u + 2u * i), parity_f(row, 13u + 2u * i));
            if (pdfsim_reservoir_stream(r, i, uv, parity_f(row, 6u + i), parity_f(row, i), 1.0f, pdfsim_rng_next(rng)))
                taken |= 1u << i;
        }
        pdfsim_reservoir_finalize(r, r.M);
        parity_out_reservoir(o, r);
        PARITY_STORE_U(o + 7u, taken);
        break;
    }
    // ---- vmf.h (lobe a: axis f0..2, sharpness f3; lobe b: axis f4..6, sharpness f7) ----
    case 44u: PARITY_STORE_F(o, pdfsim_vmf_clamp_sharpness(parity_f(row, 3u))); break;
    case 45u: parity_out_vmf(o, pdfsim_vmf_make(parity_f3(row, 0u), parity_f(row, 3u))); break;
    case 46u: parity_out_vmf(o, pdfsim_vmf_uniform()); break;
    case 47u: PARITY_STORE_F(o, pdfsim_vmf_a(parity_f(row, 3u))); break;
    case 48u: PARITY_STORE_F(o, pdfsim_vmf_log_normalization(parity_f(row, 3u))); break;
    case 49u: PARITY_STORE_F(o, pdfsim_vmf_normalization(parity_f(row, 3u))); break;
    case 50u: PARITY_STORE_F(o, pdfsim_one_minus_cos(parity_f3(row, 0u), parity_f3(row, 4u))); break;
    case 51u: PARITY_STORE_F(o, pdfsim_vmf_eval(parity_vmf(row, 0u), parity_f3(row, 4u))); break;
    case 52u: PARITY_STORE_F(o, pdfsim_vmf_sharpness_from_mean_length(parity_f(row, 0u))); break;
    case 53u: parity_out_vmf(o, pdfsim_vmf_from_mean_direction(parity_f3(row, 0u))); break;
    case 54u: PARITY_STORE_F(o, pdfsim_vmf_mean_cosine(parity_f(row, 3u))); break;
    case 55u: PARITY_STORE_F(o, pdfsim_vmf_product_integral(parity_vmf(row, 0u), parity_vmf(row, 4u))); break;
    case 56u: PARITY_STORE_F(o, pdfsim_vmf_similarity(parity_vmf(row, 0u), parity_vmf(row, 4u))); break;
    case 57u: PARITY_STORE_F(o, pdfsim_vmf_similarity_large_sharpness(parity_vmf(row, 0u), parity_vmf(row, 4u))); break;
    case 58u: parity_out_vmf(o, pdfsim_vmf_smooth(parity_vmf(row, 0u), parity_f(row, 7u))); break;
    case 59u:
        PARITY_STORE_F(o, pdfsim_vmf_acceptance(parity_f(row, 0u), parity_f(row, 1u), (parity_u(row, 0u) & 1u) != 0u, parity_f(row, 2u)));
        break;
    case 60u: parity_out_v3(o, pdfsim_vmf_sample(parity_vmf(row, 0u), pdfsim_float2(parity_f(row, 8u), parity_f(row, 9u)))); break;
    // ---- direction_estimator.h (state: mean f16..18, weight f19, count f20) ----
    case 61u: parity_out_lobe(o, pdfsim_lobe_state_reset()); break;
    case 62u: parity_out_lobe(o, pdfsim_lobe_state_sanitize(parity_lobe(row, 16u))); break;
    case 63u:
    {
        PdfsimLobeState s = parity_lobe(row, 16u);
        pdfsim_lobe_state_update(s, parity_f3(row, 0u), parity_f(row, 3u), parity_f(row, 7u));
        parity_out_lobe(o, s);
        break;
    }
    case 64u: PARITY_STORE_F(o, pdfsim_moving_light_factor(parity_f3(row, 0u), parity_f3(row, 4u), parity_f(row, 7u))); break;
    case 65u:
    {
        PdfsimLobeState s = parity_lobe(row, 16u);
        pdfsim_lobe_state_reduce(s, parity_f(row, 3u));
        parity_out_lobe(o, s);
        PdfsimLobeState c = parity_lobe(row, 16u);
        pdfsim_lobe_state_cap(c, parity_f(row, 7u));  // cap f7
        parity_out_lobe(o + 5u, c);
        break;
    }
    case 66u: parity_out_vmf(o, pdfsim_lobe_state_to_vmf(parity_lobe(row, 16u))); break;
    case 67u: PARITY_STORE_U(o, pdfsim_lobe_pack_weight(parity_f(row, 3u))); break;
    case 68u: PARITY_STORE_X(o, pdfsim_lobe_unpack_weight(parity_u(row, 0u))); break;
    case 69u:
    {
        // 8-byte layout in o, o + 1; 4-byte layout (alpha from u0) in o + 2, its count in o + 3.
        PdfsimPackedLobeState8 p = pdfsim_lobe_state_pack8(parity_lobe(row, 16u));
        PARITY_STORE_U(o, p.data.x);
        PARITY_STORE_U(o + 1u, p.data.y);
        PdfsimPackedLobeState p4 = pdfsim_lobe_state_pack(parity_lobe(row, 16u), parity_pick_alpha(parity_u(row, 0u) & 7u));
        PARITY_STORE_U(o + 2u, p4.data);
        PARITY_STORE_F(o + 3u, pdfsim_lobe_state_packed_count(p4));
        break;
    }
    case 70u:
    {
        // 8-byte layout from (u0, u1) in o..o+4; 4-byte layout from u0 (alpha from u1) in o+5..o+9;
        // the 4-byte helpers in o+10..o+12.
        PdfsimPackedLobeState8 p;
        p.data = pdfsim_uint2(parity_u(row, 0u), parity_u(row, 1u));
        parity_out_lobe(o, pdfsim_lobe_state_unpack8(p));
        PdfsimPackedLobeState p4;
        p4.data = parity_u(row, 0u);
        pdfsim_float alpha = parity_pick_alpha(parity_u(row, 1u) & 7u);
        parity_out_lobe(o + 5u, pdfsim_lobe_state_unpack(p4, alpha));
        PARITY_STORE_F(o + 10u, pdfsim_lobe_mean_length_from_sharpness(parity_f(row, 3u)));
        PARITY_STORE_F(o + 11u, pdfsim_lobe_code_step(alpha));
        PARITY_STORE_F(o + 12u, pdfsim_lobe_packed_sharpness((p4.data >> 20u) & 127u, pdfsim_lobe_code_step(alpha)));
        break;
    }
    case 71u:
    {
        // Four frames of the estimator (directions f0..2, f4..6, f8..10, f12..14 with weights f3,
        // f7, f11, f15, cap f21), then its lobe.
        PdfsimLobeState s = pdfsim_lobe_state_reset();
        for (pdfsim_uint i = 0u; i < 4u; ++i) pdfsim_lobe_state_update(s, parity_f3(row, 4u * i), parity_f(row, 4u * i + 3u), parity_f(row, 21u));
        parity_out_lobe(o, s);
        parity_out_vmf(o + 5u, pdfsim_lobe_state_to_vmf(s));
        break;
    }
    // ---- heuristics.h (surface a: normal f0..2, depth f3, roughness f8, albedo f9;
    //                    surface b: normal f4..6, depth f7, roughness f10, albedo f11) ----
    case 72u:
        PARITY_STORE_F(o, pdfsim_accept_geometric(parity_surface(row, 0u, 8u), parity_surface(row, 4u, 10u), parity_f(row, 12u), parity_f(row, 13u)));
        break;
    case 73u:
        PARITY_STORE_F(o, pdfsim_accept_material(parity_surface(row, 0u, 8u), parity_surface(row, 4u, 10u), parity_f(row, 14u), parity_f(row, 15u)));
        break;
    case 74u:
    {
        PdfsimParams p = pdfsim_params_default();
        p.normal_threshold = parity_f(row, 12u);
        p.depth_threshold = parity_f(row, 13u);
        PARITY_STORE_F(o, pdfsim_accept_lin(parity_surface(row, 0u, 8u), parity_surface(row, 4u, 10u), parity_f(row, 16u), p));
        break;
    }
    case 75u:
    case 76u:
    case 94u:
    {
        PdfsimParams p = pdfsim_params_default();
        p.vmf_alpha = parity_f(row, 16u);
        p.vmf_beta = parity_f(row, 17u);
        p.hard_threshold = parity_f(row, 18u);
        p.large_sharpness_approx = parity_u(row, 0u) & 1u;
        p.acceptance = (parity_u(row, 0u) >> 1u) & 1u;
        if (fn == 75u) PARITY_STORE_F(o, pdfsim_lobe_similarity(parity_vmf(row, 0u), parity_vmf(row, 4u), p));
        else if (fn == 94u) PARITY_STORE_F(o, pdfsim_comparison_similarity(parity_vmf(row, 0u), parity_vmf(row, 4u), p));
        else PARITY_STORE_F(o, pdfsim_accept_similarity(parity_vmf(row, 0u), parity_vmf(row, 4u), p));
        break;
    }
    case 77u: PARITY_STORE_F(o, pdfsim_hybrid_factor(parity_f(row, 0u), parity_f(row, 1u), parity_f(row, 2u))); break;
    case 78u: PARITY_STORE_F(o, pdfsim_accept_hybrid(parity_f(row, 0u), parity_f(row, 1u), parity_f(row, 2u))); break;
    case 79u:
    case 93u:
    case 95u:
    case 96u:
    {
        PdfsimParams p = pdfsim_params_default();
        pdfsim_uint a = parity_u(row, 0u);
        pdfsim_uint b = parity_u(row, 1u);
        p.heuristic = a % 7u;
        p.hybrid_count = (a >> 4u) & 1u;
        p.acceptance = (a >> 5u) & 1u;
        p.large_sharpness_approx = (a >> 6u) & 1u;
        p.hybrid_count_scale = parity_pick_count_scale(b & 7u);
        p.vmf_alpha = parity_pick_alpha((b >> 3u) & 7u);
        p.vmf_beta = parity_pick_beta((b >> 6u) & 7u);
        PdfsimNeighborInfo na;
        na.surface = parity_surface(row, 0u, 8u);
        na.lobe = parity_lobe(row, 16u);
        na.reservoir_m = parity_f(row, 21u);
        na.connection_length = 0.0f;
        PdfsimNeighborInfo nb;
        nb.surface = parity_surface(row, 4u, 10u);
        nb.lobe = parity_lobe(row, 12u);
        nb.lobe.count = parity_f(row, 22u);
        nb.reservoir_m = parity_f(row, 23u);
        nb.connection_length = parity_f(row, 2u);
        if (fn == 79u) PARITY_STORE_F(o, pdfsim_acceptance(na, nb, p));
        else if (fn == 93u)
        {
            parity_out_vmf(o, pdfsim_comparison_lobe(nb.lobe, p));
            PdfsimPackedLobeState pk;
            pk.data = parity_u(row, 2u);
            parity_out_vmf(o + 4u, pdfsim_comparison_lobe_unpack(pk, p));
        }
        else if (fn == 96u)
        {
            PARITY_STORE_F(o, pdfsim_heuristic_uses_lobes(p) ? 1.0f : 0.0f);
            PARITY_STORE_F(o + 1u, pdfsim_dark_history_test_active(p) ? 1.0f : 0.0f);
        }
        else
        {
            PdfsimVmf ca = pdfsim_comparison_lobe(na.lobe, p);
            PdfsimVmf cb = pdfsim_comparison_lobe(nb.lobe, p);
            PARITY_STORE_F(o, pdfsim_acceptance_with_lobes(na, nb, ca, cb, p));
            PARITY_STORE_F(o + 1u, pdfsim_comparison_acceptance(ca, cb, p));
        }
        break;
    }
    // ---- spatial_resampling.h helpers ----
    case 80u:
    {
        pdfsim_int2 off = pdfsim_spatial_offset(parity_u(row, 0u) % 20u, parity_u(row, 1u) % 20u, parity_f(row, 0u), parity_f(row, 1u));
        PARITY_STORE_U(o, pdfsim_uint(off.x));
        PARITY_STORE_U(o + 1u, pdfsim_uint(off.y));
        break;
    }
    case 81u:
    {
        pdfsim_int2 off = pdfsim_spatial_offset(parity_u(row, 0u) % 20u, parity_u(row, 1u) % 20u,
                                                parity_pick_radius(parity_u(row, 2u) & 7u), parity_f(row, 9u));
        PARITY_STORE_U(o, pdfsim_uint(off.x));
        PARITY_STORE_U(o + 1u, pdfsim_uint(off.y));
        break;
    }
    case 82u: PARITY_STORE_F(o, pdfsim_effective_confidence(parity_f(row, 0u), parity_f(row, 1u), parity_u(row, 0u) % 4u)); break;
#endif
#if defined(PARITY_PART_ALL) || PARITY_PART == 2
    // ---- the stages through the analytic bridge (pixel u0, params u1..u3, reservoir u4/f8..13) ----
    case 83u:
    {
        pdfsim_uint2 px = parity_stage_pixel(row);
        PdfsimBridgeSurface s;
        pdfsim_bool ok = pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
        PARITY_STORE_U(o, parity_bool(ok));
        if (!ok) break;
        PdfsimInitialResult ir = pdfsim_initial_sampling(s, px, parity_stage_params(row));
        parity_out_reservoir(o + 1u, ir.reservoir);
        parity_out_v3(o + 8u, ir.estimator_dir);
        PARITY_STORE_F(o + 11u, ir.estimator_weight);
        PARITY_STORE_U(o + 12u, ir.shadow_rays);
        break;
    }
    case 84u:
    {
        // The whole temporal stage: reprojection through the bridge's motion vectors, the search,
        // the history load and the merge (history allowed unless u4 bit 8 is set); estimator
        // sample f0..2, f3.
        pdfsim_uint2 px = parity_stage_pixel(row);
        PdfsimBridgeSurface s;
        pdfsim_bool ok = pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
        PARITY_STORE_U(o, parity_bool(ok));
        if (!ok) break;
        PdfsimTemporalInput ti;
        ti.history_valid = ((parity_u(row, 4u) >> 8u) & 1u) == 0u;
        ti.estimator_dir = parity_f3(row, 0u);
        ti.estimator_weight = parity_f(row, 3u);
        PdfsimTemporalResult tr = pdfsim_temporal_resampling(parity_stage_reservoir(row), s, ti, px, parity_stage_params(row));
        parity_out_reservoir(o + 1u, tr.reservoir);
        parity_out_lobe(o + 8u, tr.lobe);
        PARITY_STORE_U(o + 13u, parity_bool(tr.disoccluded));
        PARITY_STORE_U(o + 14u, tr.shadow_rays);
        PARITY_STORE_U(o + 15u, pdfsim_uint(tr.previous_pixel.x));
        PARITY_STORE_U(o + 16u, pdfsim_uint(tr.previous_pixel.y));
        break;
    }
#endif
#if defined(PARITY_PART_ALL) || PARITY_PART == 3
    case 85u:
    {
        pdfsim_uint2 px = parity_stage_pixel(row);
        PdfsimBridgeSurface s;
        pdfsim_bool ok = pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
        PARITY_STORE_U(o, parity_bool(ok));
        if (!ok) break;
        PdfsimSpatialResult sr = pdfsim_spatial_resampling(parity_stage_reservoir(row), s, parity_lobe(row, 16u), px, parity_stage_params(row));
        parity_out_reservoir(o + 1u, sr.reservoir);
        PARITY_STORE_U(o + 8u, sr.neighbors_used);
        PARITY_STORE_F(o + 9u, sr.acceptance_sum);
        PARITY_STORE_U(o + 10u, sr.shadow_rays);
        // The bias-correction and Lin-gate helpers the stage uses, on the same row.
        PdfsimParams sp = parity_stage_params(row);
        PARITY_STORE_U(o + 11u, parity_bool(pdfsim_bias_correction_active(sp)));
        PARITY_STORE_F(o + 12u, pdfsim_spatial_lin_gate(s, sr.reservoir.light_id, sr.reservoir.light_uv, sp));
        PARITY_STORE_F(o + 13u, pdfsim_lin_connection_gate(parity_f(row, 5u), sp));
        break;
    }
    case 97u:
    {
        // The merge alone with a history an engine would hand it: the previous surface and the
        // scene buffer's reservoir and lobe at the pixel itself (found unless u4 bit 8 is set;
        // history lobe from the row when u4 bit 9 is set); estimator sample f0..2, f3.
        pdfsim_uint2 px = parity_stage_pixel(row);
        PdfsimBridgeSurface s;
        pdfsim_bool ok = pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
        PARITY_STORE_U(o, parity_bool(ok));
        if (!ok) break;
        PdfsimTemporalHistory th;
        th.pixel = pdfsim_int2(px);
        th.surfaces_loaded = 1u;
        th.surface = s;
        th.found = pdfsim_bridge_load_surface(pdfsim_int2(px), true, th.surface);
        if (!th.found) th.surface = s;
        th.reservoir = pdfsim_reservoir_empty();
        th.lobe = pdfsim_lobe_state_reset();
        th.found = pdfsim_bridge_load_history(pdfsim_int2(px), th.reservoir, th.lobe) && th.found;
        if (((parity_u(row, 4u) >> 8u) & 1u) != 0u) th.found = false;
        if (((parity_u(row, 4u) >> 9u) & 1u) != 0u) th.lobe = parity_lobe(row, 16u);
        PdfsimTemporalInput ti;
        ti.history_valid = true;
        ti.estimator_dir = parity_f3(row, 0u);
        ti.estimator_weight = parity_f(row, 3u);
        PdfsimTemporalResult tr = pdfsim_temporal_merge(parity_stage_reservoir(row), s, th, ti, px, parity_stage_params(row));
        parity_out_reservoir(o + 1u, tr.reservoir);
        parity_out_lobe(o + 8u, tr.lobe);
        PARITY_STORE_U(o + 13u, parity_bool(tr.disoccluded));
        PARITY_STORE_U(o + 14u, tr.shadow_rays);
        PARITY_STORE_U(o + 15u, pdfsim_uint(tr.previous_pixel.x));
        PARITY_STORE_U(o + 16u, pdfsim_uint(tr.previous_pixel.y));
        break;
    }
    case 98u:
    {
        pdfsim_uint2 px = parity_stage_pixel(row);
        PdfsimBridgeSurface s;
        pdfsim_bool ok = pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
        PARITY_STORE_U(o, parity_bool(ok));
        if (!ok) break;
        PdfsimTemporalHistory th = pdfsim_temporal_reproject(s, px, parity_stage_params(row));
        PARITY_STORE_U(o + 1u, parity_bool(th.found));
        PARITY_STORE_U(o + 2u, pdfsim_uint(th.pixel.x));
        PARITY_STORE_U(o + 3u, pdfsim_uint(th.pixel.y));
        PARITY_STORE_U(o + 4u, th.surfaces_loaded);
        parity_out_reservoir(o + 5u, th.reservoir);
        parity_out_lobe(o + 12u, th.lobe);
        parity_out_v3(o + 17u, th.surface.position);
        break;
    }
#endif
#if defined(PARITY_PART_ALL) || PARITY_PART == 1
    // ---- temporal reprojection helpers on raw row values ----
    case 99u:
    {
        pdfsim_int2 q = pdfsim_int2(0, 0);
        pdfsim_bool ok = pdfsim_reprojected_pixel(pdfsim_uint2(parity_u(row, 0u) % 40u, parity_u(row, 1u)), parity_f3(row, 0u),
                                                  parity_stage_params(row), q);
        PARITY_STORE_U(o, parity_bool(ok));
        PARITY_STORE_U(o + 1u, pdfsim_uint(q.x));
        PARITY_STORE_U(o + 2u, pdfsim_uint(q.y));
        break;
    }
    case 100u:
    {
        PdfsimParams p = parity_stage_params(row);
        p.temporal_normal_threshold = parity_f(row, 15u);
        p.temporal_depth_threshold = parity_f(row, 16u);
        PARITY_STORE_U(o, parity_bool(pdfsim_temporal_surface_match(parity_surface(row, 0u, 8u), parity_f3(row, 12u),
                                                                    parity_surface(row, 4u, 10u), p)));
        PARITY_STORE_U(o + 1u, parity_bool(pdfsim_temporal_surface_match(parity_surface(row, 0u, 8u), pdfsim_float3(0.0f, 0.0f, 0.0f),
                                                                        parity_surface(row, 0u, 8u), pdfsim_params_default())));
        break;
    }
    case 101u:
    {
        pdfsim_int2 off = pdfsim_temporal_search_offset(parity_u(row, 0u) % 30u, parity_u(row, 1u));
        PARITY_STORE_U(o, pdfsim_uint(off.x));
        PARITY_STORE_U(o + 1u, pdfsim_uint(off.y));
        break;
    }
#endif
#if defined(PARITY_PART_ALL) || PARITY_PART == 4
    case 86u:
    {
        // The three stages in a row, as an engine runs them for one pixel and frame.
        pdfsim_uint2 px = parity_stage_pixel(row);
        PdfsimParams p = parity_stage_params(row);
        PdfsimBridgeSurface s;
        pdfsim_bool ok = pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
        PARITY_STORE_U(o, parity_bool(ok));
        if (!ok) break;
        PdfsimInitialResult ir = pdfsim_initial_sampling(s, px, p);
        PdfsimTemporalInput ti;
        ti.history_valid = true;
        ti.estimator_dir = ir.estimator_dir;
        ti.estimator_weight = ir.estimator_weight;
        PdfsimTemporalResult tr = pdfsim_temporal_resampling(ir.reservoir, s, ti, px, p);
        PdfsimSpatialResult sr = pdfsim_spatial_resampling(tr.reservoir, s, tr.lobe, px, p);
        parity_out_reservoir(o + 1u, sr.reservoir);
        PARITY_STORE_U(o + 8u, sr.neighbors_used);
        PARITY_STORE_F(o + 9u, sr.acceptance_sum);
        parity_out_lobe(o + 10u, tr.lobe);
        PARITY_STORE_U(o + 15u, parity_bool(tr.disoccluded));
        PARITY_STORE_U(o + 16u, ir.shadow_rays);
        PARITY_STORE_U(o + 17u, tr.shadow_rays);
        PARITY_STORE_U(o + 18u, sr.shadow_rays);
        break;
    }
#endif
#if defined(PARITY_PART_ALL) || PARITY_PART == 1
    // ---- the remaining math.h / vmf.h entry points with a second input pattern ----
    case 87u:
        PARITY_STORE_F(o, pdfsim_vmf_a(parity_f(row, 3u) * 4.0f));
        PARITY_STORE_F(o + 1u, pdfsim_vmf_a_trusted(pdfsim_vmf_clamp_sharpness(parity_f(row, 3u)) * 4.0f));
        break;
    case 88u: PARITY_STORE_F(o, pdfsim_vmf_similarity(parity_vmf(row, 0u), parity_vmf(row, 0u))); break;
    case 89u: PARITY_STORE_F(o, pdfsim_clamp_finite(parity_f(row, 0u), parity_f(row, 1u), parity_f(row, 1u) + 1.0f)); break;
    case 90u:
    {
        pdfsim_float scale = 0.0f;
        parity_out_v3(o, pdfsim_prescale(parity_f3(row, 0u), scale));
        PARITY_STORE_X(o + 3u, scale);
        break;
    }
    case 91u: parity_out_reservoir(o, pdfsim_reservoir_sanitize(parity_reservoir(row, 4u, 8u))); break;
    case 92u:
    {
        PdfsimVmfPair q = pdfsim_vmf_pair(parity_vmf(row, 0u), parity_vmf(row, 4u));
        PARITY_STORE_F(o, q.ka);
        PARITY_STORE_F(o + 1u, q.kb);
        PARITY_STORE_F(o + 2u, q.kd);
        PARITY_STORE_F(o + 3u, q.exponent);
        break;
    }
#endif
#if defined(PARITY_PART_ALL) || PARITY_PART == 5
    // (Its own part: one more pipeline of two stage runs per row keeps part 3's dispatch short.)
    case 102u:
    {
        // The spatial stage's other entries: the pixel's own lobe as its 4-byte state (the row's
        // state packed with the row's alpha) and as a comparison lobe given directly. With
        // PDFSIM_BRIDGE_PACKED_LOBES (the packed parity build) these and cases 85 and 86 read the
        // neighbours' lobes from the bits.
        pdfsim_uint2 px = parity_stage_pixel(row);
        PdfsimBridgeSurface s;
        pdfsim_bool ok = pdfsim_bridge_load_surface(pdfsim_int2(px), false, s);
        PARITY_STORE_U(o, parity_bool(ok));
        if (!ok) break;
        PdfsimParams sp = parity_stage_params(row);
        PdfsimPackedLobeState pk = pdfsim_lobe_state_pack(parity_lobe(row, 16u), sp.vmf_alpha);
        PdfsimSpatialResult sr = pdfsim_spatial_resampling_packed(parity_stage_reservoir(row), s, pk, px, sp);
        parity_out_reservoir(o + 1u, sr.reservoir);
        PARITY_STORE_U(o + 8u, sr.neighbors_used);
        PARITY_STORE_F(o + 9u, sr.acceptance_sum);
        PARITY_STORE_U(o + 10u, sr.shadow_rays);
        PdfsimVmf own = pdfsim_comparison_lobe_unpack(pk, sp);
        PdfsimSpatialResult sw = pdfsim_spatial_resampling_with_lobe(parity_stage_reservoir(row), s, own, parity_f(row, 20u), px, sp);
        parity_out_reservoir(o + 11u, sw.reservoir);
        PARITY_STORE_U(o + 18u, sw.neighbors_used);
        PARITY_STORE_F(o + 19u, sw.acceptance_sum);
        PARITY_STORE_U(o + 20u, sw.shadow_rays);
        break;
    }
#endif
    default: break;
    }
}

#endif
