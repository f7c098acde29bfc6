// test_behaviour.cpp - what the heuristics are for, on the `contact` scene (96 x 64, 16 frames so
// the lobe estimates settle, 16384 VPLs), against the converged reference at the same primary hits:
//  - 1 ray per pixel (visibility reuse, no final ray): geometric reuse takes neighbours' samples
//    that are occluded here into the contact shadows; the hybrid's error there (mean absolute,
//    relative to the reference) is lower on each of 3 seeds, and on their mean by more than 3
//    standard errors of the per-seed difference (measured with the defaults N0 = 4 and history cap 4:
//    0.209 vs 0.066, difference 0.143 +- 0.003; with N0 = 20 and cap 20 it was 0.25 vs 0.18);
// (The 2-rays-per-pixel darkening under 1/M is not asserted here: at this size and 16 frames the
// per-seed noise of the shadow-pixel mean, about 5 %, hides it; tests/end_to_end asserts it on the
// CPU frame.)
//  - pairwise MIS with the SDK's visibility-aware bias correction and visibility reuse is
//    unbiased: over the shadow pixels and over the whole image the mean of several seeds lies
//    within 4 standard errors of the reference.
//  - presampled light tiles (--light-tiles) keep that configuration unbiased.
//  - on `detail` (128 x 72, 2 px radius): the dark-history test clears the light the hybrid's first
//    frames let into the pixels the reference leaves black; the geometric test is left as it was.
// Shadow pixels: reference luminance above 0 and below half the mean over lit pixels.
#include "sample_vulkan_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace vgb_test;

namespace {

const char* kScene = "--scene contact --width 96 --height 64 --frames 16 --warmup 1 --vpls 16384";

struct Reference {
    vgb::ImageRGBA image;
    std::vector<size_t> shadow;
};

const Reference& reference() {
    static Reference ref = [] {
        Reference r;
        const std::string out = fresh_dir("behaviour_reference");
        RunResult run = run_sample(std::string(kScene) + " --reference --reference-samples 1024 --out '" + out + "'");
        INFO(run.output);
        REQUIRE(run.status == 0);
        r.image = read_image(out, "reference");
        double lit = 0;
        size_t n_lit = 0, n = size_t(r.image.width) * r.image.height;
        for (size_t i = 0; i < n; ++i)
            if (luminance(r.image, i) > 0) lit += luminance(r.image, i), ++n_lit;
        lit /= double(n_lit);
        for (size_t i = 0; i < n; ++i)
            if (luminance(r.image, i) > 0 && luminance(r.image, i) < 0.5 * lit) r.shadow.push_back(i);
        return r;
    }();
    return ref;
}

struct Errors {
    double abs_error = 0;  // mean |L - L_ref| over the shadow pixels, relative to the mean L_ref there
    double bias = 0;       // mean (L - L_ref) over the shadow pixels, relative (negative = darker)
    double image_mean = 0; // mean L over the whole image
};

Errors render(const std::string& args, uint32_t seed) {
    const std::string out = fresh_dir("behaviour");
    RunResult run = run_sample(std::string(kScene) + " " + args + " --seed " + std::to_string(seed) + " --out '" + out + "'");
    INFO(run.output);
    REQUIRE(run.status == 0);
    vgb::ImageRGBA im = read_image(out, "beauty");
    const Reference& ref = reference();
    Errors e;
    double ref_sum = 0;
    for (size_t i : ref.shadow) {
        double d = luminance(im, i) - luminance(ref.image, i);
        e.abs_error += std::fabs(d);
        e.bias += d;
        ref_sum += luminance(ref.image, i);
    }
    e.abs_error /= ref_sum;
    e.bias /= ref_sum;
    for (size_t i = 0; i < size_t(im.width) * im.height; ++i) e.image_mean += luminance(im, i);
    e.image_mean /= double(size_t(im.width) * im.height);
    return e;
}

double mean(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / double(v.size());
}
double standard_error(const std::vector<double>& v) {
    double m = mean(v), s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / double(v.size() - 1) / double(v.size()));
}

}  // namespace

