// trace_metrics.hpp - the error trace of --trace-reference: per-frame errors of the ReSTIR image
// against a converged reference rendered at the same frame's primary hits, computed on the host
// in double precision. Definitions (the contract of issue 7; README "Error trace"):
//   surface pixels   G-buffer depth (plane 0 .w) > 0; every metric is over them only
//   L, R             Rec. 709 luminance (0.2126, 0.7152, 0.0722) of beauty and of the reference
//   smape            mean over pixels and RGB channels of 2|a - r| / (|a| + |r|), 0 where both are 0
//   relmse           mean over pixels and RGB of (a - r)^2 / (r^2 + kTraceRelmseEpsilon)
//   bias             sum(L - R) / sum(R) (negative = too dark; 0 when sum(R) = 0)
//   contact mask     0 < R < kTraceContactFraction * mean(R over the pixels with R > 0)
//   glossy mask      roughness (plane 1 .w) <= kTraceGlossyRoughness
//   young            age <= kTraceYoungAge (age: debug plane 2, frame_constants.h)
//   changed mask     R changed by more than kTraceChangeFraction * max of the two between two
//                    consecutive frames among the last kTraceChangeWindow frames (f-7 .. f)
//   brightened /     the changed mask split by the sign of the pixel's latest change: R rose
//   darkened         (an occluder uncovered it) or fell (an occluder covered it)
//   flicker          over the pixels static between f-1 and f (|pos_f - pos_f-1| <=
//                    kTraceStaticPosition * depth_f and |R_f - R_f-1| <= kTraceStaticReference *
//                    max of the two): mean of 2|L_f - L_f-1| / (L_f + L_f-1), 0 where both are 0
// A masked smape / bias is -1 when its mask is empty; flicker is -1 at frame 0 and when no pixel
// is static.
#pragma once

#include "outputs.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace vgb {

// The thresholds, each stated by the contract (issue 7) and used nowhere else.
constexpr double kTraceRelmseEpsilon = 0.01;    // relmse denominator r^2 + 0.01: the usual epsilon, keeps black pixels finite
constexpr double kTraceContactFraction = 0.5;   // contact (shadow) pixels: R below half the mean lit R (as tests/sample_vulkan)
constexpr float kTraceGlossyRoughness = 0.3f;   // glossy pixels: roughness at most 0.3, compared in float as stored
                                                // (so a material of roughness 0.3 counts: 0.3f > 0.3 in double)
constexpr double kTraceStaticPosition = 1e-3;   // static pixel: primary hit moved at most 1e-3 x its depth
constexpr double kTraceStaticReference = 0.02;  // ... and its reference changed at most 2 %
constexpr double kTraceChangeFraction = 0.25;   // changed pixel: reference changed by more than 25 %
constexpr uint32_t kTraceChangeWindow = 8;      // ... between consecutive frames among the last 8
constexpr uint32_t kTraceYoungAge = 2;          // young pixel: history of at most 2 frames
constexpr uint32_t kTraceAgeBins = 16;          // age histogram 1 .. 16, ages >= 16 pooled into 16

// One frame's images, float4 per pixel, row-major, width x height each (read back from the GPU).
struct TraceFrameImages {
    const float* beauty = nullptr;     // rgb: the ReSTIR radiance
    const float* reference = nullptr;  // rgb: the reference mean at the same primary hits
    const float* position = nullptr;   // G-buffer plane 0: xyz world position (m), w linear depth (0: sky)
    const float* normal = nullptr;     // G-buffer plane 1: w roughness
    const float* age = nullptr;        // debug plane 2: x age in frames
};

struct TraceFrameMetrics {
    uint32_t frame = 0;
    double smape = 0, relmse = 0, bias = 0;
    double smape_contact = -1, bias_contact = -1, smape_glossy = -1, bias_glossy = -1;
    double flicker = -1, smape_young = -1, smape_changed = -1, bias_changed = -1;
    double smape_brightened = -1, bias_brightened = -1, smape_darkened = -1, bias_darkened = -1;
    // SMAPE over the pixels the reference lights (luminance R > 0). A pixel whose reference is 0
    // scores the largest SMAPE, 2, for any estimate above 0, however small (1e-9 of the lit floor
    // counts as much as a white pixel): this reading leaves those pixels out.
    double smape_lit = -1;
    size_t lit_pixels = 0;
    size_t young_pixels = 0, changed_pixels = 0, brightened_pixels = 0, darkened_pixels = 0, contact_pixels = 0, glossy_pixels = 0, surface_pixels = 0;
    double frame_ms = 0;       // GPU ms of the ReSTIR frame (sum of its passes; 0 without timestamps)
    double reference_ms = 0;   // GPU ms of this frame's reference (0 when read from the cache)
    bool reference_cached = false;
};

// Rec. 709 luminance in double (the coefficients of pdfsim_luminance).
double trace_luminance(const float* rgb);

class ErrorTrace {
public:
    ErrorTrace(uint32_t width, uint32_t height);
    // Frames must come in order 0, 1, 2 ...: flicker and the changed mask look back.
    TraceFrameMetrics& add_frame(uint32_t frame, const TraceFrameImages& images, double frame_ms);
    // The record's "trace" object: reference_samples, frames, age, summary (README).
    nlohmann::json to_json(uint32_t reference_samples, uint32_t warmup) const;
    const std::vector<TraceFrameMetrics>& frames() const { return frames_; }

private:
    uint32_t width_, height_;
    size_t pixels_;
    bool has_prev_ = false;
    std::vector<float> prev_position_;      // float4 per pixel, as plane 0
    std::vector<double> prev_l_, prev_r_;   // luminances of the previous frame
    std::vector<int64_t> last_change_;      // latest frame g whose pair (g-1, g) changed by > 25 %, -1: none
    std::vector<char> last_change_rose_;    // that change made R brighter (1) or darker (0)
    struct AgeBin {
        double smape_sum = 0, diff_sum = 0, ref_sum = 0;  // smape: sum over channels; diff: L - R
        size_t pixels = 0;
    };
    std::array<AgeBin, kTraceAgeBins> age_{};
    std::vector<TraceFrameMetrics> frames_;
};

// signed_error.exr / .png of one frame: rgb = L - R (a = 1 on surface pixels, 0 on sky) and its
// view, blue (L < R) - white - red (L > R), symmetric scale = the 99th percentile of |L - R| over
// the surface pixels (values beyond it saturate).
struct SignedErrorImages {
    ImageRGBA linear, view;  // view: display values in [0, 1], for write_png_display
    double scale = 0;
};
SignedErrorImages signed_error_images(const TraceFrameImages& images, uint32_t width, uint32_t height);

}  // namespace vgb
