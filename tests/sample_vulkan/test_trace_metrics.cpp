// test_trace_metrics.cpp - the trace's host metrics (integration_samples/vulkan_gbuffer/
// trace_metrics.cpp) on hand-made images whose answers are worked out here by hand: the parts the
// GPU test cannot recompute from one frame's images (flicker, the changed mask and its 8-frame
// window, the age bins, the summary's rules), and the -1 conventions. No GPU.
#include "trace_metrics.hpp"

#include <catch2/catch.hpp>

#include <vector>

namespace {

// A w x 1 strip: grey beauty and reference per pixel, all at depth 1 on the plane z = 0.
struct Strip {
    std::vector<float> beauty, reference, position, normal, age;
    explicit Strip(size_t w) : beauty(w * 4, 0.0f), reference(w * 4, 0.0f), position(w * 4, 0.0f), normal(w * 4, 0.0f), age(w * 4, 0.0f) {
        for (size_t i = 0; i < w; ++i) {
            position[i * 4 + 0] = float(i);
            position[i * 4 + 3] = 1.0f;  // depth 1: a surface
            normal[i * 4 + 3] = 0.5f;    // not glossy
            age[i * 4] = 5.0f;
        }
    }
    void set(size_t i, float a, float r) {
        for (int k = 0; k < 3; ++k) beauty[i * 4 + k] = a, reference[i * 4 + k] = r;
    }
    vgb::TraceFrameImages images() const {
        vgb::TraceFrameImages t;
        t.beauty = beauty.data();
        t.reference = reference.data();
        t.position = position.data();
        t.normal = normal.data();
        t.age = age.data();
        return t;
    }
};

}  // namespace

