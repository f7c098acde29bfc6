// End-to-end tests: the three pdfsim stages run through a C++ bridge on the synthetic scene of
// integration_samples/cpu_frame/cpu_scene.hpp and are measured against its brute-force
// reference (double precision, 32 x 32 midpoint quadrature per light, with visibility).
//
// Every number the tests measure is printed (run the test binary, or ctest -V), so the tables
// in the report can be regenerated. Under ASan/UBSan (Debug) the grids and frame counts are
// reduced where stated, so the suite still finishes in minutes.
#include "cpu_scene.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace pdfsim_cpu_scene;

// Work is divided by kSlowdown under ASan/UBSan or in unoptimized (Debug) builds, where the
// same loops run 20-50x slower; optimized builds run the full counts.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_UNDEFINED__) || !defined(NDEBUG)
constexpr std::uint32_t kSlowdown = 4;
#else
constexpr std::uint32_t kSlowdown = 1;
#endif
std::uint32_t scaled(std::uint32_t n) { return std::max<std::uint32_t>(n / kSlowdown, 8u); }

struct World
{
    Scene scene;
    GBuffer gbuffer;
    Reference ref;
    explicit World(int size, int quadrature = 32)
        : scene(make_scene(size, size)), gbuffer(build_gbuffer(scene)), ref(compute_reference(scene, gbuffer, quadrature))
    {
    }
};

const pdfsim::pdfsim_uint kAllHeuristics[] = {pdfsim::PDFSIM_HEURISTIC_NONE,      pdfsim::PDFSIM_HEURISTIC_GEOMETRIC,
                                              pdfsim::PDFSIM_HEURISTIC_MATERIAL,  pdfsim::PDFSIM_HEURISTIC_LIN,
                                              pdfsim::PDFSIM_HEURISTIC_SIMILARITY, pdfsim::PDFSIM_HEURISTIC_HYBRID};
const pdfsim::pdfsim_uint kAllNormalizations[] = {pdfsim::PDFSIM_NORMALIZATION_INV_M, pdfsim::PDFSIM_NORMALIZATION_PAIRWISE,
                                                  pdfsim::PDFSIM_NORMALIZATION_PAIRWISE_SOFT};

double mask_mean_luminance(const std::vector<glm::dvec3>& img, const std::vector<std::uint8_t>& mask)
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

bool image_finite(const std::vector<glm::vec3>& img)
{
    for (const glm::vec3& v : img)
        if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z))) return false;
    return true;
}

// Mean and standard error of independent samples.
struct MeanSe
{
    double mean = 0.0, se = 0.0;
};
MeanSe mean_se(const std::vector<double>& x)
{
    MeanSe r;
    if (x.empty()) return r;
    for (double v : x) r.mean += v;
    r.mean /= double(x.size());
    if (x.size() < 2) return r;
    double ss = 0.0;
    for (double v : x) ss += (v - r.mean) * (v - r.mean);
    r.se = std::sqrt(ss / double(x.size() - 1) / double(x.size()));
    return r;
}

// One row of an unbiasedness table: the estimate's relative deviation from the reference and
// the deviation in standard errors, for all pixels and for the contact-shadow pixels.
struct BiasRow
{
    std::string name;
    double rel_all = 0.0, z_all = 0.0, rel_contact = 0.0, z_contact = 0.0;
};
BiasRow bias_row(const std::string& name, const std::vector<double>& all, const std::vector<double>& contact,
                 const Reference& ref)
{
    const double ref_all = mask_mean_luminance(ref.radiance, ref.all_mask);
    const double ref_contact = mask_mean_luminance(ref.radiance, ref.contact_mask);
    MeanSe a = mean_se(all), c = mean_se(contact);
    BiasRow r;
    r.name = name;
    r.rel_all = (a.mean - ref_all) / ref_all;
    r.z_all = a.se > 0.0 ? (a.mean - ref_all) / a.se : 0.0;
    r.rel_contact = (c.mean - ref_contact) / ref_contact;
    r.z_contact = c.se > 0.0 ? (c.mean - ref_contact) / c.se : 0.0;
    std::printf("  %-34s all: %+8.4f%% (%+6.2f se)   contact: %+8.4f%% (%+6.2f se)\n", name.c_str(), 100.0 * r.rel_all,
                r.z_all, 100.0 * r.rel_contact, r.z_contact);
    std::fflush(stdout);
    return r;
}

