// sample_vulkan_support.cpp - see sample_vulkan_support.hpp.
#include "sample_vulkan_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <sys/wait.h>

namespace vgb_test {

RunResult run_sample(const std::string& args, const std::string& cwd) {
    std::string cmd = cwd.empty() ? "" : "cd '" + cwd + "' && ";
    if (!std::getenv("VK_DRIVER_FILES")) cmd += "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json ";
    cmd += std::string("'") + VGB_SAMPLE_EXE + "' " + args + " 2>&1";
    RunResult r;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) r.output.append(buf, n);
    int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

std::string fresh_dir(const std::string& name) {
    std::filesystem::path d = std::filesystem::path(VGB_TEST_OUT) / name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d.string();
}

nlohmann::json read_record(const std::string& dir) {
    std::ifstream f(dir + "/record.json");
    if (!f) throw std::runtime_error("no record.json in " + dir);
    return nlohmann::json::parse(f);
}

vgb::ImageRGBA read_image(const std::string& dir, const std::string& name) { return vgb::read_exr(dir + "/" + name + ".exr"); }

double luminance(const vgb::ImageRGBA& im, size_t i) {
    return 0.2126 * im.rgba[i * 4] + 0.7152 * im.rgba[i * 4 + 1] + 0.0722 * im.rgba[i * 4 + 2];
}

std::string test_scene(const std::string& name) { return std::string(VGB_TEST_SCENES) + "/" + name + ".json"; }

}  // namespace vgb_test
