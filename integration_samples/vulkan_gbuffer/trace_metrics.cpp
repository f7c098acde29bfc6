// trace_metrics.cpp - see trace_metrics.hpp. All sums in double, one pass per mask.
#include "trace_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace vgb {

double trace_luminance(const float* rgb) { return 0.2126 * double(rgb[0]) + 0.7152 * double(rgb[1]) + 0.0722 * double(rgb[2]); }

namespace {

// 2|a - r| / (|a| + |r|), 0 where both are 0.
double smape_term(double a, double r) {
    const double d = std::fabs(a) + std::fabs(r);
    return d > 0.0 ? 2.0 * std::fabs(a - r) / d : 0.0;
}

// Sums of one pixel set: smape and relmse over its channels, L - R and R over its pixels.
struct MaskSums {
    double smape = 0, relmse = 0, diff = 0, ref = 0;
    size_t pixels = 0;
    void add(const float* a, const float* r, double l_minus_r, double lum_r) {
        for (int k = 0; k < 3; ++k) {
            smape += smape_term(a[k], r[k]);
            const double e = double(a[k]) - double(r[k]);
            relmse += e * e / (double(r[k]) * double(r[k]) + kTraceRelmseEpsilon);
        }
        diff += l_minus_r;
        ref += lum_r;
        ++pixels;
    }
    double mean_smape() const { return pixels ? smape / (3.0 * double(pixels)) : -1.0; }
    double mean_relmse() const { return pixels ? relmse / (3.0 * double(pixels)) : -1.0; }
    double bias() const { return pixels ? (ref > 0.0 ? diff / ref : 0.0) : -1.0; }
};

}  // namespace

ErrorTrace::ErrorTrace(uint32_t width, uint32_t height)
    : width_(width), height_(height), pixels_(size_t(width) * height), prev_position_(pixels_ * 4, 0.0f), prev_l_(pixels_, 0.0),
      prev_r_(pixels_, 0.0), last_change_(pixels_, -1), last_change_rose_(pixels_, 0) {}

TraceFrameMetrics& ErrorTrace::add_frame(uint32_t frame, const TraceFrameImages& im, double frame_ms) {
    TraceFrameMetrics m;
    m.frame = frame;
    m.frame_ms = frame_ms;
    std::vector<double> l(pixels_), r(pixels_);
    double lit_sum = 0.0;
    size_t lit = 0;
    for (size_t i = 0; i < pixels_; ++i) {
        l[i] = trace_luminance(im.beauty + i * 4);
        r[i] = trace_luminance(im.reference + i * 4);
        if (im.position[i * 4 + 3] > 0.0f && r[i] > 0.0) {
            lit_sum += r[i];
            ++lit;
        }
    }
    const double contact_below = lit ? kTraceContactFraction * lit_sum / double(lit) : 0.0;
    // The changed mask: update each pixel's latest change with the pair (frame - 1, frame).
    if (has_prev_)
        for (size_t i = 0; i < pixels_; ++i)
            if (std::fabs(r[i] - prev_r_[i]) > kTraceChangeFraction * std::max(r[i], prev_r_[i])) {
                last_change_[i] = frame;
                last_change_rose_[i] = r[i] > prev_r_[i];
            }
    // Pairs (g - 1, g) with both frames among the last kTraceChangeWindow: g >= frame - window + 2.
    const int64_t change_since = int64_t(frame) - int64_t(kTraceChangeWindow) + 2;

    MaskSums all, lit_sums, contact, glossy, young, changed, brightened, darkened;
    double flicker_sum = 0.0;
    size_t flicker_pixels = 0;
    for (size_t i = 0; i < pixels_; ++i) {
        const float* pos = im.position + i * 4;
        if (!(pos[3] > 0.0f)) continue;
        const float* a = im.beauty + i * 4;
        const float* ref = im.reference + i * 4;
        const double d = l[i] - r[i];
        all.add(a, ref, d, r[i]);
        if (r[i] > 0.0) lit_sums.add(a, ref, d, r[i]);
        if (r[i] > 0.0 && r[i] < contact_below) contact.add(a, ref, d, r[i]);
        if (im.normal[i * 4 + 3] <= kTraceGlossyRoughness) glossy.add(a, ref, d, r[i]);
        const double age = double(im.age[i * 4]);
        if (age <= double(kTraceYoungAge)) young.add(a, ref, d, r[i]);
        if (last_change_[i] >= 1 && last_change_[i] >= change_since) {
            changed.add(a, ref, d, r[i]);
            (last_change_rose_[i] ? brightened : darkened).add(a, ref, d, r[i]);
        }
        const int bin = std::clamp(int(std::floor(age + 0.5)), 1, int(kTraceAgeBins));
        AgeBin& b = age_[size_t(bin - 1)];
        for (int k = 0; k < 3; ++k) b.smape_sum += smape_term(a[k], ref[k]);
        b.diff_sum += d;
        b.ref_sum += r[i];
        ++b.pixels;
        if (has_prev_ && prev_position_[i * 4 + 3] > 0.0f) {
            const float* pp = &prev_position_[i * 4];
            const double dx = double(pos[0]) - pp[0], dy = double(pos[1]) - pp[1], dz = double(pos[2]) - pp[2];
            const bool same_hit = std::sqrt(dx * dx + dy * dy + dz * dz) <= kTraceStaticPosition * double(pos[3]);
            const bool same_light = std::fabs(r[i] - prev_r_[i]) <= kTraceStaticReference * std::max(r[i], prev_r_[i]);
            if (same_hit && same_light) {
                flicker_sum += smape_term(l[i], prev_l_[i]);
                ++flicker_pixels;
            }
        }
    }
    m.surface_pixels = all.pixels;
    m.smape = all.pixels ? all.mean_smape() : 0.0;
    m.relmse = all.pixels ? all.mean_relmse() : 0.0;
    m.bias = all.pixels ? all.bias() : 0.0;
    m.smape_lit = lit_sums.mean_smape();
    m.lit_pixels = lit_sums.pixels;
    m.smape_contact = contact.mean_smape();
    m.bias_contact = contact.bias();
    m.contact_pixels = contact.pixels;
    m.smape_glossy = glossy.mean_smape();
    m.bias_glossy = glossy.bias();
    m.glossy_pixels = glossy.pixels;
    m.smape_young = young.mean_smape();
    m.young_pixels = young.pixels;
    m.smape_changed = changed.mean_smape();
    m.bias_changed = changed.bias();
    m.changed_pixels = changed.pixels;
    m.smape_brightened = brightened.mean_smape();
    m.bias_brightened = brightened.bias();
    m.brightened_pixels = brightened.pixels;
    m.smape_darkened = darkened.mean_smape();
    m.bias_darkened = darkened.bias();
    m.darkened_pixels = darkened.pixels;
    m.flicker = flicker_pixels ? flicker_sum / double(flicker_pixels) : -1.0;

    prev_position_.assign(im.position, im.position + pixels_ * 4);
    prev_l_.swap(l);
    prev_r_.swap(r);
    has_prev_ = true;
    frames_.push_back(m);
    return frames_.back();
}