std::string config_name(pdfsim::pdfsim_uint h, pdfsim::pdfsim_uint norm)
{
    return std::string(normalization_name(norm)) + " / " + heuristic_name(h);
}

bool deterministic_acceptance(pdfsim::pdfsim_uint h)
{
    // NONE, GEOMETRIC and MATERIAL depend on the G-buffer only. LIN also reads the neighbour's
    // connection length, but every light here is farther than lin_min_distance (0.1) from every
    // surface, so it reduces to GEOMETRIC. SIMILARITY and HYBRID read the lobes, which contain
    // estimator samples drawn from the same candidates as the reservoirs being merged.
    return h != pdfsim::PDFSIM_HEURISTIC_SIMILARITY && h != pdfsim::PDFSIM_HEURISTIC_HYBRID;
}

double seconds_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("e2e: every heuristic and normalization runs initial + temporal + spatial resampling with finite outputs",
          "[e2e]")
{
    const auto t0 = std::chrono::steady_clock::now();
    const World w(32);
    REQUIRE(w.ref.all_count == 32u * 32u);
    REQUIRE(w.ref.contact_count >= 16u);
    // A G-buffer with "sky" holes (every 5th column and a block): load_surface returns false there.
    GBuffer holes = w.gbuffer;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x)
            if (x % 5 == 2 || (x >= 20 && y >= 20 && x < 26 && y < 26)) holes.valid[std::size_t(y) * 32u + std::size_t(x)] = 0;
    const Reference holes_ref = compute_reference(w.scene, holes, 8);

    struct Variant
    {
        const char* name;
        bool sky_holes;
        void (*apply)(pdfsim::PdfsimParams&);
    };
    const Variant variants[] = {
        {"defaults (vis reuse, shared estimator)", false, [](pdfsim::PdfsimParams&) {}},
        {"no vis reuse, independent estimator", false,
         [](pdfsim::PdfsimParams& p) {
             p.visibility_reuse = 0u;
             p.estimator_sample = pdfsim::PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT;
         }},
        {"sky holes in the G-buffer", true, [](pdfsim::PdfsimParams&) {}},
        {"extreme parameters", false,
         [](pdfsim::PdfsimParams& p) {
             p.initial_candidates = 1u;
             p.spatial_samples = pdfsim::PDFSIM_MAX_SPATIAL_SAMPLES;
             p.spatial_radius = 1.0f;
             p.history_cap = 0.0f;
             p.estimator_cap = 1.0f;
             p.vmf_alpha = 0.0f;
             p.vmf_beta = 0.0f;
             p.acceptance = pdfsim::PDFSIM_ACCEPTANCE_HARD;
             p.large_sharpness_approx = 1u;
             p.hybrid_count = pdfsim::PDFSIM_HYBRID_COUNT_RESERVOIR;
             p.hybrid_count_scale = 0.0f;
         }},
    };
    const double ref_mean = mask_mean_luminance(w.ref.radiance, w.ref.all_mask);
    int runs = 0;
    for (const Variant& v : variants)
        for (pdfsim::pdfsim_uint norm : kAllNormalizations)
            for (pdfsim::pdfsim_uint h : kAllHeuristics)
            {
                RunConfig cfg;
                cfg.params = scene_default_params(32);
                cfg.params.heuristic = h;
                cfg.params.normalization = norm;
                v.apply(cfg.params);
                cfg.frames = 6;
                const GBuffer& gb = v.sky_holes ? holes : w.gbuffer;
                const Reference& ref = v.sky_holes ? holes_ref : w.ref;
                RunResult r = run_frames(w.scene, gb, &ref, cfg);
                ++runs;
                INFO(v.name << " / " << config_name(h, norm));
                CHECK(r.nonfinite == 0u);
                CHECK(image_finite(r.rpp1.last));
                CHECK(image_finite(r.rpp2.last));
                CHECK(std::isfinite(r.rpp1.all.mae));
                CHECK(std::isfinite(r.rpp2.contact.smape));
                CHECK(std::isfinite(r.mean_lobe_sharpness));
                if (v.sky_holes)
                {
                    bool holes_black = true;
                    for (std::size_t i = 0; i < holes.valid.size(); ++i)
                        if (!holes.valid[i] && (r.rpp1.last[i] != glm::vec3(0.0f) || r.rpp2.last[i] != glm::vec3(0.0f)))
                            holes_black = false;
                    CHECK(holes_black);
                    continue;
                }
                // Not a quality bound: catches a broken pipeline (black or exploding images).
                const double m = mask_mean_luminance(r.rpp2.mean, w.ref.all_mask);
                CHECK(m > 0.5 * ref_mean);
                CHECK(m < 1.5 * ref_mean);
            }
    std::printf("finite-outputs sweep: %d runs x 6 frames at 32x32 in %.2f s\n", runs, seconds_since(t0));
}

