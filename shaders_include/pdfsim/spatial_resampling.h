// pdfsim/spatial_resampling.h - merges k neighbours' reservoirs into the pixel's, each
// weighted by its rejection heuristic's acceptance weight.
#ifndef PDFSIM_SPATIAL_RESAMPLING_H
#define PDFSIM_SPATIAL_RESAMPLING_H
#include "bridge.h"
#include "rng.h"

// Offset of neighbour j of k inside a disk of `radius` pixels: a golden-angle (Vogel) spiral,
// a low-discrepancy set whose j-th point sits at radius * sqrt((j + 0.5) / k), rotated by
// `rotation` (a per-pixel random angle in turns, [0, 1)). The offset is rounded to whole pixels
// and pushed out of the centre pixel, so it is never (0, 0).
PDFSIM_FUNC pdfsim_int2 pdfsim_spatial_offset(pdfsim_uint j, pdfsim_uint k, pdfsim_float radius, pdfsim_float rotation)
{
    pdfsim_float kk = pdfsim_float(max(k, 1u));
    pdfsim_float rad = pdfsim_clamp_finite(radius, 1.0f, 4096.0f) * sqrt((pdfsim_float(j) + 0.5f) / kk);
    pdfsim_float angle = PDFSIM_TWO_PI * (pdfsim_fract(pdfsim_clamp_finite(rotation, 0.0f, 1.0f) + pdfsim_float(j) * 0.381966011250105f));
    pdfsim_float ox = floor(rad * cos(angle) + 0.5f);
    pdfsim_float oy = floor(rad * sin(angle) + 0.5f);
    if (ox == 0.0f && oy == 0.0f)
    {
        if (abs(cos(angle)) >= abs(sin(angle))) ox = cos(angle) >= 0.0f ? 1.0f : -1.0f;
        else oy = sin(angle) >= 0.0f ? 1.0f : -1.0f;
    }
    return pdfsim_int2(pdfsim_int(ox), pdfsim_int(oy));
}

// Hard pairwise MIS keeps a neighbour (with its full confidence) when its acceptance weight is at
// least this. The geometric, material and Lin tests return exactly 0 or 1, so any value in (0, 1]
// keeps their decisions; for soft weights (S^beta, the hybrid) 0.5 keeps a neighbour that is
// "more accepted than not". [chosen here]
PDFSIM_CONST pdfsim_float PDFSIM_PAIRWISE_KEEP_THRESHOLD = 0.5f;

// Soft acceptance weights (S^beta, the hybrid's blend) below this count as a rejection under 1/M
// and soft pairwise MIS: such a neighbour adds at most a thousandth of its confidence, yet without
// the floor it would cost the merge pass as much as a fully accepted one (its surface, reservoir
// and targets loaded and evaluated again), because S^beta is almost never exactly 0 while the
// geometric test's 0 skips the neighbour. Measured on the sample's contact scene (docs/results.md
// "Targets", paired timing): the lobe methods' spatial pass from 1.038-1.056x geometric's to
// 0.985-1.003x, SMAPE equal or lower. The 0/1 tests are not affected. [chosen here]
PDFSIM_CONST pdfsim_float PDFSIM_ACCEPTANCE_FLOOR = 0.001f;

// Effective confidence of a neighbour with acceptance weight a and confidence m under the
// normalization mode: 1/M and soft pairwise scale m by a, and give 0 below
// PDFSIM_ACCEPTANCE_FLOOR; hard pairwise keeps m iff a >= PDFSIM_PAIRWISE_KEEP_THRESHOLD.
PDFSIM_FUNC pdfsim_float pdfsim_effective_confidence(pdfsim_float a, pdfsim_float m, pdfsim_uint normalization)
{
    pdfsim_float aa = pdfsim_clamp_finite(a, 0.0f, 1.0f);
    pdfsim_float mm = pdfsim_sanitize_weight(m);
    if (normalization == PDFSIM_NORMALIZATION_PAIRWISE) return aa >= PDFSIM_PAIRWISE_KEEP_THRESHOLD ? mm : 0.0f;
    if (aa < PDFSIM_ACCEPTANCE_FLOOR) return 0.0f;
    pdfsim_float e = aa * mm;
    return e >= PDFSIM_FLT_MIN_NORMAL ? e : 0.0f;  // a denormal product would be 0 on GPUs only
}

struct PdfsimSpatialResult
{
    PdfsimReservoir reservoir;   // merged reservoir (store it for shading and as next history)
    pdfsim_uint neighbors_used;  // neighbours with a nonzero effective confidence
    pdfsim_float acceptance_sum; // sum of the acceptance weights of the visited neighbours
    pdfsim_uint shadow_rays;     // rays traced here (pdfsim_bridge_visible_conservative; 0 without bias correction)
};

