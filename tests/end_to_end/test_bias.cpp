// Bias of the resampling stages with visibility reuse ON, through the real stages on the CPU
// contact-shadow scene of integration_samples/cpu_frame (the estimator of test_end_to_end.cpp,
// the scene at 32 x 32 against its brute-force reference: double precision, 32 x 32 midpoint
// quadrature per light, with visibility).
//
// What is asserted (fixed seeds, so the results are deterministic):
//  - bias correction RAY_TRACED: PAIRWISE, PAIRWISE_SOFT and INV_M (which becomes 1/Z) are
//    unbiased within 4 standard errors, for EVERY heuristic, on the whole image and on the
//    contact-shadow pixels, with a final shadow ray (2 rpp) and without one (1 rpp: the stages
//    keep W = 0 for occluded samples, so trusting the reservoirs' visibility is exact);
//  - bias correction OFF with the pairwise modes: the image is darker by more than 4 standard
//    errors (the bias the correction removes, so the test has the power to see it);
//  - the rays the stages report (shadow_rays of the temporal and spatial results) are the rays
//    the bridge traced, and none without the correction.
// Every number is printed (ctest -V), so docs/math.md's table can be checked against it. Under
// ASan/UBSan or in unoptimized builds the frame counts are divided by 4.
#include "cpu_scene.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace pdfsim_cpu_scene;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_UNDEFINED__) || !defined(NDEBUG)
constexpr std::uint32_t kSlowdown = 4;
#else
constexpr std::uint32_t kSlowdown = 1;
#endif

struct World
{
    Scene scene;
    GBuffer gbuffer;
    Reference ref;
    explicit World(int size) : scene(make_scene(size, size)), gbuffer(build_gbuffer(scene)), ref(compute_reference(scene, gbuffer, 32))
    {
    }
};

const pdfsim::pdfsim_uint kAllHeuristics[] = {pdfsim::PDFSIM_HEURISTIC_NONE,      pdfsim::PDFSIM_HEURISTIC_GEOMETRIC,
                                              pdfsim::PDFSIM_HEURISTIC_MATERIAL,  pdfsim::PDFSIM_HEURISTIC_LIN,
                                              pdfsim::PDFSIM_HEURISTIC_SIMILARITY, pdfsim::PDFSIM_HEURISTIC_HYBRID};

double mask_mean(const std::vector<glm::dvec3>& img, const std::vector<std::uint8_t>& mask)
{
    double s = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < img.size(); ++i)
        if (mask[i])
        {
            s += luminance_d(img[i]);
            ++n;
        }
    return n ? s / double(n) : 0.0;
}

// Relative deviation and deviation in standard errors of independent samples x against r.
struct Dev
{
    double rel = 0.0, z = 0.0;
};
Dev deviation(const std::vector<double>& x, double r)
{
    double m = 0.0;
    for (double v : x) m += v;
    m /= double(x.size());
    double ss = 0.0;
    for (double v : x) ss += (v - m) * (v - m);
    const double se = x.size() > 1 ? std::sqrt(ss / double(x.size() - 1) / double(x.size())) : 0.0;
    Dev d;
    d.rel = r > 0.0 ? (m - r) / r : 0.0;
    d.z = se > 0.0 ? (m - r) / se : 0.0;
    return d;
}

struct Row
{
    Dev all2, contact2, all1, contact1;
    double correction_rays = 0.0;  // per pixel and frame
    bool rays_match = true;
};

// The estimator of test_end_to_end.cpp's temporal test: `runs` independent runs (seeds) of
// `frames` frames with temporal and spatial reuse; X_r = mean over the run's frames of the mean
// luminance over the pixel set; se from the spread of X_r over the runs. Visibility reuse ON.
// The lobe-based heuristics (SIMILARITY, HYBRID) use the wiring whose acceptance weights do not
// depend on the merged samples (independent estimator sample, last frame's lobes), as pairwise
// MIS's unbiasedness requires (docs/math.md s.9); `decorrelated = false` uses the SDK defaults.
Row measure(const World& w, pdfsim::pdfsim_uint h, pdfsim::pdfsim_uint norm, pdfsim::pdfsim_uint correction, std::uint32_t runs,
            std::uint32_t frames, std::uint32_t seed0, bool decorrelated = true)
{
    std::vector<double> a2, c2, a1, c1;
    Row row;
    double rays = 0.0;
    for (std::uint32_t s = 0; s < runs; ++s)
    {
        RunConfig cfg;
        cfg.params = scene_default_params(32);
        cfg.params.heuristic = h;
        cfg.params.normalization = norm;
        cfg.params.visibility_reuse = 1u;
        cfg.params.bias_correction = correction;
        if (decorrelated && pdfsim::pdfsim_heuristic_uses_lobes(cfg.params))
        {
            cfg.params.estimator_sample = pdfsim::PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT;
            cfg.spatial_uses_previous_lobes = true;
        }
        cfg.frames = frames;
        cfg.seed = seed0 + s;
        RunResult r = run_frames(w.scene, w.gbuffer, &w.ref, cfg);
        REQUIRE(r.nonfinite == 0u);
        a2.push_back(mask_mean(r.rpp2.mean, w.ref.all_mask));
        c2.push_back(mask_mean(r.rpp2.mean, w.ref.contact_mask));
        a1.push_back(mask_mean(r.rpp1.mean, w.ref.all_mask));
        c1.push_back(mask_mean(r.rpp1.mean, w.ref.contact_mask));
        rays += r.correction_rays_per_pixel / double(runs);
        const double counted = r.correction_rays_per_pixel * double(frames) * double(w.ref.all_count);
        if (std::abs(double(r.correction_rays_reported) - counted) > 0.5) row.rays_match = false;
    }
    const double ref_all = mask_mean(w.ref.radiance, w.ref.all_mask);
    const double ref_contact = mask_mean(w.ref.radiance, w.ref.contact_mask);
    row.all2 = deviation(a2, ref_all);
    row.contact2 = deviation(c2, ref_contact);
    row.all1 = deviation(a1, ref_all);
    row.contact1 = deviation(c1, ref_contact);
    row.correction_rays = rays;
    std::printf("  %-13s %-10s %-10s | 2 rpp all %+7.3f%% (%+5.2f se) contact %+7.3f%% (%+5.2f se) | 1 rpp all %+7.3f%% (%+5.2f se) "
                "contact %+7.3f%% (%+5.2f se) | %.2f correction rays/px\n",
                normalization_name(norm), heuristic_name(h),
                correction == pdfsim::PDFSIM_BIAS_CORRECTION_RAY_TRACED ? "ray_traced" : "off", 100.0 * row.all2.rel,
                row.all2.z, 100.0 * row.contact2.rel, row.contact2.z, 100.0 * row.all1.rel, row.all1.z, 100.0 * row.contact1.rel,
                row.contact1.z, row.correction_rays);
    std::fflush(stdout);
    return row;
}