// What is tested (the estimator, exactly):
//   - visibility reuse OFF: every reservoir's W is an unbiased contribution weight for the target
//     without visibility, whose support covers that of f = BRDF Le G V;
//   - shading with a final shadow ray (the "2 rpp" image): L = f(y) V(y) W;
//   - no temporal history: every frame is an independent estimate (its own random numbers);
//   - X_f = mean luminance of frame f over a pixel set (all 1024 pixels; the contact-shadow
//     pixels); over F frames, the mean of X_f is compared with the reference's mean over the same
//     set; se = sample standard deviation of X_f / sqrt(F).
// Asserted: |mean - reference| < 4 se for plain RIS (no reuse: checks the bridge, the source pdf
// and the reference) and for PAIRWISE and PAIRWISE_SOFT with every heuristic whose acceptance does
// not depend on the samples (NONE, GEOMETRIC, MATERIAL, LIN). SIMILARITY and HYBRID are measured
// and printed, not asserted: their lobes hold this frame's estimator sample, drawn from the same
// candidates as the reservoirs they weight, so the confidence weights are not independent of the
// merged samples, which pairwise MIS's unbiasedness assumes.
TEST_CASE("e2e: pairwise normalizations are unbiased with a final shadow ray (independent frames)", "[e2e][unbiased]")
{
    const auto t0 = std::chrono::steady_clock::now();
    const World w(32);
    const std::uint32_t frames = scaled(128);
    std::printf("unbiasedness, independent frames: 32x32, %u frames, no visibility reuse, final shadow ray\n", frames);
    auto run = [&](pdfsim::pdfsim_uint h, pdfsim::pdfsim_uint norm, bool spatial, const std::string& name) {
        RunConfig cfg;
        cfg.params = scene_default_params(32);
        cfg.params.heuristic = h;
        cfg.params.normalization = norm;
        cfg.params.visibility_reuse = 0u;
        cfg.frames = frames;
        cfg.temporal = false;
        cfg.spatial = spatial;
        cfg.shade_1rpp = false;
        cfg.seed = 101;
        RunResult r = run_frames(w.scene, w.gbuffer, &w.ref, cfg);
        REQUIRE(r.nonfinite == 0u);
        return bias_row(name, r.rpp2.frame_lum_all, r.rpp2.frame_lum_contact, w.ref);
    };
    {
        BiasRow b = run(pdfsim::PDFSIM_HEURISTIC_NONE, pdfsim::PDFSIM_NORMALIZATION_PAIRWISE, false, "plain RIS (no reuse)");
        CHECK(std::abs(b.z_all) < 4.0);
        CHECK(std::abs(b.z_contact) < 4.0);
    }
    for (pdfsim::pdfsim_uint norm : {pdfsim::PDFSIM_NORMALIZATION_PAIRWISE, pdfsim::PDFSIM_NORMALIZATION_PAIRWISE_SOFT})
        for (pdfsim::pdfsim_uint h : kAllHeuristics)
        {
            BiasRow b = run(h, norm, true, config_name(h, norm) + (deterministic_acceptance(h) ? "" : " (not asserted)"));
            if (!deterministic_acceptance(h)) continue;
            INFO(config_name(h, norm));
            CHECK(std::abs(b.z_all) < 4.0);
            CHECK(std::abs(b.z_contact) < 4.0);
        }
    std::printf("  (%.2f s)\n", seconds_since(t0));
}

