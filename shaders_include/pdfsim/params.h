// pdfsim/params.h - the one definition of the structs that cross the host/shader boundary.
//
// Layout rules (why): every member is a 32-bit scalar or a uint vector of 2/4 components,
// so std140, std430, HLSL constant/structured buffers and C++ agree byte for byte with no
// padding rules involved. include/pdfsim/pdfsim.hpp checks sizes and offsets with
// static_assert and tests/gpu_parity reads a PdfsimParams back on the GPU field by field.
// PdfsimParams is 128 bytes: exactly the push-constant minimum of Vulkan (no field may be added
// without removing one; the last free slot became history_rise_ratio, in the place of the
// occlusion decay it replaced, docs/math.md s.7).
#ifndef PDFSIM_PARAMS_H
#define PDFSIM_PARAMS_H
#include "platform.h"

// PdfsimParams.heuristic: which rejection heuristic the spatial pass uses.
PDFSIM_CONST pdfsim_uint PDFSIM_HEURISTIC_NONE = 0u;        // accept every neighbour
PDFSIM_CONST pdfsim_uint PDFSIM_HEURISTIC_GEOMETRIC = 1u;   // normal and depth [Bitterli 2020, RTXDI]
PDFSIM_CONST pdfsim_uint PDFSIM_HEURISTIC_MATERIAL = 2u;    // geometric and material [RTXDI sample]
PDFSIM_CONST pdfsim_uint PDFSIM_HEURISTIC_LIN = 3u;         // geometric, roughness and edge length [Lin 2022]
PDFSIM_CONST pdfsim_uint PDFSIM_HEURISTIC_SIMILARITY = 4u;  // vMF PDF similarity only [Tokuyoshi 2023]
PDFSIM_CONST pdfsim_uint PDFSIM_HEURISTIC_HYBRID = 5u;      // similarity blended with geometric by count

// PdfsimParams.normalization: how the spatial and temporal merges weight their inputs.
PDFSIM_CONST pdfsim_uint PDFSIM_NORMALIZATION_INV_M = 0u;          // 1/M, biased (the talk's setting)
PDFSIM_CONST pdfsim_uint PDFSIM_NORMALIZATION_PAIRWISE = 1u;       // pairwise MIS, neighbour kept iff acceptance >= 0.5
                                                                   // (PDFSIM_PAIRWISE_KEEP_THRESHOLD)
PDFSIM_CONST pdfsim_uint PDFSIM_NORMALIZATION_PAIRWISE_SOFT = 2u;  // pairwise MIS, acceptance scales confidence
// Both pairwise modes are unbiased only when (a) the acceptance weights do not depend on the merged
// samples and (b) the MIS weights see the same visibility as the reservoirs: with visibility_reuse = 0,
// or with bias_correction = PDFSIM_BIAS_CORRECTION_RAY_TRACED. With visibility reuse on and no bias
// correction an occluded sample has W = 0 while the weights count it as reachable: the image darkens
// (measured -3.5 % image, -22 % contact shadow on the CPU scene; docs/math.md s.9).

// PdfsimParams.bias_correction: what the MIS weights of the temporal and spatial merges know about
// visibility [the modes are named after RTXDI's ReSTIR DI bias-correction modes].
PDFSIM_CONST pdfsim_uint PDFSIM_BIAS_CORRECTION_OFF = 0u;         // weights use p^ without visibility (no extra rays)
PDFSIM_CONST pdfsim_uint PDFSIM_BIAS_CORRECTION_RAY_TRACED = 1u;  // with visibility reuse on, weights use p^ V, V from
                                                                  // pdfsim_bridge_visible_conservative (extra rays per
                                                                  // pixel: temporal <= 2, spatial <= spatial_samples + 1)

// PdfsimParams.visibility_reuse: what the shadow rays of visibility reuse test [Bitterli 2020].
PDFSIM_CONST pdfsim_uint PDFSIM_VISIBILITY_REUSE_OFF = 0u;   // no test: occluded samples keep their weight
PDFSIM_CONST pdfsim_uint PDFSIM_VISIBILITY_REUSE_ON = 1u;    // the initial sample: occluded, W = 0 (the talk's)
// DARK_HISTORY (the default) adds the dark-history test of pdfsim_temporal_merge under the lobe heuristics;
// DARK_HISTORY_ALL under every heuristic, for comparison (measured worse for the geometric test, docs/math.md s.7).
PDFSIM_CONST pdfsim_uint PDFSIM_VISIBILITY_REUSE_DARK_HISTORY = 2u;      // ON + the dark-history test (SIMILARITY, HYBRID)
PDFSIM_CONST pdfsim_uint PDFSIM_VISIBILITY_REUSE_DARK_HISTORY_ALL = 3u;  // ON + the dark-history test (every heuristic)

