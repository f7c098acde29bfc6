// pdfsim::validate_params (include/pdfsim/host.hpp) against adversarial parameter blocks: the
// defaults pass, every field set to a value outside its documented range gives a message, and
// any block it accepts is inside every documented range.
#include "adv_common.hpp"

#include <pdfsim/host.hpp>

#include <functional>

using namespace pdfsim;
using adv::hx;
using adv::Failures;

namespace {

struct Bad
{
    const char* field;
    std::function<void(PdfsimParams&)> set;
    const char* value;
};

// The defaults with a viewport: pdfsim_params_default() leaves it 0, which validate_params
// rejects by itself (tests/host), so a block without one would be rejected for the wrong reason.
PdfsimParams valid_defaults()
{
    PdfsimParams p = pdfsim_params_default();
    p.viewport_width = 1920u;
    p.viewport_height = 1080u;
    return p;
}

void expect_rejected(const std::vector<Bad>& bad)
{
    for (const Bad& b : bad)
    {
        PdfsimParams p = valid_defaults();
        b.set(p);
        std::string msg = validate_params(p);
        INFO("field " << b.field << " = " << b.value << ": validate_params returned \"" << msg << "\"");
        CHECK(!msg.empty());
    }
}

#define ADV_BAD_F(field, v) Bad{#field, [](PdfsimParams& p) { p.field = adv::bitsf(v); }, #v}
#define ADV_BAD_U(field, v) Bad{#field, [](PdfsimParams& p) { p.field = (v); }, #v}

// Every non-finite bit pattern class: quiet NaN, signalling NaN, negative NaN, +Inf, -Inf.
#define ADV_NONFINITE(field)                                                                         \
    ADV_BAD_F(field, 0x7fc00000u), ADV_BAD_F(field, 0x7f800001u), ADV_BAD_F(field, 0xffc00000u),     \
        ADV_BAD_F(field, 0x7f800000u), ADV_BAD_F(field, 0xff800000u)

// The documented ranges (params.h comments, host.hpp, docs/api.md), as a predicate.
bool documented_valid(const PdfsimParams& p)
{
    auto fin = [](float x) { return std::isfinite(x); };
    return p.heuristic <= PDFSIM_HEURISTIC_HYBRID && p.normalization <= PDFSIM_NORMALIZATION_PAIRWISE_SOFT &&
           p.acceptance <= PDFSIM_ACCEPTANCE_HARD && p.hybrid_count <= PDFSIM_HYBRID_COUNT_RESERVOIR && fin(p.normal_threshold) &&
           p.normal_threshold >= -1.0f && p.normal_threshold <= 1.0f && fin(p.depth_threshold) && p.depth_threshold >= 0.0f &&
           fin(p.vmf_beta) && p.vmf_beta >= 0.0f && fin(p.vmf_alpha) && fin(p.estimator_cap) && p.estimator_cap >= 1.0f &&
           p.estimator_cap <= PDFSIM_LOBE_MAX_COUNT - 1.0f && fin(p.history_cap) && p.history_cap >= 0.0f &&
           p.initial_candidates >= 1u && p.initial_candidates <= PDFSIM_MAX_INITIAL_CANDIDATES &&
           p.spatial_samples <= PDFSIM_MAX_SPATIAL_SAMPLES && fin(p.spatial_radius) && p.spatial_radius >= 1.0f &&
           p.estimator_sample <= PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT && p.visibility_reuse <= PDFSIM_VISIBILITY_REUSE_DARK_HISTORY_ALL &&
           p.temporal_search_radius <= PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS && fin(p.temporal_normal_threshold) &&
           p.temporal_normal_threshold >= -1.0f && p.temporal_normal_threshold <= 1.0f && fin(p.temporal_depth_threshold) &&
           fin(p.visibility_change_factor) && p.visibility_change_factor >= 0.0f && p.visibility_change_factor <= 1.0f &&
           fin(p.history_rise_ratio) && (p.history_rise_ratio == 0.0f || p.history_rise_ratio >= 1.0f);
}

}  // namespace

TEST_CASE("adversarial: validate_params accepts the defaults and in-range variations", "[adversarial][host]")
{
    CHECK(validate_params(valid_defaults()).empty());
    adv::Rng rng(0xad0401);
    Failures f("validate_params (in-range blocks)");
    const std::uint64_t n = adv::count(1000000) / 10;
    for (std::uint64_t i = 0; i < n; ++i)
    {
        ++f.inputs;
        PdfsimParams p = pdfsim_params_default();
        p.heuristic = rng.below(6);
        p.normalization = rng.below(3);
        p.acceptance = rng.below(2);
        p.hybrid_count = rng.below(2);
        p.normal_threshold = float(2.0 * rng.uniform() - 1.0);
        p.depth_threshold = float(rng.uniform());
        p.vmf_alpha = float(1000.0 * rng.uniform());
        p.vmf_beta = float(100.0 * rng.uniform());
        p.estimator_cap = float(1.0 + 29.75 * rng.uniform());
        p.history_cap = float(100.0 * rng.uniform());
        p.initial_candidates = 1u + rng.below(64);
        p.spatial_samples = rng.below(17);
        p.spatial_radius = float(1.0 + 100.0 * rng.uniform());
        p.estimator_sample = rng.below(2);
        p.temporal_search_radius = rng.below(PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS + 1u);
        p.temporal_normal_threshold = float(2.0 * rng.uniform() - 1.0);
        p.temporal_depth_threshold = float(2.0 * rng.uniform() - 0.5);
        p.visibility_change_factor = float(rng.uniform());
        p.history_rise_ratio = rng.coin(0.25) ? 0.0f : float(1.0 + 4.0 * rng.uniform());
        p.frame_index = rng.u32();
        p.viewport_width = rng.u32();
        p.viewport_height = rng.u32();
        std::string msg = validate_params(p);
        ADV_EXPECT(f, msg.empty(), hx(p) + " message: " + msg);
    }
    f.report();
}