// Same estimator with temporal reuse on (history = last frame's final reservoir, pairwise
// temporal MIS) and lobes accumulated over time. Frames of one run are correlated, so the
// samples are independent runs (seeds): X_r = mean over the run's frames of the frame's mean
// luminance over the pixel set; se from the spread of X_r over the runs.
// Asserted for GEOMETRIC (the deterministic heuristic the method is compared with); SIMILARITY and
// HYBRID printed (see above).
TEST_CASE("e2e: pairwise normalizations are unbiased with temporal reuse (independent runs)", "[e2e][unbiased]")
{
    const auto t0 = std::chrono::steady_clock::now();
    const World w(32);
    const std::uint32_t runs = kSlowdown > 1 ? 8u : 16u;
    const std::uint32_t frames = kSlowdown > 1 ? 6u : 12u;
    std::printf("unbiasedness, temporal + spatial: 32x32, %u runs x %u frames, no visibility reuse, final shadow ray\n", runs,
                frames);
    for (pdfsim::pdfsim_uint norm : {pdfsim::PDFSIM_NORMALIZATION_PAIRWISE, pdfsim::PDFSIM_NORMALIZATION_PAIRWISE_SOFT})
        for (pdfsim::pdfsim_uint h :
             {pdfsim::PDFSIM_HEURISTIC_GEOMETRIC, pdfsim::PDFSIM_HEURISTIC_SIMILARITY, pdfsim::PDFSIM_HEURISTIC_HYBRID})
        {
            std::vector<double> all, contact;
            for (std::uint32_t s = 0; s < runs; ++s)
            {
                RunConfig cfg;
                cfg.params = scene_default_params(32);
                cfg.params.heuristic = h;
                cfg.params.normalization = norm;
                cfg.params.visibility_reuse = 0u;
                cfg.frames = frames;
                cfg.shade_1rpp = false;
                cfg.seed = 200 + s;
                RunResult r = run_frames(w.scene, w.gbuffer, &w.ref, cfg);
                REQUIRE(r.nonfinite == 0u);
                all.push_back(mask_mean_luminance(r.rpp2.mean, w.ref.all_mask));
                contact.push_back(mask_mean_luminance(r.rpp2.mean, w.ref.contact_mask));
            }
            const bool asserted = h == pdfsim::PDFSIM_HEURISTIC_GEOMETRIC;
            BiasRow b = bias_row(config_name(h, norm) + (asserted ? "" : " (not asserted)"), all, contact, w.ref);
            if (!asserted) continue;
            INFO(config_name(h, norm));
            CHECK(std::abs(b.z_all) < 4.0);
            CHECK(std::abs(b.z_contact) < 4.0);
        }
    // The soft mode with the lobe-based heuristics, wired so that the acceptance weights do not
    // depend on the merged samples: the estimator makes its own selection (independent stream)
    // and the spatial pass reads last frame's lobes. Asserted within 4 se.
    for (pdfsim::pdfsim_uint h : {pdfsim::PDFSIM_HEURISTIC_SIMILARITY, pdfsim::PDFSIM_HEURISTIC_HYBRID})
    {
        std::vector<double> all, contact;
        for (std::uint32_t s = 0; s < runs; ++s)
        {
            RunConfig cfg;
            cfg.params = scene_default_params(32);
            cfg.params.heuristic = h;
            cfg.params.normalization = pdfsim::PDFSIM_NORMALIZATION_PAIRWISE_SOFT;
            cfg.params.visibility_reuse = 0u;
            cfg.params.estimator_sample = pdfsim::PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT;
            cfg.spatial_uses_previous_lobes = true;
            cfg.frames = frames;
            cfg.shade_1rpp = false;
            cfg.seed = 260 + s;
            RunResult r = run_frames(w.scene, w.gbuffer, &w.ref, cfg);
            REQUIRE(r.nonfinite == 0u);
            all.push_back(mask_mean_luminance(r.rpp2.mean, w.ref.all_mask));
            contact.push_back(mask_mean_luminance(r.rpp2.mean, w.ref.contact_mask));
        }
        const std::string name = config_name(h, pdfsim::PDFSIM_NORMALIZATION_PAIRWISE_SOFT) + ", independent estimator, last frame's lobes";
        BiasRow b = bias_row(name, all, contact, w.ref);
        INFO(name);
        CHECK(std::abs(b.z_all) < 4.0);
        CHECK(std::abs(b.z_contact) < 4.0);
    }
    std::printf("  (%.2f s)\n", seconds_since(t0));
}