// The Lin connection-length gate of sample (light_id, light_uv) seen from `surface`: 1 when the
// heuristic is not PDFSIM_HEURISTIC_LIN or the connection is longer than p.lin_min_distance, else 0.
// The spatial pass evaluates it at every sample its MIS weights evaluate (a function of the sample,
// not of which neighbour drew it), so it keeps the pairwise weights a partition of unity.
PDFSIM_FUNC pdfsim_float pdfsim_spatial_lin_gate(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                                PdfsimParams p)
{
    if (p.heuristic != PDFSIM_HEURISTIC_LIN) return 1.0f;
    if (light_id == PDFSIM_INVALID_LIGHT) return 0.0f;
    return pdfsim_lin_connection_gate(pdfsim_safe_length(pdfsim_bridge_sample_vector(surface, light_id, light_uv, false)), p);
}

// Spatial resampling of the pixel's reservoir `canonical` (after temporal resampling) with
// p.spatial_samples neighbours (<= PDFSIM_MAX_SPATIAL_SAMPLES) within p.spatial_radius pixels.
// Each neighbour's acceptance weight a (pdfsim_acceptance_with_lobes with the pixel's comparison
// lobe `lobe`, given once for all neighbours) under p.heuristic scales its confidence
// (pdfsim_effective_confidence): M'_i. With PDFSIM_HEURISTIC_LIN the connection-length part of the
// test is not in a but in a per-sample gate g(x) (pdfsim_spatial_lin_gate), so a neighbour's
// confidence at sample x is g(x) M'_i.
// Normalizations:
//  - PDFSIM_NORMALIZATION_INV_M: weights p^_c(y_i) W_i g(y_i) M'_i and W = sum / (p^_c(y) sum M'):
//    the talk's biased setting (a neighbour whose sample is occluded here still counts in M);
//    with bias correction (below) M becomes Z(y) = M_c + g(y) sum_i M'_i [p^_i(y) V_i(y) > 0], the
//    confidences of the inputs that can produce the selected y [1/Z, Bitterli 2020 Alg. 6];
//  - PDFSIM_NORMALIZATION_PAIRWISE(_SOFT): pairwise MIS with confidence weights. With
//    M_n = sum_i M'_i and q_i(x) = g(x) p^_i(x) V_i(x):
//      m_i(y_i) = M'_i q_i(y_i) / (M_n q_i(y_i) + M_c p^_c(y_i)),
//      m_c(y_c) = sum_i (M'_i / M_n) M_c p^_c(y_c) / (M_n q_i(y_c) + M_c p^_c(y_c)) (1 when M_n = 0).
//    The weights sum to 1 for every sample whatever the M'_i, so the merge is unbiased when the
//    acceptance weights do not depend on the merged samples and the weights' visibility V_i is that
//    of the reservoirs (docs/math.md s.9).
// Visibility in the weights: V_i = 1 (the unshadowed target) unless bias correction is active
// (p.bias_correction == PDFSIM_BIAS_CORRECTION_RAY_TRACED and p.visibility_reuse != 0: only then do
// the reservoirs hold W = 0 for occluded samples). Active, it traces (pdfsim_bridge_visible_conservative)
// from each used neighbour's surface to the canonical sample (V_i(y_c); V_i(y_i) = 1 because a
// reservoir with W > 0 holds a sample visible at its own surface), or for 1/M to the selected sample,
// and once from this surface to the selected sample when it came from a neighbour, zeroing W when
// occluded, so the output again holds a visible sample (for shading at 1 ray per pixel and as the
// next frame's history): at most p.spatial_samples + 1 rays, counted in shadow_rays.
// Neighbour lobes: without PDFSIM_BRIDGE_PACKED_LOBES the state from pdfsim_bridge_load_lobe_state,
// sanitized, and its comparison lobe fitted (pdfsim_comparison_lobe); with it the 4-byte state from
// pdfsim_bridge_load_packed_lobe_state and its comparison lobe decoded from the bits
// (pdfsim_comparison_lobe_unpack) and its count read from them (pdfsim_lobe_state_packed_count, the
// hybrid's PDFSIM_HYBRID_COUNT_LOBE). Either way a lobe is read only when
// pdfsim_heuristic_uses_lobes(p), and a neighbour whose load fails is a reset state (uniform lobe,
// count 0). `lobe` is the pixel's own comparison lobe (pdfsim_comparison_lobe or
// pdfsim_comparison_lobe_unpack under p; read only when pdfsim_heuristic_uses_lobes(p)) and
// `lobe_count` its state's count (clamped into [0, PDFSIM_LOBE_MAX_COUNT]); most callers use
// pdfsim_spatial_resampling or pdfsim_spatial_resampling_packed, which derive both.
// The lobe states are read, never changed: the estimate stays per pixel. Spatial random stream.
PDFSIM_FUNC PdfsimSpatialResult pdfsim_spatial_resampling_with_lobe(PdfsimReservoir canonical, PdfsimBridgeSurface surface,
                                                                   PdfsimVmf lobe, pdfsim_float lobe_count, pdfsim_uint2 pixel,
                                                                   PdfsimParams p)
{
    PdfsimRng rng = pdfsim_rng_init(pixel, p.frame_index, PDFSIM_RNG_STREAM_SPATIAL);
    canonical = pdfsim_reservoir_sanitize(canonical);
    pdfsim_uint k = min(p.spatial_samples, PDFSIM_MAX_SPATIAL_SAMPLES);
    // Coordinates are kept below 2^30 so pixel + offset never overflows a signed int.
    pdfsim_int px = pdfsim_int(min(pixel.x, 0x3fffffffu));
    pdfsim_int py = pdfsim_int(min(pixel.y, 0x3fffffffu));
    pdfsim_int vw = pdfsim_int(min(p.viewport_width, 0x3fffffffu));
    pdfsim_int vh = pdfsim_int(min(p.viewport_height, 0x3fffffffu));
    pdfsim_float rotation = pdfsim_rng_next(rng);
    pdfsim_bool corrected = pdfsim_bias_correction_active(p);
    pdfsim_bool lin = p.heuristic == PDFSIM_HEURISTIC_LIN;

    PdfsimNeighborInfo self_info;
    self_info.surface = pdfsim_bridge_surface_info(surface);
    // Of the state, pdfsim_acceptance_with_lobes reads only the count (the hybrid's blend factor).
    self_info.lobe = pdfsim_lobe_state_reset();
    self_info.lobe.count = min(pdfsim_sanitize_weight(lobe_count), PDFSIM_LOBE_MAX_COUNT);
    self_info.reservoir_m = pdfsim_sanitize_weight(canonical.M);
    self_info.connection_length = 0.0f;
    pdfsim_bool lobes_used = pdfsim_heuristic_uses_lobes(p);

    // Pass 1: which neighbours exist and how much each is accepted.
    pdfsim_int2 nb_pixel[PDFSIM_MAX_SPATIAL_SAMPLES];
    pdfsim_float nb_conf[PDFSIM_MAX_SPATIAL_SAMPLES];
    pdfsim_float m_n = 0.0f;
    PdfsimSpatialResult res;
    res.neighbors_used = 0u;
    res.acceptance_sum = 0.0f;
    res.shadow_rays = 0u;
    for (pdfsim_uint j = 0u; j < PDFSIM_MAX_SPATIAL_SAMPLES; ++j)
    {
        nb_pixel[j] = pdfsim_int2(0, 0);
        nb_conf[j] = 0.0f;
        if (j >= k) continue;
        pdfsim_int2 off = pdfsim_spatial_offset(j, k, p.spatial_radius, rotation);
        pdfsim_int2 q = pdfsim_int2(px + off.x, py + off.y);
        nb_pixel[j] = q;
        if (q.x < 0 || q.y < 0 || q.x >= vw || q.y >= vh) continue;
        PdfsimBridgeSurface ns = surface;  // initialized: DXC -Wall warns on uninitialized out arguments
        PdfsimReservoir nr = pdfsim_reservoir_empty();
        if (!pdfsim_bridge_load_surface(q, false, ns)) continue;
        if (!pdfsim_bridge_load_reservoir(q, nr)) continue;
        nr = pdfsim_reservoir_sanitize(nr);
        PdfsimNeighborInfo other;
        other.surface = pdfsim_bridge_surface_info(ns);
        other.reservoir_m = pdfsim_sanitize_weight(nr.M);
        // Lin: the connection-length gate is applied per sample in pass 2; here it always passes.
        other.connection_length = lin ? PDFSIM_FLT_MAX : 0.0f;
        PdfsimVmf other_lobe = pdfsim_vmf_uniform();
#if PDFSIM_BRIDGE_PACKED_LOBES
        // The comparison lobe and the count straight from the bits: every pattern is valid, so
        // nothing is sanitized; a failed load stays the reset state (count 0, uniform lobe).
        PdfsimPackedLobeState nl;
        nl.data = 0u;
        pdfsim_bool nl_loaded = pdfsim_bridge_load_packed_lobe_state(q, nl);
        other.lobe = pdfsim_lobe_state_reset();
        if (nl_loaded) other.lobe.count = pdfsim_lobe_state_packed_count(nl);
        if (lobes_used && nl_loaded) other_lobe = pdfsim_comparison_lobe_unpack(nl, p);
#else
        PdfsimLobeState nl = pdfsim_lobe_state_reset();
        if (!pdfsim_bridge_load_lobe_state(q, nl)) nl = pdfsim_lobe_state_reset();
        other.lobe = pdfsim_lobe_state_sanitize(nl);
        if (lobes_used) other_lobe = pdfsim_comparison_lobe(other.lobe, p);
#endif
        pdfsim_float a = pdfsim_acceptance_with_lobes(self_info, other, lobe, other_lobe, p);
        res.acceptance_sum += a;
        nb_conf[j] = pdfsim_effective_confidence(a, nr.M, p.normalization);
        m_n += nb_conf[j];
        if (nb_conf[j] > 0.0f) res.neighbors_used += 1u;
    }

    // Pass 2: merge.
    pdfsim_float mc = pdfsim_sanitize_weight(canonical.M);
    pdfsim_bool c_has = canonical.light_id != PDFSIM_INVALID_LIGHT;
    pdfsim_float tc_c = c_has ? pdfsim_sanitize_weight(pdfsim_bridge_target(surface, canonical.light_id, canonical.light_uv, false)) : 0.0f;
    pdfsim_float g_c = pdfsim_spatial_lin_gate(surface, canonical.light_id, canonical.light_uv, p);
    // Rays to the canonical sample are needed only when its weight can matter.
    pdfsim_bool c_contributes = c_has && canonical.W > 0.0f && tc_c > 0.0f;
    pdfsim_bool inv_m = p.normalization == PDFSIM_NORMALIZATION_INV_M;
    PdfsimReservoir r = pdfsim_reservoir_empty();
    pdfsim_float m_c_weight = 0.0f;  // pairwise: the canonical sample's MIS weight
    pdfsim_int selected = -1;        // which input the merged reservoir holds: -1 canonical, else j
    for (pdfsim_uint j2 = 0u; j2 < PDFSIM_MAX_SPATIAL_SAMPLES; ++j2)
    {
        if (j2 >= k) continue;
        if (!(nb_conf[j2] > 0.0f)) continue;
        PdfsimBridgeSurface ns = surface;  // initialized: DXC -Wall warns on uninitialized out arguments
        PdfsimReservoir nr = pdfsim_reservoir_empty();
        if (!pdfsim_bridge_load_surface(nb_pixel[j2], false, ns)) continue;
        if (!pdfsim_bridge_load_reservoir(nb_pixel[j2], nr)) continue;
        nr = pdfsim_reservoir_sanitize(nr);
        pdfsim_bool n_has = nr.light_id != PDFSIM_INVALID_LIGHT;
        pdfsim_float ti_c = n_has ? pdfsim_sanitize_weight(pdfsim_bridge_target(surface, nr.light_id, nr.light_uv, false)) : 0.0f;
        pdfsim_float g_i = pdfsim_spatial_lin_gate(surface, nr.light_id, nr.light_uv, p);
        if (inv_m)
        {
            if (pdfsim_reservoir_combine(r, nr, ti_c, g_i * nb_conf[j2], g_i * nb_conf[j2], pdfsim_rng_next(rng)))
                selected = pdfsim_int(j2);
            continue;
        }
        pdfsim_float ti_i = n_has ? g_i * pdfsim_sanitize_weight(pdfsim_bridge_target(ns, nr.light_id, nr.light_uv, false)) : 0.0f;
        pdfsim_float tc_i = c_has ? g_c * pdfsim_sanitize_weight(pdfsim_bridge_target(ns, canonical.light_id, canonical.light_uv, false)) : 0.0f;
        if (corrected && c_contributes && tc_i > 0.0f)
        {
            res.shadow_rays += 1u;
            if (!pdfsim_bridge_visible_conservative(ns, canonical.light_id, canonical.light_uv, false)) tc_i = 0.0f;
        }
        pdfsim_float di = m_n * ti_i + mc * ti_c;
        pdfsim_float wi = di > 0.0f ? nb_conf[j2] * ti_i / di : 0.0f;
        pdfsim_float dc = m_n * tc_i + mc * tc_c;
        m_c_weight += dc > 0.0f ? (nb_conf[j2] / m_n) * mc * tc_c / dc : 0.0f;
        if (pdfsim_reservoir_combine(r, nr, ti_c, wi, g_i * nb_conf[j2], pdfsim_rng_next(rng))) selected = pdfsim_int(j2);
    }
    if (inv_m)
    {
        if (pdfsim_reservoir_combine(r, canonical, tc_c, mc, mc, pdfsim_rng_next(rng))) selected = -1;
        pdfsim_float z = r.M;
        if (corrected && r.light_id != PDFSIM_INVALID_LIGHT)
        {
            // 1/Z: count only the inputs that can produce the selected sample y.
            pdfsim_float g_y = pdfsim_spatial_lin_gate(surface, r.light_id, r.light_uv, p);
            z = mc;
            for (pdfsim_uint j3 = 0u; j3 < PDFSIM_MAX_SPATIAL_SAMPLES; ++j3)
            {
                if (j3 >= k) continue;
                if (!(nb_conf[j3] > 0.0f)) continue;
                PdfsimBridgeSurface ns = surface;  // initialized: DXC -Wall warns on uninitialized out arguments
                if (!pdfsim_bridge_load_surface(nb_pixel[j3], false, ns)) continue;
                pdfsim_float t = g_y * pdfsim_sanitize_weight(pdfsim_bridge_target(ns, r.light_id, r.light_uv, false));
                if (!(t > 0.0f)) continue;
                if (pdfsim_int(j3) != selected)
                {
                    res.shadow_rays += 1u;
                    if (!pdfsim_bridge_visible_conservative(ns, r.light_id, r.light_uv, false)) continue;
                }
                z += nb_conf[j3];
            }
        }
        pdfsim_reservoir_finalize(r, z);
    }
    else
    {
        if (!(m_n > 0.0f) || !(g_c > 0.0f)) m_c_weight = 1.0f;
        if (pdfsim_reservoir_combine(r, canonical, tc_c, m_c_weight, mc, pdfsim_rng_next(rng))) selected = -1;
        pdfsim_reservoir_finalize(r, 1.0f);
    }
    // Bias correction: the output holds a sample visible here (a neighbour's sample may not be).
    if (corrected && selected >= 0 && pdfsim_reservoir_has_sample(r))
    {
        res.shadow_rays += 1u;
        if (!pdfsim_bridge_visible_conservative(surface, r.light_id, r.light_uv, false)) r.W = 0.0f;
    }
    res.reservoir = r;
    return res;
}