nlohmann::json ErrorTrace::to_json(uint32_t reference_samples, uint32_t warmup) const {
    nlohmann::json t;
    t["reference_samples"] = reference_samples;
    nlohmann::json frames = nlohmann::json::array();
    for (const TraceFrameMetrics& m : frames_)
        frames.push_back({{"frame", m.frame}, {"smape", m.smape}, {"relmse", m.relmse}, {"bias", m.bias},
                          {"smape_contact", m.smape_contact}, {"bias_contact", m.bias_contact},
                          {"smape_glossy", m.smape_glossy}, {"bias_glossy", m.bias_glossy}, {"flicker", m.flicker},
                          {"smape_young", m.smape_young}, {"young_pixels", m.young_pixels},
                          {"smape_changed", m.smape_changed}, {"bias_changed", m.bias_changed},
                          {"changed_pixels", m.changed_pixels}, {"contact_pixels", m.contact_pixels},
                          {"smape_brightened", m.smape_brightened}, {"bias_brightened", m.bias_brightened},
                          {"brightened_pixels", m.brightened_pixels}, {"smape_darkened", m.smape_darkened},
                          {"bias_darkened", m.bias_darkened}, {"darkened_pixels", m.darkened_pixels},
                          {"glossy_pixels", m.glossy_pixels}, {"surface_pixels", m.surface_pixels},
                          {"smape_lit", m.smape_lit}, {"lit_pixels", m.lit_pixels},
                          {"frame_ms", m.frame_ms}, {"reference_ms", m.reference_ms},
                          {"reference_cached", m.reference_cached}});
    t["frames"] = frames;
    nlohmann::json ages = nlohmann::json::array();
    for (uint32_t a = 1; a <= kTraceAgeBins; ++a) {
        const AgeBin& b = age_[a - 1];
        ages.push_back({{"age", a},
                        {"smape", b.pixels ? b.smape_sum / (3.0 * double(b.pixels)) : -1.0},
                        {"bias", b.pixels ? (b.ref_sum > 0.0 ? b.diff_sum / b.ref_sum : 0.0) : -1.0},
                        {"pixels", b.pixels}});
    }
    t["age"] = ages;

    // Summary: the mean over frames >= warmup (all frames when there are no more) of each field;
    // a masked field averages only the frames where its mask was non-empty, flicker only its
    // values >= 0; -1 when no frame qualifies.
    const size_t n = frames_.size();
    const size_t first = n > warmup ? warmup : 0;
    auto mean_of = [&](const char* name, const char* count) -> double {
        double s = 0.0;
        size_t k = 0;
        for (size_t f = first; f < n; ++f) {
            const nlohmann::json& j = frames[f];
            if (count && j[count].get<size_t>() == 0) continue;
            if (std::string(name) == "flicker" && j[name].get<double>() < 0.0) continue;
            s += j[name].get<double>();
            ++k;
        }
        return k ? s / double(k) : -1.0;
    };
    nlohmann::json s;
    const std::pair<const char*, const char*> fields[] = {
        {"smape", nullptr}, {"relmse", nullptr}, {"bias", nullptr}, {"smape_contact", "contact_pixels"},
        {"bias_contact", "contact_pixels"}, {"smape_glossy", "glossy_pixels"}, {"bias_glossy", "glossy_pixels"},
        {"flicker", nullptr}, {"smape_young", "young_pixels"}, {"young_pixels", nullptr},
        {"smape_changed", "changed_pixels"}, {"bias_changed", "changed_pixels"}, {"changed_pixels", nullptr},
        {"smape_brightened", "brightened_pixels"}, {"bias_brightened", "brightened_pixels"}, {"brightened_pixels", nullptr},
        {"smape_darkened", "darkened_pixels"}, {"bias_darkened", "darkened_pixels"}, {"darkened_pixels", nullptr},
        {"contact_pixels", nullptr}, {"glossy_pixels", nullptr}, {"surface_pixels", nullptr},
        {"smape_lit", "lit_pixels"}, {"lit_pixels", nullptr}, {"frame_ms", nullptr},
        {"reference_ms", nullptr}};
    for (const auto& [name, count] : fields) s[name] = mean_of(name, count);
    s["frames_averaged"] = n - first;
    // recover_frames: the first frame whose smape is within 10 % of the steady state (the mean
    // over the last max(1, frames / 4) frames).
    const size_t tail = std::max<size_t>(1, n / 4);
    double steady = 0.0;
    for (size_t f = n - std::min(tail, n); f < n; ++f) steady += frames_[f].smape;
    steady = n ? steady / double(std::min(tail, n)) : 0.0;
    int64_t recover = -1;
    for (size_t f = 0; f < n && recover < 0; ++f)
        if (frames_[f].smape <= 1.1 * steady) recover = int64_t(frames_[f].frame);
    s["steady_smape"] = steady;
    s["recover_frames"] = recover;
    t["summary"] = s;
    return t;
}

