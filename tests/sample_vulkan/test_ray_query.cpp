// test_ray_query.cpp - the sample's ray-query build (--shadow-rays ray-query) against its shader
// BVH (--shadow-rays bvh), on a lavapipe that has VK_KHR_ray_query (Mesa 25 from
// bookworm-backports, unpacked by scripts/install-deps.sh: VGB_RAY_QUERY_ICD). Both trace the
// same triangle array with the same epsilon scheme and skip rule, so the images must be the same
// bit for bit: every built-in scene (the animated one rebuilds the structure each frame), the
// reference mode, visibility in every target, the visibility-aware bias correction, and the DXC
// build. Validation is on for every ray-query run. 96 x 64 pixels, a few frames, 4096 VPLs.
#include "sample_vulkan_support.hpp"

#include <catch2/catch.hpp>

#include <cstring>

using namespace vgb_test;

namespace {

struct Run {
    nlohmann::json record;
    vgb::ImageRGBA image;
};

Run render(const std::string& name, const std::string& args, const std::string& image, bool validate) {
    const std::string out = fresh_dir("rq_" + name);
    INFO(name << ": " << args);
    RunResult r = run_sample("--width 96 --height 64 --warmup 0 --vpls 4096 " + std::string(validate ? "--validate " : "") + args +
                                 " --out '" + out + "'",
                             "", VGB_RAY_QUERY_ICD);
    INFO(r.output);
    REQUIRE(r.status == 0);
    Run run{read_record(out), read_image(out, image)};
    CHECK(run.record["validation_messages"].get<int>() == 0);
    CHECK(run.record["non_finite_values"].get<int>() == 0);
    return run;
}

// Pixels whose RGBA differ in any bit.
size_t differing_pixels(const vgb::ImageRGBA& a, const vgb::ImageRGBA& b) {
    REQUIRE(a.rgba.size() == b.rgba.size());
    size_t n = 0;
    for (size_t i = 0; i < a.rgba.size(); i += 4) n += std::memcmp(&a.rgba[i], &b.rgba[i], 4 * sizeof(float)) != 0;
    return n;
}

// Renders `args` both ways and requires the same image; returns the ray-query run.
Run same_both_ways(const std::string& name, const std::string& args, const std::string& image = "beauty") {
    Run bvh = render(name + "_bvh", args + " --shadow-rays bvh", image, false);
    Run rq = render(name + "_rq", args + " --shadow-rays ray-query", image, true);
    CHECK(bvh.record["shadow_rays"] == "bvh");
    CHECK(rq.record["shadow_rays"] == "ray_query");
    CHECK_FALSE(bvh.record.contains("acceleration_structure_builds"));
    // Lit and shadowed pixels both (a query that never hit, or always did, would not pass).
    double lit = 0;
    for (size_t i = 0; i < size_t(rq.image.width) * rq.image.height; ++i) lit += luminance(rq.image, i) > 0.0;
    CHECK(lit > 0.2 * rq.image.width * rq.image.height);
    CHECK(differing_pixels(bvh.image, rq.image) == 0);
    return rq;
}

}  // namespace

TEST_CASE("sample_vulkan ray queries: the driver has them and --shadow-rays auto takes them", "[sample_vulkan][gpu][ray_query]") {
    Run r = render("auto", "--scene contact --frames 1", "beauty", true);
    CHECK(r.record["shadow_rays"] == "ray_query");
    CHECK(r.record["acceleration_structure_builds"].get<int>() == 1);
    // glslang's HLSL has no ray-query build: auto falls back to the BVH there.
    Run h = render("auto_hlsl", "--scene contact --frames 1 --shader-lang hlsl", "beauty", false);
    CHECK(h.record["shadow_rays"] == "bvh");
}

TEST_CASE("sample_vulkan ray queries: contact and glossy give the BVH's image bit for bit", "[sample_vulkan][gpu][ray_query]") {
    Run contact = same_both_ways("contact", "--scene contact --frames 4 --method hybrid");
    CHECK(contact.record["acceleration_structure_builds"].get<int>() == 1);  // static: built once
    same_both_ways("glossy", "--scene glossy --frames 4 --method pdfsim");
}

TEST_CASE("sample_vulkan ray queries: materials, detail and animated give the BVH's image bit for bit", "[sample_vulkan][gpu][ray_query]") {
    same_both_ways("materials", "--scene materials --frames 3 --method geometric");
    same_both_ways("detail", "--scene detail --frames 3 --method pdfsim");
    // The moving occluder changes the triangles every frame: one build per frame.
    Run animated = same_both_ways("animated", "--scene animated --frames 5 --method hybrid");
    CHECK(animated.record["acceleration_structure_builds"].get<int>() == 5);
}

TEST_CASE("sample_vulkan ray queries: the reference, visibility in every target and the ray-traced bias correction",
          "[sample_vulkan][gpu][ray_query]") {
    same_both_ways("reference", "--scene contact --frames 1 --reference --reference-samples 16", "reference");
    same_both_ways("no_reuse", "--scene contact --frames 3 --method pdfsim --no-visibility-reuse");
    same_both_ways("bias", "--scene animated --frames 3 --method hybrid --normalization pairwise --bias-correction ray_traced --rpp 2");
}

#ifdef VGB_HAVE_DXC
TEST_CASE("sample_vulkan ray queries: the DXC build (shader model 6.5) gives the BVH's image", "[sample_vulkan][gpu][ray_query]") {
    same_both_ways("dxc", "--scene contact --frames 3 --method hybrid --shader-lang dxc");
}
#endif