// The 1/M normalization (the talk's setting) is biased: measured with the estimators of the two
// tests above and printed; asserted: the darkening of the contact shadow at 2 rpp with the
// geometric test (the talk's "darkening bias"). Then the same at "1 rpp" and "2 rpp" with
// visibility reuse on (the configuration the talk shows), where the bias is the light leak (1 rpp)
// and the darkening (2 rpp) in the contact shadow.
TEST_CASE("e2e: the 1/M normalization's bias is measured", "[e2e][bias]")
{
    const auto t0 = std::chrono::steady_clock::now();
    const World w(32);
    const std::uint32_t frames = scaled(64);
    std::printf("1/M bias, independent frames (no visibility reuse, final ray): 32x32, %u frames\n", frames);
    for (pdfsim::pdfsim_uint h : kAllHeuristics)
    {
        RunConfig cfg;
        cfg.params = scene_default_params(32);
        cfg.params.heuristic = h;
        cfg.params.normalization = pdfsim::PDFSIM_NORMALIZATION_INV_M;
        cfg.params.visibility_reuse = 0u;
        cfg.frames = frames;
        cfg.temporal = false;
        cfg.shade_1rpp = false;
        cfg.seed = 301;
        RunResult r = run_frames(w.scene, w.gbuffer, &w.ref, cfg);
        REQUIRE(r.nonfinite == 0u);
        BiasRow b = bias_row(config_name(h, cfg.params.normalization), r.rpp2.frame_lum_all, r.rpp2.frame_lum_contact, w.ref);
        CHECK(std::isfinite(b.rel_all));
        CHECK(std::isfinite(b.rel_contact));
    }
    const std::uint32_t runs = kSlowdown > 1 ? 4u : 8u;
    const std::uint32_t tframes = kSlowdown > 1 ? 12u : 24u;
    std::printf("1/M bias with temporal reuse and visibility reuse: 32x32, %u runs x %u frames (mean of frames %u..)\n", runs,
                tframes, tframes / 2);
    for (pdfsim::pdfsim_uint h :
         {pdfsim::PDFSIM_HEURISTIC_GEOMETRIC, pdfsim::PDFSIM_HEURISTIC_SIMILARITY, pdfsim::PDFSIM_HEURISTIC_HYBRID})
    {
        std::vector<double> a1, c1, a2, c2;
        for (std::uint32_t s = 0; s < runs; ++s)
        {
            RunConfig cfg;
            cfg.params = scene_default_params(32);
            cfg.params.heuristic = h;
            cfg.params.normalization = pdfsim::PDFSIM_NORMALIZATION_INV_M;
            cfg.frames = tframes;
            cfg.stats_from_frame = tframes / 2;
            cfg.seed = 400 + s;
            RunResult r = run_frames(w.scene, w.gbuffer, &w.ref, cfg);
            REQUIRE(r.nonfinite == 0u);
            a1.push_back(mask_mean_luminance(r.rpp1.mean, w.ref.all_mask));
            c1.push_back(mask_mean_luminance(r.rpp1.mean, w.ref.contact_mask));
            a2.push_back(mask_mean_luminance(r.rpp2.mean, w.ref.all_mask));
            c2.push_back(mask_mean_luminance(r.rpp2.mean, w.ref.contact_mask));
        }
        bias_row(std::string("inv_m / ") + heuristic_name(h) + " 1 rpp", a1, c1, w.ref);
        BiasRow dark = bias_row(std::string("inv_m / ") + heuristic_name(h) + " 2 rpp", a2, c2, w.ref);
        if (h == pdfsim::PDFSIM_HEURISTIC_GEOMETRIC)
        {
            // The talk's darkening bias: with visibility reuse and the final ray (2 rpp), 1/M with
            // the geometric test darkens the image (measured -4.4 %, -6.2 se with 8 runs) and most
            // of all the contact shadow (-16.6 %, but only -2.9 se: 8 runs over 30-odd pixels).
            // Fixed seeds, so these are deterministic; 4 se on the image, 2 se on the shadow (full run).
            INFO("inv_m / geometric, 2 rpp: darkening");
            CHECK(dark.rel_contact < dark.rel_all);  // darker in the contact shadow than overall
            CHECK(dark.z_all < -4.0);                     // -5.6 se also in the shortened sanitizer run
            if (kSlowdown == 1) CHECK(dark.z_contact < -2.0);  // -1.4 se only with the sanitizers' 4 runs
        }
    }
    std::printf("  (%.2f s)\n", seconds_since(t0));
}