TEST_CASE("adversarial: validate_params rejects out-of-range enum, count and ranged fields", "[adversarial][host]")
{
    expect_rejected({
        ADV_BAD_U(heuristic, 6u), ADV_BAD_U(heuristic, 0xffffffffu),
        ADV_BAD_U(normalization, 3u), ADV_BAD_U(normalization, 0xffffffffu),
        ADV_BAD_U(acceptance, 2u), ADV_BAD_U(acceptance, 0xffffffffu),
        ADV_BAD_U(hybrid_count, 2u), ADV_BAD_U(hybrid_count, 0xffffffffu),
        ADV_BAD_U(estimator_sample, 2u), ADV_BAD_U(estimator_sample, 0xffffffffu),
        ADV_BAD_U(initial_candidates, 0u), ADV_BAD_U(initial_candidates, 65u), ADV_BAD_U(initial_candidates, 0xffffffffu),
        ADV_BAD_U(spatial_samples, 17u), ADV_BAD_U(spatial_samples, 0xffffffffu),
        ADV_BAD_F(normal_threshold, 0x3fc00000u /* 1.5 */), ADV_BAD_F(normal_threshold, 0xbf800001u /* -1 - ulp */),
        ADV_BAD_F(depth_threshold, 0xbdcccccdu /* -0.1 */), ADV_BAD_F(depth_threshold, 0xff7fffffu /* -FLT_MAX */),
        ADV_BAD_F(vmf_beta, 0xbf800000u /* -1 */),
        ADV_BAD_F(estimator_cap, 0x3f000000u /* 0.5 */), ADV_BAD_F(estimator_cap, 0x41f80000u /* 31 */),
        ADV_BAD_F(estimator_cap, 0x42700000u /* 60 */), ADV_BAD_F(estimator_cap, 0x00000000u /* 0 */),
        ADV_BAD_F(history_cap, 0xbf800000u /* -1 */),
        ADV_BAD_F(spatial_radius, 0x3f000000u /* 0.5 */), ADV_BAD_F(spatial_radius, 0x80000000u /* -0 */),
        ADV_BAD_U(temporal_search_radius, 3u), ADV_BAD_U(temporal_search_radius, 0xffffffffu),
        ADV_BAD_F(temporal_normal_threshold, 0x3fc00000u /* 1.5 */), ADV_BAD_F(temporal_normal_threshold, 0xbf800001u /* -1 - ulp */),
        ADV_BAD_F(visibility_change_factor, 0x3f800001u /* 1 + ulp */), ADV_BAD_F(visibility_change_factor, 0xbf800000u /* -1 */),
        ADV_BAD_F(history_rise_ratio, 0x3f7fffffu /* 1 - ulp */), ADV_BAD_F(history_rise_ratio, 0x80000001u /* -denormal */),
        ADV_BAD_F(history_rise_ratio, 0xbf800000u /* -1 */),
    });
}

TEST_CASE("adversarial: validate_params rejects NaN and Inf in every float field", "[adversarial][host]")
{
    expect_rejected({
        ADV_NONFINITE(normal_threshold), ADV_NONFINITE(depth_threshold), ADV_NONFINITE(roughness_threshold),
        ADV_NONFINITE(albedo_threshold), ADV_NONFINITE(lin_min_roughness), ADV_NONFINITE(lin_min_distance),
        ADV_NONFINITE(vmf_alpha), ADV_NONFINITE(vmf_beta), ADV_NONFINITE(hard_threshold),
        ADV_NONFINITE(hybrid_count_scale), ADV_NONFINITE(estimator_cap), ADV_NONFINITE(moving_light_lambda),
        ADV_NONFINITE(history_cap), ADV_NONFINITE(spatial_radius), ADV_NONFINITE(temporal_normal_threshold),
        ADV_NONFINITE(temporal_depth_threshold), ADV_NONFINITE(visibility_change_factor), ADV_NONFINITE(history_rise_ratio),
    });
}

// docs/api.md documents large_sharpness_approx and bias_correction as 0/1, visibility_reuse as 0..3.
TEST_CASE("adversarial: validate_params rejects 0/1 fields outside {0, 1}", "[adversarial][host]")
{
    expect_rejected({
        ADV_BAD_U(large_sharpness_approx, 2u), ADV_BAD_U(large_sharpness_approx, 0xffffffffu),
        ADV_BAD_U(visibility_reuse, 4u), ADV_BAD_U(visibility_reuse, 0xffffffffu),
        ADV_BAD_U(bias_correction, 2u), ADV_BAD_U(bias_correction, 0xffffffffu),
    });
}

// Random blocks: validate_params never throws and never accepts a block outside the ranges
// it documents itself.
TEST_CASE("adversarial: validate_params on garbage blocks", "[adversarial][host]")
{
    adv::Rng rng(0xad0402);
    Failures f("validate_params (garbage blocks)");
    const std::uint64_t n = adv::count(1000000);
    std::uint64_t accepted = 0;
    for (std::uint64_t i = 0; i < n; ++i)
    {
        ++f.inputs;
        PdfsimParams p = adv::adversarial_params(rng);
        std::string msg = validate_params(p);
        if (msg.empty()) ++accepted;
        ADV_EXPECT(f, !msg.empty() || documented_valid(p), "accepted " + hx(p));
    }
    std::printf("[adversarial] validate_params accepted %llu of %llu adversarial blocks\n", (unsigned long long)accepted,
                (unsigned long long)n);
    f.report();
}
