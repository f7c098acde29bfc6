// pdfsim/heuristics.h - neighbour rejection heuristics, each an acceptance weight in [0, 1].
//
// The spatial pass multiplies a neighbour's confidence M by the weight (in the selection and
// in the normalization; hard pairwise MIS thresholds it instead), so 1 keeps the neighbour, 0
// rejects it, and values between blend [2nd-hand, docs/sources.md]. The previous heuristics look at
// geometry and material only; the PDF similarity compares the lobes of the normalized target
// pdfs, which see visibility and the BSDF [Tokuyoshi 2023].
#ifndef PDFSIM_HEURISTICS_H
#define PDFSIM_HEURISTICS_H
#include "direction_estimator.h"
#include "params.h"

// What the heuristics need to know about a surface; the bridge fills it from the G-buffer.
struct PdfsimSurfaceInfo
{
    pdfsim_float3 normal;          // unit shading normal (world space)
    pdfsim_float linear_depth;     // view-space depth, scene units, > 0
    pdfsim_float roughness;        // linear (perceptual) roughness in [0, 1]
    pdfsim_float albedo_luminance; // luminance of the diffuse albedo (or F0), [0, 1]
};

// Geometric test [Bitterli 2020; RTXDI; Falcor]: 1 when dot(n_a, n_b) >= normal_threshold and
// |d_a - d_b| <= depth_threshold * max(d_a, d_b), else 0. depth_threshold <= 0 (or non-finite)
// turns the depth test off, as in RTXDI (RTXDI_CompareRelativeDifference: "zero or negative
// threshold makes test always succeed"), so thresholds port from RTXDI unchanged; a threshold of
// exactly 0 would otherwise ask for bit-equal float depths, which no real G-buffer gives.
// Non-finite or non-positive depths and zero normals reject.
PDFSIM_FUNC pdfsim_float pdfsim_accept_geometric(PdfsimSurfaceInfo a, PdfsimSurfaceInfo b, pdfsim_float normal_threshold,
                                                pdfsim_float depth_threshold)
{
    if (!(pdfsim_safe_length(a.normal) > 0.0f) || !(pdfsim_safe_length(b.normal) > 0.0f)) return 0.0f;
    pdfsim_float3 na = pdfsim_safe_normalize(a.normal, pdfsim_float3(0.0f, 0.0f, 1.0f));
    pdfsim_float3 nb = pdfsim_safe_normalize(b.normal, pdfsim_float3(0.0f, 0.0f, 1.0f));
    pdfsim_float da = a.linear_depth;
    pdfsim_float db = b.linear_depth;
    if (!(pdfsim_is_finite(da) && pdfsim_is_finite(db) && da > 0.0f && db > 0.0f)) return 0.0f;
    pdfsim_bool normal_ok = dot(na, nb) >= pdfsim_finite_or(normal_threshold, 1.0f);
    pdfsim_float t = pdfsim_finite_or(depth_threshold, 0.0f);
    pdfsim_bool depth_ok = !(t > 0.0f) || abs(da - db) <= t * max(da, db);
    return (normal_ok && depth_ok) ? 1.0f : 0.0f;
}

// Material test [RTXDI sample]: 1 when the roughness differs by at most roughness_threshold
// relative to the larger one and the albedo luminance by at most albedo_threshold, else 0.
PDFSIM_FUNC pdfsim_float pdfsim_accept_material(PdfsimSurfaceInfo a, PdfsimSurfaceInfo b, pdfsim_float roughness_threshold,
                                               pdfsim_float albedo_threshold)
{
    pdfsim_float ra = pdfsim_clamp_finite(a.roughness, 0.0f, 1.0f);
    pdfsim_float rb = pdfsim_clamp_finite(b.roughness, 0.0f, 1.0f);
    pdfsim_float la = pdfsim_clamp_finite(a.albedo_luminance, 0.0f, 1.0f);
    pdfsim_float lb = pdfsim_clamp_finite(b.albedo_luminance, 0.0f, 1.0f);
    pdfsim_bool rough_ok = abs(ra - rb) <= pdfsim_finite_or(roughness_threshold, 0.0f) * max(ra, rb);
    pdfsim_bool albedo_ok = abs(la - lb) <= pdfsim_finite_or(albedo_threshold, 0.0f);
    return (rough_ok && albedo_ok) ? 1.0f : 0.0f;
}

