// test_paired_timing.cpp - the interleaved timings after the last frame, on the same inputs in one
// submission: --paired-spatial-timing N (issue 7's frame-time ratio: the spatial pass against the
// geometric heuristic's, N pairs) and --neighbor-scaling-timing R (the spatial pass at k = 0..8
// neighbours, R rounds). What can be asserted without timing anything: the records hold N pairs
// and R rounds of positive milliseconds, a ratio inside its own interval, a line through the
// profile; the outputs are those of the same run without the options (the timings run after they
// are read), validation stays silent. The statistics themselves: test_neighbor_scaling.cpp.
#include "sample_vulkan_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace vgb_test;

TEST_CASE("sample_vulkan: --paired-spatial-timing and --neighbor-scaling-timing record their timings and leave the "
          "outputs unchanged", "[sample_vulkan][gpu]") {
    const std::string base = "--scene contact --width 48 --height 32 --frames 3 --warmup 1 --vpls 4096 --method hybrid --validate";
    const std::string plain_dir = fresh_dir("paired_plain"), paired_dir = fresh_dir("paired_on");
    RunResult plain = run_sample(base + " --out '" + plain_dir + "'");
    INFO(plain.output);
    REQUIRE(plain.status == 0);
    RunResult paired = run_sample(base + " --paired-spatial-timing 5 --neighbor-scaling-timing 3 --out '" + paired_dir + "'");
    INFO(paired.output);
    REQUIRE(paired.status == 0);

    const nlohmann::json a = read_record(plain_dir), b = read_record(paired_dir);
    CHECK_FALSE(a.contains("paired_spatial"));
    REQUIRE(b.contains("paired_spatial"));
    CHECK(b["validation_messages"].get<int>() == 0);
    const nlohmann::json& p = b["paired_spatial"];
    CHECK(p["pairs"].get<int>() == 5);
    CHECK(p["baseline_heuristic"].get<std::string>() == "geometric");
    REQUIRE(p["ms"].size() == 5);
    REQUIRE(p["baseline_ms"].size() == 5);
    for (size_t i = 0; i < 5; ++i) {
        CHECK(p["ms"][i].get<double>() > 0.0);
        CHECK(p["baseline_ms"][i].get<double>() > 0.0);
    }
    const double ratio = p["ratio"].get<double>();
    CHECK(std::isfinite(ratio));
    CHECK(p["ratio_ci95"][0].get<double>() <= ratio);
    CHECK(ratio <= p["ratio_ci95"][1].get<double>());
    CHECK(p["frame_ratio"].get<double>() > 0.0);

    CHECK_FALSE(a.contains("neighbor_scaling"));
    REQUIRE(b.contains("neighbor_scaling"));
    const nlohmann::json& n = b["neighbor_scaling"];
    CHECK(n["rounds"].get<int>() == 3);
    CHECK(n["neighbors"] == nlohmann::json({0, 1, 2, 3, 4, 5, 6, 7, 8}));
    REQUIRE(n["ms"].size() == 9);
    REQUIRE(n["ms_profile"].size() == 9);
    for (size_t k = 0; k < 9; ++k) {
        REQUIRE(n["ms"][k].size() == 3);
        for (const auto& v : n["ms"][k]) CHECK(v.get<double>() > 0.0);
        CHECK(n["ms_profile"][k].get<double>() > 0.0);
    }
    CHECK(std::isfinite(n["per_neighbor_ms"].get<double>()));
    CHECK(std::isfinite(n["intercept_ms"].get<double>()));

    // The images were read before the extra dispatches overwrote the final reservoirs and the
    // spatial pass's debug views (acceptance, rejected, M).
    for (const char* name : {"beauty", "acceptance", "rejected", "m", "age"}) {
        INFO("image " << name);
        const vgb::ImageRGBA x = read_image(plain_dir, name), y = read_image(paired_dir, name);
        CHECK(x.rgba == y.rgba);
    }
}