// The spatial stage (pdfsim_spatial_resampling_with_lobe) with the pixel's own mean-direction
// state `lobe` (sanitized; its comparison lobe fitted once, pdfsim_comparison_lobe).
PDFSIM_FUNC PdfsimSpatialResult pdfsim_spatial_resampling(PdfsimReservoir canonical, PdfsimBridgeSurface surface,
                                                         PdfsimLobeState lobe, pdfsim_uint2 pixel, PdfsimParams p)
{
    PdfsimLobeState s = pdfsim_lobe_state_sanitize(lobe);
    PdfsimVmf l = pdfsim_vmf_uniform();  // (no ?: on structs: DXC)
    if (pdfsim_heuristic_uses_lobes(p)) l = pdfsim_comparison_lobe(s, p);
    return pdfsim_spatial_resampling_with_lobe(canonical, surface, l, s.count, pixel, p);
}

// The spatial stage (pdfsim_spatial_resampling_with_lobe) with the pixel's own 4-byte state as
// stored (pdfsim_lobe_state_pack with p.vmf_alpha): its comparison lobe and count are read from
// the bits. With PDFSIM_BRIDGE_PACKED_LOBES both sides of every comparison are then decoded the
// same way, so two pixels holding the same bits accept each other with exactly 1, as on the
// unpacked path; without it the neighbours are fitted and the two sides differ by float rounding.
PDFSIM_FUNC PdfsimSpatialResult pdfsim_spatial_resampling_packed(PdfsimReservoir canonical, PdfsimBridgeSurface surface,
                                                                PdfsimPackedLobeState lobe, pdfsim_uint2 pixel, PdfsimParams p)
{
    PdfsimVmf l = pdfsim_vmf_uniform();
    if (pdfsim_heuristic_uses_lobes(p)) l = pdfsim_comparison_lobe_unpack(lobe, p);
    return pdfsim_spatial_resampling_with_lobe(canonical, surface, l, pdfsim_lobe_state_packed_count(lobe), pixel, p);
}

#endif  // PDFSIM_SPATIAL_RESAMPLING_H
