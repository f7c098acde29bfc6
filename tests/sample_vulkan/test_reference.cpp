// test_reference.cpp - --reference against the closed form: an unoccluded diffuse floor under one
// rectangle light (scenes/closed_form.json) has radiance albedo / pi * E, E from Lambert's polygon
// formula (scene/rect_irradiance.hpp, double precision). The reference must match it within its
// own stated noise (the per-pixel standard error it writes in alpha) and its RMS error must fall
// as N^-1/2 with the sample count N.
#include "sample_vulkan_support.hpp"

#include "rect_irradiance.hpp"
#include "scene.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace vgb_test;

namespace {

struct Comparison {
    double mean_diff = 0, mean_diff_se = 0, rms = 0, outlier_fraction = 0;
    size_t pixels = 0;
};

Comparison compare_to_closed_form(uint32_t samples, uint32_t seed) {
    const std::string out = fresh_dir("reference_" + std::to_string(samples));
    RunResult r = run_sample("--scene '" + test_scene("closed_form") + "' --width 64 --height 48 --frames 1 --reference --seed " +
                             std::to_string(seed) + " --reference-samples " + std::to_string(samples) + " --out '" + out + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    vgb::ImageRGBA ref = read_image(out, "reference"), pos = read_image(out, "position");
    vgb::Scene scene;
    std::string error;
    REQUIRE(vgb::load_scene(test_scene("closed_form"), scene, error));
    vgb::SceneFrameData fd = vgb::build_frame_data(scene, 0);
    REQUIRE(fd.lights.size() == 1);
    const vgb::SceneRectLight& l = fd.lights[0];
    const glm::dvec3 corner(l.corner.x, l.corner.y, l.corner.z), eu(l.edge_u.x, l.edge_u.y, l.edge_u.z),
        ev(l.edge_v.x, l.edge_v.y, l.edge_v.z);
    const double albedo = 0.8, radiance = 2.0;  // scenes/closed_form.json
    Comparison c;
    double se2 = 0, sq = 0;
    size_t outliers = 0;
    for (size_t i = 0; i < size_t(ref.width) * ref.height; ++i) {
        if (!(pos.rgba[i * 4 + 3] > 0.0f)) continue;  // sky
        glm::dvec3 p(pos.rgba[i * 4], pos.rgba[i * 4 + 1], pos.rgba[i * 4 + 2]);
        double expected = albedo / M_PI * vgb::rect_light_irradiance(p, glm::dvec3(0, 1, 0), corner, eu, ev, radiance);
        double got = luminance(ref, i), se = ref.rgba[i * 4 + 3];
        c.mean_diff += got - expected;
        se2 += double(se) * se;
        sq += (got - expected) * (got - expected);
        if (std::fabs(got - expected) > 4.0 * se + 1e-6 * expected) ++outliers;
        ++c.pixels;
    }
    REQUIRE(c.pixels > 0);
    c.mean_diff /= double(c.pixels);
    c.mean_diff_se = std::sqrt(se2) / double(c.pixels);
    c.rms = std::sqrt(sq / double(c.pixels));
    c.outlier_fraction = double(outliers) / double(c.pixels);
    return c;
}

}  // namespace

TEST_CASE("sample_vulkan: the reference matches Lambert's closed form within its noise and converges as N^-1/2",
          "[sample_vulkan][gpu]") {
    Comparison lo = compare_to_closed_form(32, 1), hi = compare_to_closed_form(512, 2);
    INFO("32 spp: mean diff " << lo.mean_diff << " +- " << lo.mean_diff_se << ", rms " << lo.rms << ", outliers " << lo.outlier_fraction);
    INFO("512 spp: mean diff " << hi.mean_diff << " +- " << hi.mean_diff_se << ", rms " << hi.rms << ", outliers " << hi.outlier_fraction);
    // Unbiased: the image-mean difference within 4 standard errors (4 sigma: a false failure
    // about once in 16000 runs for Gaussian noise), and few pixels beyond 4 of their own errors.
    CHECK(std::fabs(hi.mean_diff) <= 4.0 * hi.mean_diff_se);
    CHECK(std::fabs(lo.mean_diff) <= 4.0 * lo.mean_diff_se);
    CHECK(hi.outlier_fraction <= 0.01);
    // 16x the samples: the RMS error falls by sqrt(16) = 4 (accepted 3 .. 5.3: the RMS over
    // ~3000 pixels has a few percent of noise of its own).
    double ratio = lo.rms / hi.rms;
    INFO("rms ratio " << ratio);
    CHECK(ratio > 3.0);
    CHECK(ratio < 5.3);
}
