// test_few_samples.cpp - issue 7 on the Vulkan sample: with counts of 1 everywhere the hybrid is
// the geometric heuristic. scenes/flip_camera.json turns the camera between two views that share
// no surface at every frame, so every pixel is disoccluded every frame: every lobe count and
// every reservoir M entering the spatial pass is 1 (asserted through the trace: every pixel is
// young, age 1, in every frame), and c = clamp((min(n_a, n_b) - 1) / N0, 0, 1) = 0. Then the
// hybrid's weight is the geometric one bit for bit (pdfsim_accept_hybrid(g, s, 0) = g, g in
// {0, 1}), and neither test draws random numbers, so the images must be identical: beauty.exr
// and m.exr of the last frame compared exactly, for the hybrid driven by the lobe count (default)
// (N0 = 4) and by the reservoir's M (the talk's, N0 = 20, history cap 20), and N0 = 1. That the comparison can fail:
// --method none (accept every neighbour) gives a different image here (asserted too).
#include "stability_support.hpp"

#include "sample_vulkan_support.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

using namespace stab;

namespace {

constexpr const char* kScene = "flip_camera.json";
constexpr int kFrames = 6;  // the scene's keyframes flip the view at frames 1..5
constexpr uint32_t kSeed = 5;

// Pixels whose RGBA differs at all between two images of one size.
size_t differing_pixels(const vgb::ImageRGBA& a, const vgb::ImageRGBA& b) {
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    size_t n = 0;
    for (size_t i = 0; i < size_t(a.width) * a.height; ++i)
        for (int k = 0; k < 4; ++k)
            if (a.rgba[i * 4 + k] != b.rgba[i * 4 + k]) {
                ++n;
                break;
            }
    return n;
}

}  // namespace

TEST_CASE("stability_sample: few samples - with counts of 1 everywhere the hybrid equals geometric", "[stability_sample][gpu]") {
    const Run geo = run_traced(kScene, "--method geometric", kFrames, kSeed);
    // Every pixel is fresh in every frame (the scene does what it says).
    long surface = 0;
    for (const Frame& f : geo.frames) {
        INFO("frame " << f.frame << ": " << f.young_pixels << " young of " << f.surface_pixels << " surface pixels");
        REQUIRE(f.surface_pixels > 3000);
        REQUIRE(f.young_pixels == f.surface_pixels);
        surface += f.surface_pixels;
    }
    INFO("age histogram bin 1: " << geo.age[0].pixels << " of " << surface << " pixel-frames");
    REQUIRE(geo.age[0].pixels == surface);

    const vgb::ImageRGBA geo_beauty = vgb_test::read_image(geo.dir, "beauty"), geo_m = vgb_test::read_image(geo.dir, "m");
    for (const char* variant : {"--method hybrid", "--method hybrid --hybrid-count reservoir --n0 20 --history-cap 20", "--method hybrid --n0 1"}) {
        // The shipped variant with the trace: every frame's SMAPE must be geometric's too (the
        // images compared are the last frame's; with no history, earlier frames do not feed it).
        const bool traced = std::string(variant) == "--method hybrid";
        const Run h = traced ? run_traced(kScene, variant, kFrames, kSeed) : run_plain(kScene, variant, kFrames, kSeed);
        const size_t d_beauty = differing_pixels(vgb_test::read_image(h.dir, "beauty"), geo_beauty);
        const size_t d_m = differing_pixels(vgb_test::read_image(h.dir, "m"), geo_m);
        std::printf("few samples: %-40s pixels differing from geometric: beauty %zu, m %zu (of %ld)\n", variant, d_beauty, d_m,
                    geo.frames.back().surface_pixels);
        INFO(variant << ": pixels differing from geometric: beauty " << d_beauty << ", m " << d_m);
        CHECK(d_beauty == 0);
        CHECK(d_m == 0);
        if (traced)
            for (size_t f = 0; f < h.frames.size(); ++f) CHECK(h.frames[f].smape == geo.frames[f].smape);
    }
    // The comparison is not vacuous: accepting every neighbour changes the image.
    const Run none = run_plain(kScene, "--method none", kFrames, kSeed);
    const size_t d_none = differing_pixels(vgb_test::read_image(none.dir, "beauty"), geo_beauty);
    std::printf("few samples: --method none differs from geometric in %zu pixels\n", d_none);
    CHECK(d_none > 100);
}
