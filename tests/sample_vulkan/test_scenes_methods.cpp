// test_scenes_methods.cpp - every built-in scene x every method with the Khronos validation layer
// and synchronization validation on: exit 0, zero validation messages, no NaN or Inf in any
// output, a lit image; plus every normalization and bias-correction mode, the rpp modes and the
// HLSL build once per scene. Small: 64 x 48 pixels, 3 frames, 4096 VPLs.
#include "sample_vulkan_support.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace vgb_test;

namespace {

void check_run(const std::string& scene, const std::string& args) {
    const std::string out = fresh_dir("methods_" + scene);
    INFO("scene " << scene << " " << args);
    RunResult r = run_sample("--scene " + scene + " --validate --width 64 --height 48 --frames 3 --warmup 1 --vpls 4096 " + args +
                             " --out '" + out + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    nlohmann::json rec = read_record(out);
    CHECK(rec["validation_messages"].get<int>() == 0);
    CHECK(rec["non_finite_values"].get<int>() == 0);
    for (const char* name : {"beauty", "lobe_axis", "sharpness", "acceptance", "rejected", "m"}) {
        vgb::ImageRGBA im = read_image(out, name);
        CHECK(vgb::count_non_finite(im) == 0);
    }
    vgb::ImageRGBA beauty = read_image(out, "beauty");
    double sum = 0;
    for (size_t i = 0; i < size_t(beauty.width) * beauty.height; ++i) sum += luminance(beauty, i);
    CHECK(sum > 0.0);
}

void every_method(const std::string& scene) {
    for (const char* m : {"none", "geometric", "material", "lin", "pdfsim", "hybrid"}) check_run(scene, std::string("--method ") + m);
    check_run(scene, "--method hybrid --shader-lang hlsl");
    check_run(scene, "--method pdfsim --normalization pairwise_soft --spatial-lobes previous");
}

}  // namespace

TEST_CASE("sample_vulkan: contact x every method, validation on", "[sample_vulkan][gpu]") {
    every_method("contact");
    // Every normalization and bias-correction mode of the SDK, the rpp modes and the options.
    check_run("contact", "--normalization pairwise");
    check_run("contact", "--normalization pairwise_soft --bias-correction ray_traced");
    check_run("contact", "--normalization pairwise --bias-correction ray_traced --shader-lang hlsl");
    check_run("contact", "--rpp 1.5 --adaptive --writeback");
    check_run("contact", "--rpp 2 --no-visibility-reuse --neighbors 2");
}
TEST_CASE("sample_vulkan: glossy x every method, validation on", "[sample_vulkan][gpu]") { every_method("glossy"); }
TEST_CASE("sample_vulkan: materials x every method, validation on", "[sample_vulkan][gpu]") { every_method("materials"); }
TEST_CASE("sample_vulkan: animated x every method, validation on", "[sample_vulkan][gpu]") { every_method("animated"); }

// Debian 12's lavapipe (Mesa 22.3) has no VK_KHR_ray_query: asked for, ray queries are a clear
// runtime error; auto traces through the shader BVH (test_ray_query.cpp runs them on a driver
// that has them).
TEST_CASE("sample_vulkan: --shadow-rays without ray queries on the device", "[sample_vulkan][gpu]") {
    const std::string out = fresh_dir("no_ray_query");
    RunResult r = run_sample("--scene contact --width 32 --height 24 --frames 1 --vpls 1024 --shadow-rays ray-query --out '" + out + "'");
    INFO(r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find("VK_KHR_ray_query") != std::string::npos);
    RunResult a = run_sample("--scene contact --width 32 --height 24 --frames 1 --vpls 1024 --out '" + out + "'");
    INFO(a.output);
    REQUIRE(a.status == 0);
    CHECK(read_record(out)["shadow_rays"] == "bvh");
}

// --spatial-lobes previous (FrameContext SpatialLobes::previous_frame): the spatial pass compares
// the lobe states of the previous frame (the history slot) instead of this frame's, so the image
// changes; the record says which.
TEST_CASE("sample_vulkan: --spatial-lobes previous compares the previous frame's lobe states", "[sample_vulkan][gpu]") {
    std::vector<float> images[2];
    const char* which[2] = {"current", "previous"};
    for (int k = 0; k < 2; ++k) {
        const std::string out = fresh_dir(std::string("spatial_lobes_") + which[k]);
        RunResult r = run_sample("--scene contact --width 64 --height 48 --frames 4 --vpls 4096 --method pdfsim --spatial-lobes " +
                                 std::string(which[k]) + " --out '" + out + "'");
        INFO(r.output);
        REQUIRE(r.status == 0);
        CHECK(read_record(out)["spatial_lobes"] == which[k]);
        images[k] = read_image(out, "beauty").rgba;
    }
    REQUIRE(images[0].size() == images[1].size());
    size_t differ = 0;
    for (size_t i = 0; i < images[0].size(); ++i) differ += images[0][i] != images[1][i];
    CHECK(differ > 0);
}