SignedErrorImages signed_error_images(const TraceFrameImages& im, uint32_t width, uint32_t height) {
    const size_t pixels = size_t(width) * height;
    SignedErrorImages out;
    out.linear.width = out.view.width = width;
    out.linear.height = out.view.height = height;
    out.linear.rgba.assign(pixels * 4, 0.0f);
    out.view.rgba.assign(pixels * 4, 0.0f);
    std::vector<double> diff(pixels, 0.0), magnitude;
    for (size_t i = 0; i < pixels; ++i) {
        const bool surface = im.position[i * 4 + 3] > 0.0f;
        if (surface) {
            diff[i] = trace_luminance(im.beauty + i * 4) - trace_luminance(im.reference + i * 4);
            magnitude.push_back(std::fabs(diff[i]));
        }
        for (int k = 0; k < 3; ++k) out.linear.rgba[i * 4 + k] = float(diff[i]);
        out.linear.rgba[i * 4 + 3] = surface ? 1.0f : 0.0f;
    }
    if (!magnitude.empty()) {
        // The 99th percentile (nearest rank): one hot pixel in a hundred does not set the scale.
        const size_t rank = std::min(magnitude.size() - 1, size_t(std::ceil(0.99 * double(magnitude.size()))) - 1);
        std::nth_element(magnitude.begin(), magnitude.begin() + long(rank), magnitude.end());
        out.scale = magnitude[rank];
    }
    // Diverging map in display values: white at 0, the end colours of Moreland's cool-warm map
    // (blue 59 76 192, red 180 4 38) at -scale and +scale; sky pixels black.
    const double blue[3] = {59 / 255.0, 76 / 255.0, 192 / 255.0}, red[3] = {180 / 255.0, 4 / 255.0, 38 / 255.0};
    for (size_t i = 0; i < pixels; ++i) {
        float* v = &out.view.rgba[i * 4];
        v[3] = 1.0f;
        if (!(im.position[i * 4 + 3] > 0.0f)) continue;
        const double t = out.scale > 0.0 ? std::clamp(diff[i] / out.scale, -1.0, 1.0) : 0.0;
        const double* end = t < 0.0 ? blue : red;
        for (int k = 0; k < 3; ++k) v[k] = float(1.0 + (end[k] - 1.0) * std::fabs(t));
    }
    return out;
}

}  // namespace vgb