// The talk's claim, measured: with visibility reuse and no final shadow ray (1 rpp), the PDF
// similarity keeps contact shadows that the geometric test loses. 48x48, 1/M normalization (the
// talk's setting), SDK defaults otherwise (beta 30, alpha 100, hybrid N0 4 on the lobe count,
// history cap 4, shared estimator sample), 32 frames, errors averaged over frames 16..31 and 3 seeds.
// Asserted: in the contact-shadow pixels, MAE and SMAPE of SIMILARITY and HYBRID are below
// GEOMETRIC's at 1 rpp. The 2 rpp numbers (darkening) are printed.
TEST_CASE("e2e: contact shadows at 1 rpp - PDF similarity and hybrid have lower error than geometric", "[e2e][contact]")
{
    const auto t0 = std::chrono::steady_clock::now();
    const int size = kSlowdown > 1 ? 32 : 48;
    const World w(size);
    const std::uint32_t frames = 32, seeds = kSlowdown > 1 ? 1u : 3u;
    std::printf("contact shadows: %dx%d (%zu contact pixels), %u frames x %u seeds, inv_m, visibility reuse\n", size, size,
                w.ref.contact_count, frames, seeds);
    std::printf("  %-10s %-4s | %9s %7s %7s %8s | %9s %7s %7s %8s\n", "heuristic", "rpp", "MAE all", "rel", "SMAPE", "bias",
                "MAE cont", "rel", "SMAPE", "bias");
    ErrorMetrics contact[6][2];
    for (pdfsim::pdfsim_uint h :
         {pdfsim::PDFSIM_HEURISTIC_GEOMETRIC, pdfsim::PDFSIM_HEURISTIC_SIMILARITY, pdfsim::PDFSIM_HEURISTIC_HYBRID})
    {
        ErrorMetrics all[2];
        for (std::uint32_t s = 0; s < seeds; ++s)
        {
            RunConfig cfg;
            cfg.params = scene_default_params(size);
            cfg.params.heuristic = h;
            cfg.params.normalization = pdfsim::PDFSIM_NORMALIZATION_INV_M;
            cfg.frames = frames;
            cfg.stats_from_frame = frames / 2;
            cfg.seed = 500 + s;
            RunResult r = run_frames(w.scene, w.gbuffer, &w.ref, cfg);
            REQUIRE(r.nonfinite == 0u);
            accumulate(all[0], r.rpp1.all, 1.0 / seeds);
            accumulate(all[1], r.rpp2.all, 1.0 / seeds);
            accumulate(contact[h][0], r.rpp1.contact, 1.0 / seeds);
            accumulate(contact[h][1], r.rpp2.contact, 1.0 / seeds);
        }
        for (int k = 0; k < 2; ++k)
            std::printf("  %-10s %-4d | %9.5f %7.4f %7.4f %+8.4f | %9.5f %7.4f %7.4f %+8.4f\n", heuristic_name(h), k + 1,
                        all[k].mae, all[k].rel, all[k].smape, all[k].bias, contact[h][k].mae, contact[h][k].rel,
                        contact[h][k].smape, contact[h][k].bias);
    }
    std::printf("  (%.2f s)\n", seconds_since(t0));
    std::fflush(stdout);
    const ErrorMetrics& geo = contact[pdfsim::PDFSIM_HEURISTIC_GEOMETRIC][0];
    for (pdfsim::pdfsim_uint h : {pdfsim::PDFSIM_HEURISTIC_SIMILARITY, pdfsim::PDFSIM_HEURISTIC_HYBRID})
    {
        INFO(heuristic_name(h) << " contact 1 rpp: MAE " << contact[h][0].mae << " SMAPE " << contact[h][0].smape
                               << " vs geometric MAE " << geo.mae << " SMAPE " << geo.smape);
        CHECK(contact[h][0].mae < geo.mae);
        CHECK(contact[h][0].smape < geo.smape);
    }
}

