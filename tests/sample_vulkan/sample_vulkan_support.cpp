// sample_vulkan_support.cpp - see sample_vulkan_support.hpp.
#include "sample_vulkan_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>
#include <cerrno>

namespace vgb_test {

RunResult run_sample(const std::string& args, const std::string& cwd, const std::string& driver_files) {
    std::string cmd = cwd.empty() ? "" : "cd '" + cwd + "' && ";
    if (!driver_files.empty()) cmd += "VK_DRIVER_FILES='" + driver_files + "' ";
    else if (!std::getenv("VK_DRIVER_FILES")) cmd += "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json ";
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

// Each test process writes under its own folder (runs/<pid>/<name>): ctest runs the cases of one
// executable as parallel processes, and two cases that used the same name removed each other's
// images while they were being read (a CI failure: read_image threw in the behaviour test).
// Folders of processes that have ended are removed the first time a process asks for one.
std::string fresh_dir(const std::string& name) {
    static const bool swept = [] {
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(VGB_TEST_OUT, ec)) {
            const std::string n = e.path().filename().string();
            if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos) continue;
            const long pid = std::strtol(n.c_str(), nullptr, 10);
            if (pid != long(::getpid()) && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH) std::filesystem::remove_all(e.path(), ec);
        }
        return true;
    }();
    (void)swept;
    std::filesystem::path d = std::filesystem::path(VGB_TEST_OUT) / std::to_string(::getpid()) / name;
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