TEST_CASE("sample_vulkan: contact at 1 rpp - the hybrid leaks less light into the contact shadows than geometric",
          "[sample_vulkan][gpu]") {
    REQUIRE(reference().shadow.size() > 50);
    std::vector<double> diff;
    for (uint32_t seed : {11u, 12u, 13u}) {
        Errors g = render("--method geometric --rpp 1", seed), h = render("--method hybrid --rpp 1", seed);
        INFO("seed " << seed << ": shadow error geometric " << g.abs_error << " (bias " << g.bias << "), hybrid " << h.abs_error
                     << " (bias " << h.bias << ")");
        CHECK(h.abs_error < g.abs_error);
        diff.push_back(g.abs_error - h.abs_error);
    }
    INFO("mean improvement " << mean(diff) << " +- " << standard_error(diff));
    CHECK(mean(diff) > 3.0 * standard_error(diff));
}

namespace {
// The mean of several seeds over the shadow pixels and over the image lies within 4 standard
// errors (seed to seed, and the reference's own in quadrature) of the reference.
void check_unbiased(const std::string& args, std::initializer_list<uint32_t> seeds) {
    REQUIRE(reference().shadow.size() > 50);
    std::vector<double> bias, image;
    double ref_mean = 0;
    const vgb::ImageRGBA& ref = reference().image;
    for (size_t i = 0; i < size_t(ref.width) * ref.height; ++i) ref_mean += luminance(ref, i);
    ref_mean /= double(size_t(ref.width) * ref.height);
    for (uint32_t seed : seeds) {
        Errors e = render(args, seed);
        bias.push_back(e.bias);
        image.push_back(e.image_mean / ref_mean - 1.0);
    }
    INFO(args);
    INFO("shadow bias " << mean(bias) << " +- " << standard_error(bias) << "; image bias " << mean(image) << " +- "
                        << standard_error(image));
    // The reference's own noise (its per-pixel standard errors, averaged) adds in quadrature.
    const Reference& r = reference();
    double se2_shadow = 0, ref_shadow = 0, se2_image = 0;
    for (size_t i : r.shadow) se2_shadow += double(r.image.rgba[i * 4 + 3]) * r.image.rgba[i * 4 + 3], ref_shadow += luminance(r.image, i);
    for (size_t i = 0; i < size_t(ref.width) * ref.height; ++i) se2_image += double(ref.rgba[i * 4 + 3]) * ref.rgba[i * 4 + 3];
    const double ref_se_shadow = std::sqrt(se2_shadow) / ref_shadow;  // relative, like `bias`
    const double ref_se_image = std::sqrt(se2_image) / double(size_t(ref.width) * ref.height) / ref_mean;
    INFO("reference standard error: shadow " << ref_se_shadow << ", image " << ref_se_image);
    CHECK(std::fabs(mean(bias)) <= 4.0 * std::hypot(standard_error(bias), ref_se_shadow));
    CHECK(std::fabs(mean(image)) <= 4.0 * std::hypot(standard_error(image), ref_se_image));
}
}  // namespace

TEST_CASE("sample_vulkan: pairwise MIS with visibility-aware bias correction is unbiased on contact", "[sample_vulkan][gpu]") {
    check_unbiased("--method hybrid --rpp 1 --normalization pairwise_soft --bias-correction ray_traced", {31u, 32u, 33u, 34u});
}

// Presampled light tiles (scene_lights.h "Light tiles") change where the candidates come from,
// not their distribution: the unbiased configuration stays unbiased with few, small tiles (16 of
// 256 entries for 16384 VPLs, so every 8 x 8 block shares one of 16 tiles and the seeds' spread
// carries the added correlation). Measured 2026-12-25: shadow bias +0.0012 +- 0.0012, image -0.0005 +- 0.0020 (without tiles,
// the case above: +0.0029 +- 0.0014 and +0.0023 +- 0.0006).
TEST_CASE("sample_vulkan: presampled light tiles keep the unbiased configuration unbiased on contact", "[sample_vulkan][gpu]") {
    check_unbiased("--method hybrid --rpp 1 --normalization pairwise_soft --bias-correction ray_traced --light-tiles 16 "
                   "--light-tile-size 256",
                   {41u, 42u, 43u, 44u});
}