// What tells the PDF similarity apart from "accept every neighbour" and "reject every neighbour"
// (both of which can pass the contact-shadow comparison above: rejecting all keeps the shadow
// too). Same configuration as that test (1/M, visibility reuse, SDK defaults, 32 frames, errors
// over frames 16..31). Asserted for SIMILARITY and HYBRID:
//  1. acceptance by region, with the lobe states the last frame's spatial pass compared, through
//     pdfsim_acceptance, over every pair of floor pixels at most spatial_radius apart (same
//     geometry, so the geometric test accepts them all). The reference tells which lights reach a
//     pixel: light l "lights" pixel i when it brings >= 10 % of i's unshadowed luminance and >= 95 %
//     of it arrives; it is "blocked" at i when it brings >= 10 % and <= 5 % arrives.
//       - same-light lit pairs (every light that brings >= 10 % at either pixel lights both): mean
//         acceptance >= 0.15 (rejecting every neighbour gives 0);
//       - lit-against-shadowed pairs (a light lights one pixel and is blocked at the other): mean
//         acceptance <= 0.05 (accepting every neighbour gives 1), and at most 1/10 of the same-light
//         pairs' mean.
//     Measured (48x48, 4 seeds): same-light 0.239 (0.47 for adjacent pixels, falling to 0.12 at
//     6 px: the defaults' beta = 30 turns the lobes' estimation noise into rejections), against
//     shadowed 0.009; the same for HYBRID (its counts reach 21 frames, so c = 1);
//  2. the whole-image MAE at 1 rpp is no worse than geometric's within noise: the per-seed paired
//     difference d = MAE(heuristic) - MAE(geometric) has mean <= 3 standard errors of d (over the
//     seeds) + 2 % of geometric's MAE. Measured: similarity 0.0430, hybrid 0.0431, geometric 0.0487
//     (paired differences -0.0057 and -0.0057, se 0.0003; with the earlier defaults N0 = 20 and
//     history cap 20: 0.0428, 0.0446, 0.0512). This catches "accept every
//     neighbour" (0.0601 when tried), not "reject every neighbour" (0.0408 when tried: at 1 rpp with
//     1/M and visibility reuse the light that spatial reuse leaks costs this scene more than its
//     noise reduction gains), which only the acceptance by region above tells apart.
TEST_CASE("e2e: the PDF similarity accepts same-light neighbours, rejects lit-against-shadowed ones, and keeps the image error",
          "[e2e][contact]")
{
    const auto t0 = std::chrono::steady_clock::now();
    const int size = kSlowdown > 1 ? 32 : 48;
    const World w(size);
    const std::uint32_t frames = 32, seeds = kSlowdown > 1 ? 2u : 4u;
    const std::size_t n = std::size_t(size) * std::size_t(size), L = w.ref.lights;
    REQUIRE(L == w.scene.lights_d.size());
    REQUIRE(w.ref.light_lit.size() == n * L);
    // Per pixel: bit l set when light l lights it / is blocked there; 0 when the light brings < 10 %.
    std::vector<std::uint32_t> lights(n, 0u), blocked(n, 0u), relevant(n, 0u);
    for (std::size_t i = 0; i < n; ++i)
    {
        double total = 0.0;
        for (std::size_t l = 0; l < L; ++l) total += w.ref.light_unshadowed[i * L + l];
        if (!(total > 0.0)) continue;
        for (std::size_t l = 0; l < L; ++l)
        {
            const double u = w.ref.light_unshadowed[i * L + l], v = w.ref.light_lit[i * L + l];
            if (u < 0.1 * total) continue;
            relevant[i] |= 1u << l;
            if (v >= 0.95 * u) lights[i] |= 1u << l;
            if (v <= 0.05 * u) blocked[i] |= 1u << l;
        }
    }
    auto floor_pixel = [&](std::size_t i) { return w.gbuffer.valid[i] && w.gbuffer.surfaces[i].object == OBJECT_FLOOR; };

    std::vector<double> mae[6];
    for (pdfsim::pdfsim_uint h :
         {pdfsim::PDFSIM_HEURISTIC_GEOMETRIC, pdfsim::PDFSIM_HEURISTIC_SIMILARITY, pdfsim::PDFSIM_HEURISTIC_HYBRID})
    {
        double same_sum = 0.0, cross_sum = 0.0;
        std::size_t same_n = 0, cross_n = 0;
        for (std::uint32_t s = 0; s < seeds; ++s)
        {
            RunConfig cfg;
            cfg.params = scene_default_params(size);
            cfg.params.heuristic = h;
            cfg.params.normalization = pdfsim::PDFSIM_NORMALIZATION_INV_M;
            cfg.frames = frames;
            cfg.stats_from_frame = frames / 2;
            cfg.shade_2rpp = false;
            cfg.seed = 500 + s;
            RunResult r = run_frames(w.scene, w.gbuffer, &w.ref, cfg);
            REQUIRE(r.nonfinite == 0u);
            REQUIRE(r.final_lobes.size() == n);
            mae[h].push_back(r.rpp1.all.mae);
            if (h == pdfsim::PDFSIM_HEURISTIC_GEOMETRIC) continue;
            const int R = int(cfg.params.spatial_radius);
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x)
                {
                    const std::size_t i = std::size_t(y) * std::size_t(size) + std::size_t(x);
                    if (!floor_pixel(i) || !relevant[i]) continue;
                    pdfsim::PdfsimNeighborInfo a;
                    a.surface = pdfsim_bridge_surface_info(w.gbuffer.surfaces[i]);
                    a.lobe = r.final_lobes[i];
                    a.reservoir_m = 1.0f;
                    a.connection_length = 0.0f;
                    for (int dy = -R; dy <= R; ++dy)
                        for (int dx = -R; dx <= R; ++dx)
                        {
                            const int qx = x + dx, qy = y + dy;
                            if ((dx == 0 && dy == 0) || dx * dx + dy * dy > R * R || qx < 0 || qy < 0 || qx >= size || qy >= size)
                                continue;
                            const std::size_t j = std::size_t(qy) * std::size_t(size) + std::size_t(qx);
                            if (!floor_pixel(j) || !relevant[j]) continue;
                            const std::uint32_t rel = relevant[i] | relevant[j];
                            const bool same = (lights[i] & rel) == rel && (lights[j] & rel) == rel;
                            const bool cross = (lights[i] & blocked[j] & relevant[j]) != 0u || (lights[j] & blocked[i] & relevant[i]) != 0u;
                            if (!same && !cross) continue;
                            pdfsim::PdfsimNeighborInfo b = a;
                            b.surface = pdfsim_bridge_surface_info(w.gbuffer.surfaces[j]);
                            b.lobe = r.final_lobes[j];
                            const double acc = pdfsim::pdfsim_acceptance(a, b, cfg.params);
                            if (same)
                            {
                                same_sum += acc;
                                ++same_n;
                            }
                            else
                            {
                                cross_sum += acc;
                                ++cross_n;
                            }
                        }
                }
        }
        if (h == pdfsim::PDFSIM_HEURISTIC_GEOMETRIC) continue;
        const double same_mean = same_n ? same_sum / double(same_n) : 0.0, cross_mean = cross_n ? cross_sum / double(cross_n) : 1.0;
        std::printf("  %-10s acceptance: same-light lit pairs %.3f (%zu), lit-against-shadowed pairs %.3f (%zu)\n", heuristic_name(h),
                    same_mean, same_n, cross_mean, cross_n);
        INFO(heuristic_name(h) << ": same-light lit pairs " << same_mean << " over " << same_n << ", lit-against-shadowed "
                               << cross_mean << " over " << cross_n);
        CHECK(same_n >= 1000u);
        CHECK(cross_n >= 100u);
        CHECK(same_mean >= 0.15);
        CHECK(cross_mean <= 0.05);
        CHECK(cross_mean <= 0.1 * same_mean);
    }
    std::vector<double> geo = mae[pdfsim::PDFSIM_HEURISTIC_GEOMETRIC];
    for (pdfsim::pdfsim_uint h : {pdfsim::PDFSIM_HEURISTIC_SIMILARITY, pdfsim::PDFSIM_HEURISTIC_HYBRID})
    {
        std::vector<double> d;
        for (std::size_t s = 0; s < geo.size(); ++s) d.push_back(mae[h][s] - geo[s]);
        const MeanSe m = mean_se(d), g = mean_se(geo);
        std::printf("  %-10s whole-image MAE 1 rpp %.5f vs geometric %.5f: paired difference %+.5f (se %.5f)\n", heuristic_name(h),
                    mean_se(mae[h]).mean, g.mean, m.mean, m.se);
        INFO(heuristic_name(h) << " whole-image MAE minus geometric's: " << m.mean << " (se " << m.se << ", geometric " << g.mean << ")");
        CHECK(m.mean <= 3.0 * m.se + 0.02 * g.mean);
    }
    std::printf("  (%.2f s)\n", seconds_since(t0));
}