// PdfsimParams.acceptance: how a similarity S becomes an acceptance weight.
PDFSIM_CONST pdfsim_uint PDFSIM_ACCEPTANCE_SOFT = 0u;  // weight S^beta
PDFSIM_CONST pdfsim_uint PDFSIM_ACCEPTANCE_HARD = 1u;  // 1 if S^beta > hard_threshold else 0

// PdfsimParams.hybrid_count: which accumulated count n drives the hybrid blend.
PDFSIM_CONST pdfsim_uint PDFSIM_HYBRID_COUNT_LOBE = 0u;       // the estimator's own frame count
PDFSIM_CONST pdfsim_uint PDFSIM_HYBRID_COUNT_RESERVOIR = 1u;  // the reservoir's confidence M

// PdfsimParams.estimator_sample: which sample feeds the mean-direction estimator.
PDFSIM_CONST pdfsim_uint PDFSIM_ESTIMATOR_SAMPLE_SHARED = 0u;       // the lighting's initial sample (no extra ray, correlated)
PDFSIM_CONST pdfsim_uint PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT = 1u;  // own selection from the same candidates (similarity stream)

// Upper bounds of the shader loops (the loops are bounded by these constants, then by the
// runtime counts, so no loop is unbounded on the GPU).
PDFSIM_CONST pdfsim_uint PDFSIM_MAX_INITIAL_CANDIDATES = 64u;
PDFSIM_CONST pdfsim_uint PDFSIM_MAX_SPATIAL_SAMPLES = 16u;
PDFSIM_CONST pdfsim_uint PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS = 2u;  // pixels: at most 1 + 24 previous surfaces per pixel

// Every tunable of the method. Units, defaults and sources are in docs/api.md and in the
// comments (the bracketed source tags, [RTXDI], [2nd-hand], [design model] ..., are explained
// in docs/sources.md); pdfsim_params_default() returns the defaults.
struct PdfsimParams
{
    pdfsim_uint heuristic;          // PDFSIM_HEURISTIC_*; default HYBRID
    pdfsim_uint normalization;      // PDFSIM_NORMALIZATION_*; default INV_M (the talk's setting)
    pdfsim_uint acceptance;         // PDFSIM_ACCEPTANCE_*; default SOFT ([design model]: hard was noisier)
    pdfsim_uint hybrid_count;       // PDFSIM_HYBRID_COUNT_*; default LOBE ([design model]; docs/math.md s.8)

    pdfsim_float normal_threshold;  // cosine; accept when dot(n_a, n_b) >= it; 0.5 [RTXDI 3.0, Falcor]. These two are
                                    // the spatial heuristics'; the temporal test has its own (temporal_*_threshold)
    pdfsim_float depth_threshold;   // relative; accept when |d_a - d_b| <= it * max(d_a, d_b); 0.1 [RTXDI];
                                    // 0 turns the depth test off (as RTXDI reads a threshold <= 0)
    pdfsim_float roughness_threshold;  // relative roughness difference allowed; 0.5 [RTXDI sample]
    pdfsim_float albedo_threshold;  // absolute luminance difference allowed; 0.25 [RTXDI sample]

    pdfsim_float lin_min_roughness; // linear roughness both surfaces must exceed; 0.2 [ReSTIR PT]
    pdfsim_float lin_min_distance;  // scene units; shortest connection to the light sample; 0.1 [ReSTIR PT]
    pdfsim_float vmf_alpha;         // sharpness of the smoothing lobe; 100 [2nd-hand]; <= 0 turns smoothing off
    pdfsim_float vmf_beta;          // exponent on the similarity; 30 [design model; 2nd-hand says 10]

    pdfsim_float hard_threshold;    // S^beta threshold in HARD mode; 0.5 [design model]
    pdfsim_uint large_sharpness_approx;  // 1: spherical-Gaussian form of S [Iwasaki 2012]; default 0 (exact, docs/math.md s.4)
    pdfsim_float hybrid_count_scale;  // N0 in c = clamp((min(n_a, n_b) - 1) / N0, 0, 1), in frames (LOBE) or
                                      // candidates (RESERVOIR); 4 [measured here with history_cap 4: cold start
                                      // in 7 frames instead of 22, docs/results.md "Shorter histories"; the talk's
                                      // 20 (2nd-hand, stated for M) is the comparison mode]
    pdfsim_float estimator_cap;     // history count cap of the estimator, frames; 20 [2nd-hand]; 1..30.75 (packed count <= 31.75)