// The dark-history test (params.h PDFSIM_VISIBILITY_REUSE_DARK_HISTORY, default under the lobe
// heuristics) on the `detail` scene at 1 rpp and the talk's radius share (2 px at 128 x 72): the
// reference leaves 139 pixels black (under the books, between the blocks). In its first frames the
// hybrid runs the geometric test (lobe counts below N0 + 1), which passes lit neighbours' samples
// into them with the neighbours' visibility; at 1 rpp no ray tests those samples again, and the
// temporal history keeps them (about 0.89x per frame). Measured 2026-12-25 at frame 31, the mean
// over those pixels relative to the median lit reference pixel: without the test 1.1e-3 (136 of 139
// pixels above 0), with it 4e-19 (1 pixel, 5e-17); geometric (which refills them every frame) 0.34;
// pdfsim exactly 0 either way; 1.0036 rays per pixel against 0.9996. Asserted: without the test the
// residual is there (> 1e-4), with it under 1e-3 of that; the test costs under 1 % more rays; the
// geometric test's images are bit-identical with the default and with the test off (the default
// runs it only under the lobe heuristics) and differ with `all`.
TEST_CASE("sample_vulkan: detail at 1 rpp - the dark-history test clears the hybrid's early light from the pixels "
          "the reference leaves black",
          "[sample_vulkan][gpu]") {
    const std::string scene = "--scene detail --width 128 --height 72 --frames 32 --warmup 1 --radius 2 --seed 1";
    const std::string ref_dir = fresh_dir("dark_history_reference");
    RunResult rr = run_sample(scene + " --reference --reference-samples 512 --out '" + ref_dir + "'");
    INFO(rr.output);
    REQUIRE(rr.status == 0);
    const vgb::ImageRGBA ref = read_image(ref_dir, "reference");
    const size_t n = size_t(ref.width) * ref.height;
    std::vector<size_t> black;
    std::vector<double> lit;
    for (size_t i = 0; i < n; ++i) {
        if (luminance(ref, i) == 0.0) black.push_back(i);
        else lit.push_back(luminance(ref, i));
    }
    REQUIRE(black.size() > 50);
    REQUIRE(lit.size() > n / 2);
    std::nth_element(lit.begin(), lit.begin() + lit.size() / 2, lit.end());
    const double median_lit = lit[lit.size() / 2];
    struct Run {
        vgb::ImageRGBA image;
        double residual = 0;  // mean luminance over the black pixels / median lit reference
        double rays = 0;      // rpp_traced
    };
    auto render_run = [&](const std::string& args) {
        const std::string out = fresh_dir("dark_history");
        RunResult run = run_sample(scene + " " + args + " --out '" + out + "'");
        INFO(run.output);
        REQUIRE(run.status == 0);
        Run r;
        r.image = read_image(out, "beauty");
        for (size_t i : black) r.residual += luminance(r.image, i);
        r.residual /= double(black.size()) * median_lit;
        r.rays = read_record(out).at("rpp_traced").get<double>();
        return r;
    };
    const Run on = render_run("--method hybrid"), off = render_run("--method hybrid --dark-history-test off");
    INFO("hybrid residual in the black pixels: with the test " << on.residual << " (" << on.rays << " rays per pixel), without "
                                                               << off.residual << " (" << off.rays << ")");
    CHECK(off.residual > 1e-4);
    CHECK(on.residual < 1e-3 * off.residual);
    CHECK(on.rays < 1.01 * off.rays);
    const Run geo = render_run("--method geometric"), geo_off = render_run("--method geometric --dark-history-test off"),
              geo_all = render_run("--method geometric --dark-history-test all");
    INFO("geometric residual: default " << geo.residual << ", off " << geo_off.residual << ", all " << geo_all.residual);
    CHECK(geo.image.rgba == geo_off.image.rgba);
    CHECK(geo.image.rgba != geo_all.image.rgba);
}