TEST_CASE("sample_vulkan: trace metrics on hand-made strips (smape, bias, masks, flicker, changed window, age, summary)",
          "[sample_vulkan]") {
    vgb::ErrorTrace trace(4, 1);
    Strip s(4);
    // Frame 0: pixel 0 a = 2, r = 1; pixel 1 a = r = 1; pixel 2 a = r = 0 (both 0: smape 0);
    // pixel 3 is sky (excluded everywhere). Grey, so L = value and every channel alike.
    s.set(0, 2.0f, 1.0f);
    s.set(1, 1.0f, 1.0f);
    s.set(2, 0.0f, 0.0f);
    s.set(3, 9.0f, 1.0f);
    s.position[3 * 4 + 3] = 0.0f;
    s.normal[1 * 4 + 3] = 0.3f;  // glossy (<= 0.3 compared in float)
    s.age[2 * 4] = 1.0f;         // young
    vgb::TraceFrameMetrics m0 = trace.add_frame(0, s.images(), 1.5);
    CHECK(m0.surface_pixels == 3);
    CHECK(m0.smape == Approx((2.0 * 1.0 / 3.0 + 0.0 + 0.0) / 3.0));  // pixel 0: 2|2-1|/(2+1)
    CHECK(m0.relmse == Approx((1.0 / 1.01) / 3.0));
    CHECK(m0.bias == Approx((1.0 + 0.0 + 0.0) / 2.0));
    // Contact: 0 < R < 0.5 * mean(R > 0) = 0.5: none (R is 1, 1, 0).
    CHECK(m0.contact_pixels == 0);
    CHECK(m0.smape_contact == -1.0);
    CHECK(m0.bias_contact == -1.0);
    CHECK(m0.glossy_pixels == 1);
    CHECK(m0.smape_glossy == 0.0);
    CHECK(m0.young_pixels == 1);
    CHECK(m0.smape_young == 0.0);
    CHECK(m0.flicker == -1.0);  // frame 0
    CHECK(m0.changed_pixels == 0);

    // Frame 1: pixel 0's reference drops to 0.2 (an 80 % change: changed, not static), pixel 1
    // flickers 1 -> 3 with the same reference (static: flicker 2|3-1|/(3+1) = 1), pixel 2 stays
    // black (static, flicker 0 where both are 0). Contact: mean R over R > 0 = (0.2 + 1) / 2 =
    // 0.6, so R = 0.2 < 0.3 is a contact pixel.
    s.set(0, 0.2f, 0.2f);
    s.set(1, 3.0f, 1.0f);
    vgb::TraceFrameMetrics m1 = trace.add_frame(1, s.images(), 2.5);
    CHECK(m1.flicker == Approx((1.0 + 0.0) / 2.0));
    CHECK(m1.changed_pixels == 1);
    CHECK(m1.smape_changed == 0.0);
    CHECK(m1.darkened_pixels == 1);  // pixel 0's reference fell
    CHECK(m1.smape_darkened == 0.0);
    CHECK(m1.brightened_pixels == 0);
    CHECK(m1.smape_brightened == -1.0);
    CHECK(m1.bias_brightened == -1.0);
    CHECK(m1.contact_pixels == 1);
    CHECK(m1.bias_contact == 0.0);
    // A moved primary hit is not static: move pixel 2 by 2e-3 x its depth, and no pixel is left.
    s.position[2 * 4 + 0] += 2e-3f;
    s.set(1, 1.0f, 2.0f);  // pixel 1's reference changes 100 %: not static, changed
    s.set(0, 0.2f, 0.3f);  // pixel 0's reference changes 33 %: not static (> 2 %), changed again
    vgb::TraceFrameMetrics m2 = trace.add_frame(2, s.images(), 3.5);
    CHECK(m2.flicker == -1.0);
    CHECK(m2.changed_pixels == 2);
    // Both latest changes made R brighter (pixel 0's earlier fall no longer counts): bias over
    // them sum(L - R) / sum(R) = ((0.2 - 0.3) + (1 - 2)) / (0.3 + 2).
    CHECK(m2.brightened_pixels == 2);
    CHECK(m2.darkened_pixels == 0);
    CHECK(m2.bias_darkened == -1.0);
    CHECK(m2.bias_brightened == Approx((-0.1 - 1.0) / 2.3));
    // The window: pixel 0 last changed at frame 2 and pixel 1 at frame 2; with nothing changing
    // any more they stay "changed" while the pair (1, 2) is among the last 8 frames, i.e. up to
    // frame 2 + 6 = 8, and are out at frame 9.
    size_t last_changed = 0;
    for (uint32_t f = 3; f <= 9; ++f) {
        vgb::TraceFrameMetrics m = trace.add_frame(f, s.images(), 1.0);
        if (f == 8) CHECK(m.changed_pixels == 2);
        last_changed = m.changed_pixels;
        if (f >= 3) CHECK(m.flicker == 0.0);  // static again, same beauty
    }
    CHECK(last_changed == 0);

    const nlohmann::json j = trace.to_json(64, 2);
    CHECK(j["frames"].size() == 10);
    // Age bins: pixels 0 and 1 have age 5 in every frame, pixel 2 age 1 (the sky pixel none).
    CHECK(j["age"][0]["pixels"] == 10);
    CHECK(j["age"][4]["pixels"] == 20);
    CHECK(j["age"][1]["pixels"] == 0);
    CHECK(j["age"][1]["smape"] == -1.0);
    // Summary over frames 2 .. 9: flicker averages its values >= 0 (frames 3 .. 9: all 0), the
    // contact smape only frames with contact pixels, frame_ms all of them.
    CHECK(j["summary"]["flicker"] == 0.0);
    CHECK(j["summary"]["frame_ms"].get<double>() == Approx((3.5 + 7 * 1.0) / 8.0));
    CHECK(j["summary"]["frames_averaged"] == 8);
    // The changed pixels' split reaches the JSON: frame 1 darkened pixel 0, frame 2 brightened
    // both; from frame 2 on no latest change is a fall, so the summary's darkened mask is empty
    // in every averaged frame (-1) and the brightened one is not.
    CHECK(j["frames"][1]["darkened_pixels"] == 1);
    CHECK(j["frames"][1]["brightened_pixels"] == 0);
    CHECK(j["frames"][2]["brightened_pixels"] == 2);
    CHECK(j["frames"][2]["bias_brightened"].get<double>() == Approx((-0.1 - 1.0) / 2.3));
    CHECK(j["summary"]["darkened_pixels"].get<double>() == 0.0);
    CHECK(j["summary"]["smape_darkened"].get<double>() == -1.0);
    CHECK(j["summary"]["brightened_pixels"].get<double>() > 0.0);
    CHECK(j["summary"]["bias_brightened"].get<double>() == Approx((-0.1 - 1.0) / 2.3));
    // recover_frames: steady = mean smape of the last max(1, 10 / 4) = 2 frames; frames 2 .. 9
    // are the same images, so frame 2 is the first within 10 % (frames 0 and 1 are further off).
    const double steady = j["frames"][9]["smape"].get<double>();
    CHECK(j["summary"]["steady_smape"].get<double>() == Approx(steady));
    int64_t expect = -1;
    for (int64_t f = 0; f < 10 && expect < 0; ++f)
        if (j["frames"][size_t(f)]["smape"].get<double>() <= 1.1 * steady) expect = f;
    CHECK(j["summary"]["recover_frames"] == expect);
}

TEST_CASE("sample_vulkan: the signed error is L - R with the 99th percentile of |L - R| as its scale", "[sample_vulkan]") {
    Strip s(100);
    for (size_t i = 0; i < 100; ++i) s.set(i, float(i + 1) * 0.01f, 0.0f);  // |L - R| = 0.01 .. 1.00
    vgb::SignedErrorImages e = vgb::signed_error_images(s.images(), 100, 1);
    CHECK(e.scale == Approx(0.99));  // nearest rank: the 99th of 100
    CHECK(e.linear.rgba[0] == Approx(0.01));
    CHECK(e.view.rgba[99 * 4 + 0] == Approx(180.0 / 255.0));  // beyond the scale: full red
    CHECK(e.view.rgba[99 * 4 + 2] == Approx(38.0 / 255.0));
}
