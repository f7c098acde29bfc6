// stability_support.hpp - runs the Vulkan sample (pdfsim_vulkan_gbuffer) with its error trace
// (--trace-reference, record.json "trace", defined in the sample's README, "Error trace", and
// trace_metrics.hpp) and gives the tests of this folder the per-frame errors, the age histogram and the
// seed statistics they assert on.
//
// Every run: 96 x 64 pixels unless told otherwise, the trace's reference at kReferenceSamples samples per pixel, read
// from and written to one cache folder under the build tree (the reference does not depend on
// --seed or the method, so each scene's references are rendered once per build folder and shared
// by every run and every test process).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace stab {

// The trace's reference: 256 samples per pixel. Its own per-pixel noise enters every method's
// SMAPE alike (it is one image shared by all runs); 256 keeps a 47-frame scene's references under
// 10 s on lavapipe (about 0.2 s a frame at 96 x 64).
constexpr uint32_t kReferenceSamples = 256;
constexpr const char* kSize = "--width 96 --height 64";

struct Frame {
    int frame = 0;
    double smape = 0, bias = 0;
    double smape_contact = -1, bias_contact = -1, smape_glossy = -1, bias_glossy = -1;
    double smape_young = -1, smape_changed = -1, bias_changed = -1;
    double smape_brightened = -1, smape_darkened = -1;  // the changed pixels split by their latest change's sign
    long brightened_pixels = 0, darkened_pixels = 0;
    long young_pixels = 0, changed_pixels = 0, contact_pixels = 0, glossy_pixels = 0, surface_pixels = 0;
};

struct AgeBin {
    int age = 0;
    double smape = -1, bias = -1;
    long pixels = 0;
};

struct Run {
    std::vector<Frame> frames;
    std::vector<AgeBin> age;  // ages 1 .. 16 (16: 16 and older), over all frames
    nlohmann::json record;    // the whole record.json
    std::string dir;          // the run's output folder (beauty.exr, age.exr, ...)
};

// Runs the sample on `scene` (a file in this folder's scenes/, by name, or a built-in scene name
// when it has no ".json") with `variant` (method and knobs), `frames` frames and `seed`, with the
// trace. REQUIREs exit status 0 and a trace with one entry per frame. `extra` is appended;
// `size` is the --width / --height pair.
Run run_traced(const std::string& scene, const std::string& variant, int frames, uint32_t seed,
               const std::string& extra = "", const std::string& size = kSize);

// The same without the trace (for image comparisons that need no reference).
Run run_plain(const std::string& scene, const std::string& variant, int frames, uint32_t seed,
              const std::string& extra = "", const std::string& size = kSize);

// Pixel-weighted mean of a masked per-frame field over frames [first, last] (skipping frames whose
// mask is empty); -1 when every frame's mask is empty. `field` / `pixels` pick the members.
double masked_mean(const Run& r, double Frame::*field, long Frame::*pixels, int first, int last);
// Plain mean of a per-frame field over frames [first, last].
double frame_mean(const Run& r, double Frame::*field, int first, int last);

// Seed statistics.
double mean(const std::vector<double>& v);
double standard_error(const std::vector<double>& v);  // of the mean; 0 for fewer than 2 values

// "0.1234 +- 0.0012 (0.12, 0.13, 0.12)": the mean, its standard error and the values.
std::string describe(const std::vector<double>& v);

}  // namespace stab
