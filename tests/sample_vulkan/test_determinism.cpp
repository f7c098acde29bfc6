// test_determinism.cpp - the same seed gives bit-identical images on two runs (another seed does
// not); the HLSL build gives the GLSL build's image within a stated tolerance, with and without
// presampled light tiles; the rays per pixel printed match the --rpp asked.
#include "sample_vulkan_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

using namespace vgb_test;

namespace {
const char* kArgs = "--scene contact --width 64 --height 48 --frames 3 --warmup 1 --vpls 16384 --method hybrid";

vgb::ImageRGBA render(const std::string& name, const std::string& extra) {
    const std::string out = fresh_dir(name);
    RunResult r = run_sample(std::string(kArgs) + " " + extra + " --out '" + out + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    return read_image(out, "beauty");
}
}  // namespace

TEST_CASE("sample_vulkan: the same seed gives bit-identical images and another seed does not", "[sample_vulkan][gpu]") {
    vgb::ImageRGBA a = render("seed3_a", "--seed 3"), b = render("seed3_b", "--seed 3"), c = render("seed4", "--seed 4");
    REQUIRE(a.rgba.size() == b.rgba.size());
    CHECK(a.rgba == b.rgba);
    CHECK(a.rgba != c.rgba);
}

namespace {
void check_agree(const vgb::ImageRGBA& g, const vgb::ImageRGBA& h) {
    REQUIRE(g.rgba.size() == h.rgba.size());
    // Both front ends compile the same portable text, so the images should agree to rounding; a
    // last-bit difference can flip one reservoir's pick, which changes that pixel (and, through
    // reuse, a few others) by O(1). Stated tolerance: at most 2 % of the pixels differ by more
    // than 1e-3 relative, and the mean luminance agrees within 0.5 %.
    size_t n = size_t(g.width) * g.height, differ = 0;
    double sg = 0, sh = 0;
    for (size_t i = 0; i < n; ++i) {
        double lg = luminance(g, i), lh = luminance(h, i);
        sg += lg;
        sh += lh;
        if (std::fabs(lg - lh) > 1e-3 * std::max(std::fabs(lg), 1e-3)) ++differ;
    }
    INFO("pixels differing: " << differ << " of " << n << ", mean luminance glsl " << sg / n << " hlsl " << sh / n);
    CHECK(double(differ) <= 0.02 * double(n));
    CHECK(std::fabs(sg - sh) <= 0.005 * sg);
}
}  // namespace

TEST_CASE("sample_vulkan: the HLSL builds (glslang and DXC) give the GLSL build's image", "[sample_vulkan][gpu]") {
    vgb::ImageRGBA g = render("lang_glsl", "--seed 5 --shader-lang glsl");
    check_agree(g, render("lang_hlsl", "--seed 5 --shader-lang hlsl"));
#ifdef VGB_HAVE_DXC
    check_agree(g, render("lang_dxc", "--seed 5 --shader-lang dxc"));
#endif
}

// The presampling pass is one more shader of the same text: with --light-tiles the three builds
// agree as above, and the tiles are really read (the image differs from the alias table's, the
// record names the tiles and times the pass).
TEST_CASE("sample_vulkan: with presampled light tiles the HLSL builds give the GLSL build's image", "[sample_vulkan][gpu]") {
    const std::string tiles = "--seed 5 --light-tiles 8 --light-tile-size 64";
    vgb::ImageRGBA g = render("tiles_glsl", tiles + " --shader-lang glsl");
    check_agree(g, render("tiles_hlsl", tiles + " --shader-lang hlsl"));
#ifdef VGB_HAVE_DXC
    check_agree(g, render("tiles_dxc", tiles + " --shader-lang dxc"));
#endif
    CHECK(g.rgba != render("tiles_off", "--seed 5 --shader-lang glsl").rgba);
    const std::string out = fresh_dir("tiles_record");
    RunResult r = run_sample(std::string(kArgs) + " " + tiles + " --validate --out '" + out + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    nlohmann::json rec = read_record(out);
    CHECK(rec["light_tiles"].get<int>() == 8);
    CHECK(rec["light_tile_size"].get<int>() == 64);
    CHECK(rec["validation_messages"].get<int>() == 0);
    REQUIRE(rec["pass_ms_median"].contains("presample"));
    CHECK(rec["pass_ms_median"]["presample"].get<double>() > 0.0);
}

TEST_CASE("sample_vulkan: rays per pixel traced follow --rpp", "[sample_vulkan][gpu]") {
    // Each surface pixel with a sample traces the visibility-reuse ray, and the final ray on the
    // 2x2 rotating mask for (rpp - 1) of the pixels; pixels without any light sample trace none.
    // That is the budget without the dark-history test (--dark-history-test off). The default adds
    // its one ray only in pixels whose lobe has seen no light, whose own sample was occluded and
    // whose history holds a sample (params.h PDFSIM_VISIBILITY_REUSE_DARK_HISTORY): a few, so at
    // most 1 % of a ray per pixel more here (measured: 1.0007 at rpp 1).
    for (const char* rpp : {"1", "1.5", "2"}) {
        auto traced_of = [&](const std::string& extra, const std::string& tag) {
            const std::string out = fresh_dir(std::string("rpp_") + rpp + tag);
            RunResult r = run_sample(std::string(kArgs) + " --rpp " + rpp + extra + " --out '" + out + "'");
            INFO(r.output);
            REQUIRE(r.status == 0);
            return read_record(out)["rpp_traced"].get<double>();
        };
        const double off = traced_of(" --dark-history-test off", "_off"), traced = traced_of("", "");
        const double asked = std::stod(rpp);
        INFO("rpp " << rpp << " traced " << off << " without the dark-history test, " << traced << " with it");
        CHECK(off <= asked + 1e-9);
        CHECK(off >= asked - 0.05);
        CHECK(traced >= off);
        CHECK(traced <= off + 0.01);
    }
}

TEST_CASE("sample_vulkan: --export writes the scene as rendered and relative paths are relative to the working directory",
          "[sample_vulkan][gpu]") {
    const std::string dir = fresh_dir("export_run");
    RunResult r = run_sample(std::string(kArgs) + " --frames 2 --out rel_out --export rel_scene", dir);
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK(r.output.find("output: " + dir + "/rel_out") != std::string::npos);  // printed absolute
    for (const std::string f : {"/rel_out/record.json", "/rel_out/beauty.exr", "/rel_scene/scene.ply", "/rel_scene/scene.json"}) {
        std::FILE* fp = std::fopen((dir + f).c_str(), "rb");
        INFO(f);
        CHECK(fp != nullptr);
        if (fp) std::fclose(fp);
    }
}