// The connection-length part of the Lin test: 1 when connection_length > p.lin_min_distance, else
// 0 (NaN rejects). It depends on the light sample, so the spatial pass applies it per sample
// inside its MIS weights (pdfsim_spatial_lin_gate) rather than through pdfsim_accept_lin.
PDFSIM_FUNC pdfsim_float pdfsim_lin_connection_gate(pdfsim_float connection_length, PdfsimParams p)
{
    return pdfsim_finite_or(connection_length, 0.0f) > p.lin_min_distance ? 1.0f : 0.0f;
}

// Lin et al. 2022-style gating [ReSTIR PT / GRIS], read for direct lighting: a neighbour's
// light sample is reused only if both surfaces are rough (roughness > lin_min_roughness), the
// neighbour's connection to its light sample is longer than lin_min_distance (scene units;
// near-field connections are unreliable), and the geometric test passes. `connection_length`
// is the distance from this pixel's surface to the neighbour's light sample.
PDFSIM_FUNC pdfsim_float pdfsim_accept_lin(PdfsimSurfaceInfo a, PdfsimSurfaceInfo b, pdfsim_float connection_length,
                                          PdfsimParams p)
{
    pdfsim_float geo = pdfsim_accept_geometric(a, b, p.normal_threshold, p.depth_threshold);
    pdfsim_bool rough = pdfsim_clamp_finite(a.roughness, 0.0f, 1.0f) > p.lin_min_roughness &&
                        pdfsim_clamp_finite(b.roughness, 0.0f, 1.0f) > p.lin_min_roughness;
    pdfsim_bool far_enough = pdfsim_lin_connection_gate(connection_length, p) > 0.0f;
    return (rough && far_enough) ? geo : 0.0f;
}

// The lobe of a pixel as the PDF-similarity test compares it: the Banerjee fit of its state's
// mean (pdfsim_lobe_state_to_vmf) smoothed with p.vmf_alpha. A pass that compares one pixel with
// many neighbours computes the pixel's own once (see pdfsim_acceptance_with_lobes).
PDFSIM_FUNC PdfsimVmf pdfsim_comparison_lobe(PdfsimLobeState s, PdfsimParams p)
{
    return pdfsim_vmf_smooth(pdfsim_lobe_state_to_vmf(s), p.vmf_alpha);
}

// The comparison lobe straight from a 4-byte packed state: its axis and the stored smoothed
// sharpness (the same lobe as pdfsim_comparison_lobe(pdfsim_lobe_state_unpack(packed,
// p.vmf_alpha), p) up to float rounding, without unpacking the estimator state, fitting or
// smoothing). What a pass that compares many neighbours reads per neighbour. Every bit pattern
// gives a valid lobe (unit axis, sharpness in [0, p.vmf_alpha)).
PDFSIM_FUNC PdfsimVmf pdfsim_comparison_lobe_unpack(PdfsimPackedLobeState packed, PdfsimParams p)
{
    PdfsimVmf l;
    l.axis = pdfsim_unpack_oct(packed.data, PDFSIM_LOBE_AXIS_BITS);
    l.sharpness = pdfsim_lobe_packed_sharpness((packed.data >> 20) & 127u, pdfsim_lobe_code_step(p.vmf_alpha));
    return l;
}

