// test_contact_darkening.cpp - the sample issue's leftover (issue 6, carried into issue 7): at 2
// rays per pixel (visibility reuse plus a final shadow ray) under the talk's 1/M normalization,
// geometric spatial reuse darkens the contact shadows (a neighbour's occluded sample is zeroed by
// the final ray but still counts in M); the hybrid, which rejects neighbours whose lobes differ,
// darkens them less. On the built-in contact scene at 192 x 128 (96 x 64 is too noisy: the seeds'
// means of geometric spread from -0.048 to +0.058 there) with 8192 VPLs, the trace's bias_contact
// (sum(L - R) / sum(R) over the pixels with 0 < R < half the mean lit R), averaged over frames
// kFirst..kFrames-1 = 12..23 (after the temporal state settled: measured, the hybrid's bias is flat
// from frame 7), on kSeeds seeds:
//  - geometric's mean is below 0 by more than 3 standard errors (it darkens);
//  - the hybrid's mean minus geometric's, per seed, is above 0 by more than 3 standard errors of
//    that difference (it darkens less: with the history rise on, the default, it is slightly
//    bright instead; measured 2026-12-24: hybrid +0.0031, geometric -0.0057), for the hybrid as
//    shipped;
//  - the talk's hybrid is measured next to them (one seed).
// (tests/sample_vulkan left this out: one frame's image per seed had a 5 % noise in the shadow
// pixels' mean; the mean over 12 frames per seed is far steadier: see the printed errors.)
#include "stability_support.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <vector>

using namespace stab;

namespace {

constexpr int kFrames = 24;
constexpr int kFirst = 12;
const std::vector<uint32_t> kSeeds = {21, 22, 23};
constexpr const char* kCommon = "--rpp 2 --normalization inv_m --vpls 8192";
constexpr const char* kSizeHere = "--width 192 --height 128";

}  // namespace

TEST_CASE("stability_sample: 2 rpp under 1/M - the hybrid darkens contact shadows less than geometric", "[stability_sample][gpu]") {
    struct Variant {
        const char* name;
        const char* args;
    };
    const Variant variants[] = {
        {"geometric", "--method geometric"},
        {"hybrid lobe N0=4 h4 (default)", "--method hybrid"},
        {"hybrid M N0=20 h20 (talk)", "--method hybrid --hybrid-count reservoir --n0 20 --history-cap 20"},
    };
    // (Measured with the previous defaults, N0 = 20 and history cap 20: geometric -0.0172 +- 0.0042,
    // the hybrid minus geometric +0.0079 +- 0.0020. With the shorter history geometric darkens less,
    // -0.0069, and the hybrid minus geometric is +0.0048.)
    std::vector<std::vector<double>> bias;
    for (const Variant& v : variants) {
        std::vector<double> b;
        // The talk's version on one seed (measured next to ours, not asserted: 5.5 s a run here).
        const bool talk = std::string(v.args).find("reservoir") != std::string::npos;
        for (uint32_t seed : kSeeds) {
            if (talk && seed != kSeeds[0]) continue;
            Run r = run_traced("contact", std::string(v.args) + " " + kCommon, kFrames, seed, "", kSizeHere);
            REQUIRE(r.frames.back().contact_pixels > 100);
            b.push_back(masked_mean(r, &Frame::bias_contact, &Frame::contact_pixels, kFirst, kFrames - 1));
        }
        std::printf("contact 2 rpp 1/M %-28s bias_contact (frames %d..%d) %s\n", v.name, kFirst, kFrames - 1, describe(b).c_str());
        bias.push_back(b);
    }
    {
        INFO("geometric bias_contact " << describe(bias[0]));
        CHECK(mean(bias[0]) < -3.0 * standard_error(bias[0]));
    }
    {
        std::vector<double> d;  // the hybrid as shipped (variants[1]) minus geometric, per seed
        for (size_t s = 0; s < kSeeds.size(); ++s) d.push_back(bias[1][s] - bias[0][s]);
        std::printf("contact 2 rpp 1/M %-28s minus geometric: %s\n", variants[1].name, describe(d).c_str());
        INFO(variants[1].name << " bias_contact minus geometric's: " << describe(d));
        CHECK(mean(d) > 3.0 * standard_error(d));
    }
}
