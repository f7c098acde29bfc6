// sample_vulkan_support.hpp - runs the Vulkan sample (pdfsim_vulkan_gbuffer) as a subprocess and
// reads what it writes (record.json, EXRs) for the tests in this folder.
#pragma once

#include "outputs.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace vgb_test {

struct RunResult {
    int status = -1;     // exit status (-1: killed or not started)
    std::string output;  // stdout and stderr together
};

// Runs pdfsim_vulkan_gbuffer with `args` (a shell word list), in `cwd` when given. The driver:
// `driver_files` (an ICD file) when given, else the caller's VK_DRIVER_FILES, else Debian's lavapipe.
RunResult run_sample(const std::string& args, const std::string& cwd = "", const std::string& driver_files = "");

// The output folder for a test run (under the test's binary dir), emptied first.
std::string fresh_dir(const std::string& name);

nlohmann::json read_record(const std::string& dir);
vgb::ImageRGBA read_image(const std::string& dir, const std::string& name);  // dir/name.exr

// Rec. 709 luminance of pixel i (as pdfsim_luminance).
double luminance(const vgb::ImageRGBA& im, size_t i);

// A scene file shipped with the tests (tests/sample_vulkan/scenes/<name>.json).
std::string test_scene(const std::string& name);

}  // namespace vgb_test