    pdfsim_float moving_light_lambda;  // lambda in exp(lambda (dot - 1)); 1000 [2nd-hand]; 0 turns it off
    pdfsim_float history_cap;       // temporal M cap, in units of the current M; 4 [measured here: with visibility
                                    // reuse a light sample that leaked into a pixel stays for about this many frames;
                                    // 4 instead of RTXDI's 20 lowers SMAPE 12-33 % on the moving sample scenes and 14 %
                                    // for geometric on the static one (where the similarity alone is level) and settles
                                    // a cold start sooner, docs/results.md "Shorter histories"; RTXDI's 20 is the
                                    // comparison mode]
    pdfsim_uint initial_candidates; // RIS candidates per pixel, 1..PDFSIM_MAX_INITIAL_CANDIDATES; 32 [chosen here;
                                    // Bitterli 2020 used 32]
    pdfsim_uint spatial_samples;    // neighbours per pixel, 0..PDFSIM_MAX_SPATIAL_SAMPLES; 4 [the talk's 5 rpp
                                    // mode: 4 neighbours + own sample, docs/sources.md]

    pdfsim_float spatial_radius;    // pixels; 30 [RTXDI 3.0 default 32, Falcor 30], a value for 1080p: the
                                    // geometric tests' leak follows the radius's share of the image, so scale it
                                    // with the lighting's width (docs/results.md "The spatial radius")
    pdfsim_uint visibility_reuse;   // PDFSIM_VISIBILITY_REUSE_*; default DARK_HISTORY. Not OFF: shadow-test the
                                    // initial sample and zero W when occluded [Bitterli 2020]; biases the pairwise
                                    // modes unless bias_correction = RAY_TRACED. DARK_HISTORY adds the dark-history
                                    // test (pdfsim_temporal_merge): where the pixel's lobe has seen no light and this
                                    // frame's estimator sample was occluded, the history's sample is shadow-tested
                                    // and dropped (W = 0) when occluded, so a lit sample that reuse let into a dark
                                    // pixel does not stay there for the history's length; at most one ray per pixel
                                    // (0.004 per pixel on the detail scene) [chosen here; measured, docs/math.md s.7]
    pdfsim_uint estimator_sample;   // PDFSIM_ESTIMATOR_SAMPLE_*; default SHARED (no extra ray [talk]; measured in docs/math.md s.7)
    pdfsim_uint frame_index;        // increments every frame; seeds the random streams

    pdfsim_uint viewport_width;     // pixels; neighbours outside the viewport are skipped
    pdfsim_uint viewport_height;    // pixels
    pdfsim_uint bias_correction;    // PDFSIM_BIAS_CORRECTION_*; default OFF (no extra rays; the 1/M default is biased
                                    // anyway); RAY_TRACED makes the pairwise modes unbiased with visibility reuse
    pdfsim_uint temporal_search_radius;  // pixels, 0..PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS; default 1. When the
                                    // reprojected pixel fails the temporal test, the (2r+1)^2 - 1 pixels around it
                                    // are tried ring by ring until one passes (0: no search). 1 covers what RTXDI's
                                    // 8 extra tries at int((u - 0.5) * 4) in {-1, 0, 1} reach [RTXDI DI temporal pass]