// Similarity of two lobes that are already smoothed: exact, or the large-sharpness form when
// p.large_sharpness_approx != 0. In [0, 1].
PDFSIM_FUNC pdfsim_float pdfsim_comparison_similarity(PdfsimVmf smoothed_a, PdfsimVmf smoothed_b, PdfsimParams p)
{
    return p.large_sharpness_approx != 0u ? pdfsim_vmf_similarity_large_sharpness(smoothed_a, smoothed_b)
                                          : pdfsim_vmf_similarity(smoothed_a, smoothed_b);
}

// The PDF similarity of two lobes as used for rejection: both are smoothed with alpha, then
// compared by pdfsim_comparison_similarity. In [0, 1].
PDFSIM_FUNC pdfsim_float pdfsim_lobe_similarity(PdfsimVmf a, PdfsimVmf b, PdfsimParams p)
{
    return pdfsim_comparison_similarity(pdfsim_vmf_smooth(a, p.vmf_alpha), pdfsim_vmf_smooth(b, p.vmf_alpha), p);
}

// PDF-similarity acceptance [Tokuyoshi 2023]: S^beta (soft) or S^beta > hard_threshold (hard).
PDFSIM_FUNC pdfsim_float pdfsim_accept_similarity(PdfsimVmf a, PdfsimVmf b, PdfsimParams p)
{
    return pdfsim_vmf_acceptance(pdfsim_lobe_similarity(a, b, p), p.vmf_beta, p.acceptance == PDFSIM_ACCEPTANCE_HARD,
                                 p.hard_threshold);
}

// The acceptance weight of two comparison lobes: pdfsim_vmf_acceptance of
// pdfsim_comparison_similarity under p (S^beta, or hard), in one pass for the exact form:
// log S = log(A(2ka) A(2kb) / A(kd)^2) / 2 + (kd - ka - kb), S^beta = exp(beta log S), so no
// square root, no exp of the exponent and no log of S are formed. The axes are trusted to be unit
// (as pdfsim_comparison_lobe and pdfsim_comparison_lobe_unpack make them) and are not
// renormalized; sharpnesses are clamped. Any input gives a value in [0, 1]. Equal to the
// two-step form within float rounding amplified by beta (tests/core, tests/gpu_parity).
PDFSIM_FUNC pdfsim_float pdfsim_comparison_acceptance(PdfsimVmf a, PdfsimVmf b, PdfsimParams p)
{
    pdfsim_bool hard = p.acceptance == PDFSIM_ACCEPTANCE_HARD;
    if (p.large_sharpness_approx != 0u)
        return pdfsim_vmf_acceptance(pdfsim_vmf_similarity_large_sharpness(a, b), p.vmf_beta, hard, p.hard_threshold);
    pdfsim_float beta = (pdfsim_is_finite(p.vmf_beta) && p.vmf_beta > 0.0f) ? p.vmf_beta : 1.0f;
    pdfsim_float ka = pdfsim_vmf_clamp_sharpness(a.sharpness);
    pdfsim_float kb = pdfsim_vmf_clamp_sharpness(b.sharpness);
    pdfsim_float kd = length(a.axis * ka + b.axis * kb);
    pdfsim_float sum = kd + ka + kb;
    pdfsim_float expo = sum > 0.0f ? -2.0f * ka * kb * pdfsim_one_minus_cos(a.axis, b.axis) / sum : 0.0f;
    // kd <= ka + kb <= 2e6: finite and >= 0, so the unclamped A applies.
    pdfsim_float akd = pdfsim_vmf_a_trusted(kd);
    pdfsim_float log_s = 0.5f * log((pdfsim_vmf_a_trusted(2.0f * ka) / akd) * (pdfsim_vmf_a_trusted(2.0f * kb) / akd)) + expo;
    // Identical lobes give exactly 1, as in pdfsim_vmf_similarity; S <= 1 always.
    log_s = (expo == 0.0f && ka == kb) ? 0.0f : min(log_s, 0.0f);
    // Weights below e^-80 (1.8e-35) are 0: exp would give a denormal there, which GPUs flush to
    // zero and C++ keeps, and a neighbour counted by one build and not by the other splits them.
    pdfsim_float x = beta * log_s;
    pdfsim_float w = x > PDFSIM_MIN_LOG_ACCEPTANCE ? pdfsim_clamp_finite(exp(x), 0.0f, 1.0f) : 0.0f;
    if (hard) return w > pdfsim_finite_or(p.hard_threshold, 0.5f) ? 1.0f : 0.0f;
    return w;
}

