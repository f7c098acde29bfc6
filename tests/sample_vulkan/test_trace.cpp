// test_trace.cpp - the error trace (--trace-reference, issue 7). The record's numbers for the last
// frame are computed again here, in double, from the images the sample wrote (beauty, reference,
// position, normal, age), with the formulas written out again (not the sample's code); the
// reference cache is read on a second run and changes nothing; the reference does not depend on
// --seed or on the variant knobs; the knobs reach the record's "params"; the trace adds no
// validation message. The animated scene: its moving box disoccludes pixels (young pixels), its
// blue objects have roughness 0.3 (glossy pixels) and its shadows give contact pixels.
#include "sample_vulkan_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <thread>
#include <vector>

using namespace vgb_test;

namespace {

const std::string kArgs = "--scene animated --width 64 --height 48 --frames 5 --warmup 2 --vpls 4096 --trace-reference 64";

nlohmann::json run_trace(const std::string& out, const std::string& extra) {
    RunResult r = run_sample(kArgs + " " + extra + " --out '" + out + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    return read_record(out);
}

double smape_term(double a, double r) {
    const double d = std::fabs(a) + std::fabs(r);
    return d > 0.0 ? 2.0 * std::fabs(a - r) / d : 0.0;
}

// One pixel set's sums, as the contract defines them.
struct Sums {
    double smape = 0, relmse = 0, diff = 0, ref = 0;
    size_t pixels = 0;
};

void add(Sums& s, const float* a, const float* r, double lum_a, double lum_r) {
    for (int k = 0; k < 3; ++k) {
        s.smape += smape_term(a[k], r[k]);
        const double e = double(a[k]) - double(r[k]);
        s.relmse += e * e / (double(r[k]) * double(r[k]) + 0.01);
    }
    s.diff += lum_a - lum_r;
    s.ref += lum_r;
    ++s.pixels;
}

double smape_of(const Sums& s) { return s.pixels ? s.smape / (3.0 * double(s.pixels)) : -1.0; }
double bias_of(const Sums& s) { return s.pixels ? (s.ref > 0 ? s.diff / s.ref : 0.0) : -1.0; }

void check_close(const nlohmann::json& f, const char* name, double expected) {
    INFO(name << ": record " << f[name].get<double>() << ", recomputed " << expected);
    CHECK(f[name].get<double>() == Approx(expected).epsilon(1e-9).margin(1e-12));
}

}  // namespace

TEST_CASE("sample_vulkan: trace errors of the last frame equal a computation from its images, and the cache is read back",
          "[sample_vulkan][gpu]") {
    const std::string cache = fresh_dir("trace_cache"), out = fresh_dir("trace_a");
    const nlohmann::json rec = run_trace(out, "--seed 3 --reference-cache '" + cache + "'");
    REQUIRE(rec.contains("trace"));
    const nlohmann::json& t = rec["trace"];
    REQUIRE(t["frames"].size() == 5);
    CHECK(t["reference_samples"] == 64);
    CHECK(t["reference_cache_hits"] == 0);  // a fresh cache
    const nlohmann::json& last = t["frames"].back();

    vgb::ImageRGBA beauty = read_image(out, "beauty"), ref = read_image(out, "reference"), pos = read_image(out, "position"),
                   normal = read_image(out, "normal"), age = read_image(out, "age"), signed_error = read_image(out, "signed_error");
    const size_t n = size_t(beauty.width) * beauty.height;
    REQUIRE(ref.rgba.size() == n * 4);
    std::vector<double> lum_a(n), lum_r(n);
    double lit = 0;
    size_t lit_pixels = 0;
    for (size_t i = 0; i < n; ++i) {
        lum_a[i] = luminance(beauty, i);
        lum_r[i] = luminance(ref, i);
        if (pos.rgba[i * 4 + 3] > 0.0f && lum_r[i] > 0.0) lit += lum_r[i], ++lit_pixels;
    }
    REQUIRE(lit_pixels > 0);
    const double mean_lit = lit / double(lit_pixels);
    Sums all, lit_only, contact, glossy, young;
    std::vector<double> magnitude;
    double worst_signed = 0;
    for (size_t i = 0; i < n; ++i) {
        if (!(pos.rgba[i * 4 + 3] > 0.0f)) continue;  // sky
        const float* a = &beauty.rgba[i * 4];
        const float* r = &ref.rgba[i * 4];
        add(all, a, r, lum_a[i], lum_r[i]);
        if (lum_r[i] > 0.0) add(lit_only, a, r, lum_a[i], lum_r[i]);
        if (lum_r[i] > 0.0 && lum_r[i] < 0.5 * mean_lit) add(contact, a, r, lum_a[i], lum_r[i]);
        if (normal.rgba[i * 4 + 3] <= 0.3f) add(glossy, a, r, lum_a[i], lum_r[i]);
        if (age.rgba[i * 4] <= 2.0f) add(young, a, r, lum_a[i], lum_r[i]);
        magnitude.push_back(std::fabs(lum_a[i] - lum_r[i]));
        worst_signed = std::max(worst_signed, std::fabs(double(signed_error.rgba[i * 4]) - (lum_a[i] - lum_r[i])));
    }
    // Every mask must be non-empty, or its comparison below would test nothing.
    INFO("surface " << all.pixels << ", contact " << contact.pixels << ", glossy " << glossy.pixels << ", young " << young.pixels);
    REQUIRE(contact.pixels > 0);
    REQUIRE(glossy.pixels > 0);
    REQUIRE(young.pixels > 0);
    CHECK(last["surface_pixels"] == all.pixels);
    CHECK(last["contact_pixels"] == contact.pixels);
    CHECK(last["glossy_pixels"] == glossy.pixels);
    CHECK(last["young_pixels"] == young.pixels);
    check_close(last, "smape", smape_of(all));
    check_close(last, "relmse", all.relmse / (3.0 * double(all.pixels)));
    check_close(last, "bias", bias_of(all));
    check_close(last, "smape_contact", smape_of(contact));
    check_close(last, "bias_contact", bias_of(contact));
    check_close(last, "smape_glossy", smape_of(glossy));
    check_close(last, "bias_glossy", bias_of(glossy));
    check_close(last, "smape_young", smape_of(young));
    REQUIRE(lit_only.pixels < all.pixels);  // some surface pixels have R = 0 (8 of 2624 here), else smape_lit = smape tests nothing
    CHECK(last["lit_pixels"] == lit_only.pixels);
    CHECK(lit_only.pixels == lit_pixels);
    check_close(last, "smape_lit", smape_of(lit_only));
    // signed_error.exr holds L - R (float), its PNG's scale is the 99th percentile of |L - R|.
    CHECK(worst_signed <= 1e-6);
    std::sort(magnitude.begin(), magnitude.end());
    const double p99 = magnitude[size_t(std::ceil(0.99 * double(magnitude.size()))) - 1];
    CHECK(rec["signed_error_scale"].get<double>() == Approx(p99).epsilon(1e-12));
    CHECK(p99 > 0.0);

    // The per-frame rules that need no image: frame 0 has no flicker; the summary is the mean
    // over frames >= warmup (2); recover_frames is the first frame within 10 % of the last
    // max(1, 5 / 4) = 1 frame's smape.
    CHECK(t["frames"][0]["flicker"] == -1.0);
    double smape_mean = 0;
    for (size_t f = 2; f < 5; ++f) smape_mean += t["frames"][f]["smape"].get<double>() / 3.0;
    CHECK(t["summary"]["smape"].get<double>() == Approx(smape_mean).epsilon(1e-12));
    int64_t recover = -1;
    for (size_t f = 0; f < 5 && recover < 0; ++f)
        if (t["frames"][f]["smape"].get<double>() <= 1.1 * last["smape"].get<double>()) recover = int64_t(f);
    CHECK(t["summary"]["recover_frames"] == recover);
    size_t age_pixels = 0;
    for (const nlohmann::json& a : t["age"]) age_pixels += a["pixels"].get<size_t>();
    size_t surface_total = 0;
    for (const nlohmann::json& f : t["frames"]) surface_total += f["surface_pixels"].get<size_t>();
    CHECK(t["age"].size() == 16);
    CHECK(age_pixels == surface_total);  // every surface pixel of every frame in one age bin

    // The same run again with the same cache: every reference is read (hits = frames) and every
    // error is the same.
    const std::string out2 = fresh_dir("trace_b");
    const nlohmann::json rec2 = run_trace(out2, "--seed 3 --reference-cache '" + cache + "'");
    CHECK(rec2["trace"]["reference_cache_hits"] == 5);
    CHECK(rec2["reference_cache_hits"] == 5);
    for (size_t f = 0; f < 5; ++f) {
        nlohmann::json a = t["frames"][f], b = rec2["trace"]["frames"][f];
        CHECK(b["reference_cached"] == true);
        for (const char* timing : {"frame_ms", "reference_ms", "reference_cached"}) a.erase(timing), b.erase(timing);
        INFO("frame " << f);
        CHECK(a == b);
    }
    CHECK(read_image(out2, "reference").rgba == ref.rgba);
}

TEST_CASE("sample_vulkan: the trace reference ignores --seed and the variant knobs, which reach the record, with no validation message",
          "[sample_vulkan][gpu]") {
    const std::string a = fresh_dir("trace_seed5"), b = fresh_dir("trace_seed6_knobs");
    const nlohmann::json ra = run_trace(a, "--seed 5");
    const nlohmann::json rb = run_trace(b, "--seed 6 --validate --hybrid-count reservoir --n0 7 --moving-light-lambda 0 --estimator-cap 2 "
                                           "--history-cap 5 --alpha 40 --beta 12 --acceptance hard --estimator-sample independent "
                                           "--history-rise-ratio 1.5");
    // Both references rendered (no cache), with other seeds and other knobs: identical.
    CHECK(ra["trace"]["reference_cache_hits"] == 0);
    CHECK(rb["trace"]["reference_cache_hits"] == 0);
    CHECK(read_image(a, "reference").rgba == read_image(b, "reference").rgba);
    CHECK(read_image(a, "beauty").rgba != read_image(b, "beauty").rgba);  // the seed and knobs did change the frame
    // Age (debug plane 2) counts frames of history: a pixel never disoccluded has age 5 after 5
    // frames, the box's disocclusions less, and no surface pixel is below 1 or above 5, in both
    // runs (run a keeps the moving-light reduction, which shortens the lobe count but not the
    // age). The lobe count (lobe_count.exr) is never above the age: it starts with the history and
    // restarts at a lobe's first visible sample. Run b caps the estimator at 2 frames, so there the
    // count stays at 3 or below while the age reaches 5: an age view that showed the count fails.
    for (const std::string& dir : {a, b}) {
        vgb::ImageRGBA age = read_image(dir, "age"), count = read_image(dir, "lobe_count"), pos = read_image(dir, "position");
        size_t surface = 0, full = 0, out_of_range = 0, count_above = 0;
        for (size_t i = 0; i < size_t(age.width) * age.height; ++i) {
            if (!(pos.rgba[i * 4 + 3] > 0.0f)) continue;
            ++surface;
            full += age.rgba[i * 4] == 5.0f;
            out_of_range += age.rgba[i * 4] < 1.0f || age.rgba[i * 4] > 5.0f;
            count_above += count.rgba[i * 4] > age.rgba[i * 4];
        }
        INFO(dir << ": surface " << surface << ", age 5: " << full << ", outside 1..5: " << out_of_range
                 << ", lobe count above the age: " << count_above);
        CHECK(out_of_range == 0);
        CHECK(full * 2 > surface);
        CHECK(count_above == 0);
        if (dir == b) {
            size_t count_over_cap = 0;
            for (size_t i = 0; i < size_t(count.width) * count.height; ++i) count_over_cap += count.rgba[i * 4] > 3.0f;
            CHECK(count_over_cap == 0);
        }
    }
    // Under validation the trace's extra dispatches, copies and read-backs add no message.
    CHECK(rb["validation"] == true);
    CHECK(rb["validation_messages"] == 0);
    // The knobs as the shaders got them; without them the defaults (pdfsim_params_default()).
    const nlohmann::json& p = rb["params"];
    CHECK(p["hybrid_count"] == 1);  // PDFSIM_HYBRID_COUNT_RESERVOIR
    CHECK(p["hybrid_count_scale"] == 7.0);
    CHECK(p["moving_light_lambda"] == 0.0);
    CHECK(p["estimator_cap"] == 2.0);
    CHECK(p["history_cap"] == 5.0);
    CHECK(p["vmf_alpha"] == 40.0);
    CHECK(p["vmf_beta"] == 12.0);
    CHECK(p["acceptance"] == 1);        // PDFSIM_ACCEPTANCE_HARD
    CHECK(p["estimator_sample"] == 1);  // PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT
    CHECK(p["history_rise_ratio"] == 1.5);
    const nlohmann::json& d = ra["params"];
    CHECK(d["hybrid_count"] == 0);
    CHECK(d["hybrid_count_scale"] == 4.0);
    CHECK(d["moving_light_lambda"] == 1000.0);
    CHECK(d["estimator_cap"] == 20.0);
    CHECK(d["history_cap"] == 4.0);
    CHECK(d["vmf_alpha"] == 100.0);
    CHECK(d["vmf_beta"] == 30.0);
    CHECK(d["acceptance"] == 0);
    CHECK(d["estimator_sample"] == 0);
    CHECK(d["viewport_width"] == 64);
    CHECK(d["viewport_height"] == 48);
    CHECK(d.size() == 32);  // every PdfsimParams field (128 bytes / 4)
    // Per-frame timings after the warm-up: one per frame and pass.
    CHECK(ra["frame_ms"].size() == 3);
    for (const char* pass : {"gbuffer", "initial", "temporal", "spatial", "shade"}) {
        INFO(pass);
        CHECK(ra["pass_ms"][pass].size() == 3);
    }
}

TEST_CASE("sample_vulkan: a static scene's frames share one cached trace reference, a moving one's do not",
          "[sample_vulkan][gpu]") {
    // The cache key is the scene's state at the frame (camera, vertices, lights), not the frame
    // number: contact does not move, so its 5 frames render one reference; animated moves every frame.
    const std::string cache = fresh_dir("trace_cache_state"), a = fresh_dir("trace_static"), b = fresh_dir("trace_moving");
    RunResult r = run_sample("--scene contact --width 64 --height 48 --frames 5 --warmup 2 --vpls 4096 --trace-reference 64 --reference-cache '" +
                             cache + "' --out '" + a + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK(read_record(a)["trace"]["reference_cache_hits"] == 4);
    const nlohmann::json rb = run_trace(b, "--reference-cache '" + cache + "'");
    CHECK(rb["trace"]["reference_cache_hits"] == 0);
}

TEST_CASE("sample_vulkan: runs that share one reference cache at the same time all succeed and leave a readable cache",
          "[sample_vulkan][gpu]") {
    // Three processes write the same five references into one folder at once (reference_cache.cpp:
    // each writes a file of its own and renames it over the key's name). All must succeed with the
    // same errors, leave no temporary file, and a fourth run must read every reference back.
    const std::string cache = fresh_dir("trace_cache_shared");
    constexpr int kRuns = 3;
    std::string outs[kRuns];
    RunResult results[kRuns];
    for (int i = 0; i < kRuns; ++i) outs[i] = fresh_dir("trace_shared_" + std::to_string(i));
    {
        std::vector<std::thread> threads;
        for (int i = 0; i < kRuns; ++i)
            threads.emplace_back([&, i] { results[i] = run_sample(kArgs + " --seed 5 --reference-cache '" + cache + "' --out '" + outs[i] + "'"); });
        for (std::thread& t : threads) t.join();
    }
    auto errors = [](const nlohmann::json& rec) {
        nlohmann::json frames = rec["trace"]["frames"];
        for (nlohmann::json& f : frames)
            for (const char* timing : {"frame_ms", "reference_ms", "reference_cached"}) f.erase(timing);
        return frames;
    };
    std::vector<nlohmann::json> recs;
    for (int i = 0; i < kRuns; ++i) {
        INFO("run " << i << ": " << results[i].output);
        REQUIRE(results[i].status == 0);
        recs.push_back(read_record(outs[i]));
        CHECK(errors(recs[i]) == errors(recs[0]));
    }
    size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(cache)) {
        INFO(e.path().string());
        CHECK(e.path().string().find(".tmp.") == std::string::npos);
        ++files;
    }
    CHECK(files == 5);  // one per frame of the animated scene (every frame moves)
    const std::string last = fresh_dir("trace_shared_last");
    const nlohmann::json rec = run_trace(last, "--seed 5 --reference-cache '" + cache + "'");
    CHECK(rec["trace"]["reference_cache_hits"] == 5);
    CHECK(errors(rec) == errors(recs[0]));
}