    pdfsim_float temporal_normal_threshold;  // cosine; the temporal test accepts a previous surface when
                                    // dot(n, n_prev) >= it; 0.5 [RTXDI ReSTIR DI temporal default]
    pdfsim_float temporal_depth_threshold;   // relative; accept when |d_expected - d_prev| <= it * max(both), with
                                    // d_expected = linear depth + motion.z (pdfsim_bridge_motion_vector); <= 0 turns
                                    // the depth test off (pdfsim_accept_geometric); 0.1 [RTXDI temporal default]
    pdfsim_float visibility_change_factor;  // in [0, 1]; default 1 (off: the talk's behaviour, no extra ray). With
                                    // visibility reuse on, where the pixel's lobe has seen light but this frame's
                                    // estimator sample was occluded, the merged history's light sample (visible for
                                    // the previous frame: W > 0) is shadow-tested at the current surface; occluded
                                    // there, the pixel's visibility changed: the lobe history (count and weight sum)
                                    // is scaled by it before this frame's update, so the hybrid's blend falls back to
                                    // the geometric test; 0 restarts the lobe (uniform, count 1 after the update,
                                    // c = 0). At most one shadow ray per pixel (0.01 to 0.10 per pixel measured on the
                                    // sample's scenes), none extra when bias correction already traced it. At the
                                    // talk's radius share 0 wins on moving occluders and glossy camera motion and
                                    // loses where penumbrae are dense (docs/integration.md "Tuning the temporal
                                    // options") [design model; measured on the sample, docs/math.md s.7,
                                    // docs/results.md "Stability where the methods fail"]
    pdfsim_float history_rise_ratio;  // r >= 1, or 0 (off: the talk's behaviour); default 2. With visibility reuse,
                                    // 1/M and bias correction off: where this frame's sample contributes p^(y) W at the
                                    // pixel more than r times the history's sample (its p^ at the current surface
                                    // times its W), the history's M is capped at r * max(current M, 1) for this merge
                                    // (a tighter history_cap). A pixel an occluder just uncovered holds a history
                                    // its occluded frames darkened (visibility reuse gives them W = 0); the cap lets
                                    // its visible samples replace it within a few frames instead of about
                                    // history_cap. No ray; no effect at r >= history_cap. Values below 1 or not
                                    // finite turn it off; the unbiased modes (pairwise, bias correction) ignore
                                    // it. Its cost: some brightening of static penumbrae (at the talk's radius
                                    // share 1-2 % more SMAPE on static scenes and bright 2 rpp contact shadows; 3,
                                    // or 0, for mostly static content: docs/integration.md "Tuning the temporal
                                    // options"). Measured on the sample and the CPU scene, docs/math.md s.7
                                    // "History rise" and s.10 [chosen here]
};

// One reservoir as stored per pixel: 16 bytes (see reservoir.h for the bit layout).
struct PdfsimPackedReservoir
{
    pdfsim_uint4 data;
};

// One mean-direction estimator state as stored per pixel: 4 bytes (see direction_estimator.h;
// pack and unpack with pdfsim_lobe_state_pack/unpack, never read the bits directly).
struct PdfsimPackedLobeState
{
    pdfsim_uint data;
};

// The same state in the 8-byte layout (finer axis, weight sum kept): pdfsim_lobe_state_pack8/unpack8.
struct PdfsimPackedLobeState8
{
    pdfsim_uint2 data;
};

// The documented defaults of every PdfsimParams field (see the struct's comments for sources).
// viewport_width/height and frame_index are 0: the engine sets them every frame.
PDFSIM_FUNC PdfsimParams pdfsim_params_default()
{
    PdfsimParams p;
    p.heuristic = PDFSIM_HEURISTIC_HYBRID;
    p.normalization = PDFSIM_NORMALIZATION_INV_M;
    p.acceptance = PDFSIM_ACCEPTANCE_SOFT;
    p.hybrid_count = PDFSIM_HYBRID_COUNT_LOBE;
    p.normal_threshold = 0.5f;
    p.depth_threshold = 0.1f;
    p.roughness_threshold = 0.5f;
    p.albedo_threshold = 0.25f;
    p.lin_min_roughness = 0.2f;
    p.lin_min_distance = 0.1f;
    p.vmf_alpha = 100.0f;
    p.vmf_beta = 30.0f;
    p.hard_threshold = 0.5f;
    p.large_sharpness_approx = 0u;
    p.hybrid_count_scale = 4.0f;
    p.estimator_cap = 20.0f;
    p.moving_light_lambda = 1000.0f;
    p.history_cap = 4.0f;
    p.initial_candidates = 32u;
    p.spatial_samples = 4u;
    p.spatial_radius = 30.0f;
    p.visibility_reuse = PDFSIM_VISIBILITY_REUSE_DARK_HISTORY;
    p.estimator_sample = PDFSIM_ESTIMATOR_SAMPLE_SHARED;
    p.frame_index = 0u;
    p.viewport_width = 0u;
    p.viewport_height = 0u;
    p.bias_correction = PDFSIM_BIAS_CORRECTION_OFF;
    p.temporal_search_radius = 1u;
    p.temporal_normal_threshold = 0.5f;
    p.temporal_depth_threshold = 0.1f;
    p.visibility_change_factor = 1.0f;
    p.history_rise_ratio = 2.0f;
    return p;
}

// True when the merges put visibility into their MIS weights: p.bias_correction is RAY_TRACED and
// visibility reuse is on (without visibility reuse no reservoir zeroes occluded samples, so the
// unshadowed targets are already the right weights and no ray is needed).
PDFSIM_FUNC pdfsim_bool pdfsim_bias_correction_active(PdfsimParams p)
{
    return p.bias_correction == PDFSIM_BIAS_CORRECTION_RAY_TRACED && p.visibility_reuse != 0u;
}

#endif  // PDFSIM_PARAMS_H