// Blend factor of the hybrid: c = clamp((min(n_a, n_b) - 1) / N0, 0, 1) [talk; N0 = 20 2nd-hand; the default
// N0 = 4 is measured here, docs/results.md].
// n is an accumulated count (frames or M); c = 0 at n = 1, so a fresh pixel uses the previous
// heuristic only. N0 <= 0 or NaN gives c = 1 once both counts exceed 1.
PDFSIM_FUNC pdfsim_float pdfsim_hybrid_factor(pdfsim_float n_a, pdfsim_float n_b, pdfsim_float count_scale)
{
    pdfsim_float n = min(pdfsim_sanitize_weight(n_a), pdfsim_sanitize_weight(n_b));
    if (!(pdfsim_is_finite(count_scale) && count_scale > 0.0f)) return n > 1.0f ? 1.0f : 0.0f;
    return pdfsim_clamp_finite((n - 1.0f) / count_scale, 0.0f, 1.0f);
}

// Hybrid weight lerp(previous, similarity, c).
PDFSIM_FUNC pdfsim_float pdfsim_accept_hybrid(pdfsim_float previous, pdfsim_float similarity, pdfsim_float c)
{
    pdfsim_float a = pdfsim_clamp_finite(previous, 0.0f, 1.0f);
    pdfsim_float b = pdfsim_clamp_finite(similarity, 0.0f, 1.0f);
    pdfsim_float w = pdfsim_clamp_finite(pdfsim_lerp(a, b, pdfsim_clamp_finite(c, 0.0f, 1.0f)), 0.0f, 1.0f);
    return w >= PDFSIM_FLT_MIN_NORMAL ? w : 0.0f;  // no denormal weights (GPUs flush them to zero)
}

// Everything the dispatcher needs about one side of a comparison.
struct PdfsimNeighborInfo
{
    PdfsimSurfaceInfo surface;
    PdfsimLobeState lobe;
    pdfsim_float reservoir_m;       // confidence M of the pixel's reservoir
    pdfsim_float connection_length; // distance from the *other* pixel's surface to this pixel's
                                    // light sample (Lin gating only), scene units
};

// True when p.heuristic compares lobes (SIMILARITY, HYBRID): only then are the comparison lobes
// of pdfsim_acceptance_with_lobes read.
PDFSIM_FUNC pdfsim_bool pdfsim_heuristic_uses_lobes(PdfsimParams p)
{
    return p.heuristic == PDFSIM_HEURISTIC_SIMILARITY || p.heuristic == PDFSIM_HEURISTIC_HYBRID;
}

// True when pdfsim_temporal_merge runs the dark-history test: p.visibility_reuse is DARK_HISTORY under a
// heuristic that compares lobes, or DARK_HISTORY_ALL, and bias correction is off (the correction
// already shadow-tests the history's sample wherever the merge keeps it). Why only the lobe
// heuristics by default: the test removes what earlier frames let into a dark pixel, which pays
// only where the spatial pass keeps it from coming back. The lobe tests do (a lit neighbour's sharp
// lobe against a uniform one weighs below the acceptance floor); the geometric test brings its
// leak back every frame, so there the test only turns the leak into flicker (measured on the
// detail scene: flicker 0.024 -> 0.038, contact-shadow SMAPE 0.194 -> 0.209; docs/math.md s.7).
PDFSIM_FUNC pdfsim_bool pdfsim_dark_history_test_active(PdfsimParams p)
{
    if (pdfsim_bias_correction_active(p)) return false;
    if (p.visibility_reuse == PDFSIM_VISIBILITY_REUSE_DARK_HISTORY_ALL) return true;
    return p.visibility_reuse == PDFSIM_VISIBILITY_REUSE_DARK_HISTORY && pdfsim_heuristic_uses_lobes(p);
}