double seconds_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("bias: with visibility reuse, bias correction RAY_TRACED is unbiased for every heuristic and normalization",
          "[e2e][bias][unbiased]")
{
    const auto t0 = std::chrono::steady_clock::now();
    const World w(32);
    REQUIRE(w.ref.contact_count >= 16u);
    const std::uint32_t runs = kSlowdown > 1 ? 8u : 16u;
    const std::uint32_t frames = kSlowdown > 1 ? 4u : 8u;
    std::printf("bias correction ray_traced, visibility reuse on: 32x32, %u runs x %u frames, temporal + spatial\n", runs, frames);
    std::uint32_t seed = 9000u;
    for (pdfsim::pdfsim_uint norm : {pdfsim::PDFSIM_NORMALIZATION_PAIRWISE, pdfsim::PDFSIM_NORMALIZATION_PAIRWISE_SOFT,
                                     pdfsim::PDFSIM_NORMALIZATION_INV_M})
        for (pdfsim::pdfsim_uint h : kAllHeuristics)
        {
            Row r = measure(w, h, norm, pdfsim::PDFSIM_BIAS_CORRECTION_RAY_TRACED, runs, frames, seed);
            seed += runs;
            INFO(normalization_name(norm) << " / " << heuristic_name(h) << ", ray_traced");
            CHECK(std::abs(r.all2.z) < 4.0);
            CHECK(std::abs(r.contact2.z) < 4.0);
            CHECK(std::abs(r.all1.z) < 4.0);
            CHECK(std::abs(r.contact1.z) < 4.0);
            CHECK(r.rays_match);
            CHECK(r.correction_rays > 0.0);
            CHECK(r.correction_rays <= 2.0 + double(pdfsim::pdfsim_params_default().spatial_samples) + 1.0);
        }
    std::printf("  (%.2f s)\n", seconds_since(t0));
}

TEST_CASE("bias: with visibility reuse and no bias correction, the pairwise modes darken the image", "[e2e][bias]")
{
    const auto t0 = std::chrono::steady_clock::now();
    const World w(32);
    const std::uint32_t runs = kSlowdown > 1 ? 8u : 16u;
    const std::uint32_t frames = kSlowdown > 1 ? 4u : 8u;
    std::printf("bias correction off, visibility reuse on: 32x32, %u runs x %u frames\n", runs, frames);
    std::uint32_t seed = 9500u;
    for (pdfsim::pdfsim_uint norm : {pdfsim::PDFSIM_NORMALIZATION_PAIRWISE, pdfsim::PDFSIM_NORMALIZATION_PAIRWISE_SOFT})
        for (pdfsim::pdfsim_uint h : {pdfsim::PDFSIM_HEURISTIC_NONE, pdfsim::PDFSIM_HEURISTIC_GEOMETRIC})
        {
            Row r = measure(w, h, norm, pdfsim::PDFSIM_BIAS_CORRECTION_OFF, runs, frames, seed);
            seed += runs;
            INFO(normalization_name(norm) << " / " << heuristic_name(h) << ", off");
            CHECK(r.all2.z < -4.0);
            CHECK(r.rays_match);
            CHECK(r.correction_rays == 0.0);
        }
    // The SDK-default wiring of the lobe heuristics (shared estimator sample, this frame's lobes)
    // with the correction: printed, not asserted (the acceptance weights then depend on the
    // merged samples; docs/math.md s.9).
    for (pdfsim::pdfsim_uint h : {pdfsim::PDFSIM_HEURISTIC_SIMILARITY, pdfsim::PDFSIM_HEURISTIC_HYBRID})
        measure(w, h, pdfsim::PDFSIM_NORMALIZATION_PAIRWISE_SOFT, pdfsim::PDFSIM_BIAS_CORRECTION_RAY_TRACED, runs, frames, seed,
                false);
    std::printf("  (%.2f s)\n", seconds_since(t0));
}
