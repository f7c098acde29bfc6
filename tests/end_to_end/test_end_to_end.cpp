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
// talk's setting), SDK defaults otherwise (beta 30, alpha 100, hybrid N0 20 on the lobe count,
// shared estimator sample), 32 frames, errors averaged over frames 16..31 and 3 seeds.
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