// The acceptance weight of neighbour b for pixel a under p.heuristic (PDFSIM_HEURISTIC_*), with
// both comparison lobes supplied (pdfsim_comparison_lobe of a.lobe and b.lobe, or
// pdfsim_comparison_lobe_unpack; they are read only when pdfsim_heuristic_uses_lobes(p)). The
// lobes go through pdfsim_comparison_acceptance. The hybrid runs only the test its blend factor
// needs: the geometric one alone at c = 0, the similarity alone at c = 1 (from count N0 + 1 = 5 on at
// the defaults; a converged pixel holds count = estimator_cap + 1 = 21). An unknown heuristic value accepts
// (weight 1). In [0, 1].
PDFSIM_FUNC pdfsim_float pdfsim_acceptance_with_lobes(PdfsimNeighborInfo a, PdfsimNeighborInfo b, PdfsimVmf lobe_a,
                                                     PdfsimVmf lobe_b, PdfsimParams p)
{
    pdfsim_uint h = p.heuristic;
    if (h == PDFSIM_HEURISTIC_NONE) return 1.0f;
    if (h == PDFSIM_HEURISTIC_SIMILARITY) return pdfsim_comparison_acceptance(lobe_a, lobe_b, p);
    if (h == PDFSIM_HEURISTIC_HYBRID)
    {
        pdfsim_bool use_m = p.hybrid_count == PDFSIM_HYBRID_COUNT_RESERVOIR;
        pdfsim_float na = use_m ? a.reservoir_m : a.lobe.count;
        pdfsim_float nb = use_m ? b.reservoir_m : b.lobe.count;
        pdfsim_float c = pdfsim_hybrid_factor(na, nb, p.hybrid_count_scale);
        pdfsim_float s = c > 0.0f ? pdfsim_comparison_acceptance(lobe_a, lobe_b, p) : 0.0f;
        if (c >= 1.0f) return s;
        pdfsim_float g = pdfsim_accept_geometric(a.surface, b.surface, p.normal_threshold, p.depth_threshold);
        return pdfsim_accept_hybrid(g, s, c);
    }
    pdfsim_float geo = pdfsim_accept_geometric(a.surface, b.surface, p.normal_threshold, p.depth_threshold);
    if (h == PDFSIM_HEURISTIC_GEOMETRIC) return geo;
    if (h == PDFSIM_HEURISTIC_MATERIAL)
        return geo * pdfsim_accept_material(a.surface, b.surface, p.roughness_threshold, p.albedo_threshold);
    if (h == PDFSIM_HEURISTIC_LIN) return pdfsim_accept_lin(a.surface, b.surface, b.connection_length, p);
    return 1.0f;
}

// The acceptance weight of neighbour b for pixel a under p.heuristic: pdfsim_acceptance_with_lobes
// with the comparison lobes fitted here (the spatial pass fits its own pixel's lobe once instead).
PDFSIM_FUNC pdfsim_float pdfsim_acceptance(PdfsimNeighborInfo a, PdfsimNeighborInfo b, PdfsimParams p)
{
    PdfsimVmf la = pdfsim_vmf_uniform();
    PdfsimVmf lb = pdfsim_vmf_uniform();
    if (pdfsim_heuristic_uses_lobes(p))
    {
        la = pdfsim_comparison_lobe(a.lobe, p);
        lb = pdfsim_comparison_lobe(b.lobe, p);
    }
    return pdfsim_acceptance_with_lobes(a, b, la, lb, p);
}

#endif  // PDFSIM_HEURISTICS_H
