// stability_support.cpp - see stability_support.hpp.
#include "stability_support.hpp"

#include "sample_vulkan_support.hpp"

#include <catch2/catch.hpp>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <sstream>
#include <unistd.h>

namespace stab {

namespace {

// runs/<pid>/<n>: ctest runs each test case as its own process, in parallel. Folders of
// processes that have ended are removed the first time a process asks for one.
std::string next_dir() {
    static const std::filesystem::path mine = [] {
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(VGB_STAB_OUT, ec)) {
            const std::string n = e.path().filename().string();
            if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos) continue;
            const long pid = std::strtol(n.c_str(), nullptr, 10);
            if (pid != long(::getpid()) && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH) std::filesystem::remove_all(e.path(), ec);
        }
        std::filesystem::path d = std::filesystem::path(VGB_STAB_OUT) / std::to_string(::getpid());
        std::filesystem::remove_all(d);
        return d;
    }();
    static int n = 0;
    std::filesystem::path d = mine / std::to_string(n++);
    std::filesystem::create_directories(d);
    return d.string();
}

std::string scene_arg(const std::string& scene) {
    if (scene.size() > 5 && scene.compare(scene.size() - 5, 5, ".json") == 0)
        return std::string("'") + VGB_STAB_SCENES + "/" + scene + "'";
    return scene;
}

double number(const nlohmann::json& j, const char* k) { return j.at(k).is_number() ? j.at(k).get<double>() : -1.0; }

Run run(const std::string& scene, const std::string& variant, int frames, uint32_t seed, const std::string& extra,
        const std::string& size, bool traced) {
    Run r;
    r.dir = next_dir();
    std::ostringstream args;
    args << "--scene " << scene_arg(scene) << " " << size << " --frames " << frames << " --warmup 0 --seed " << seed << " "
         << variant << " " << extra;
    if (traced) args << " --trace-reference " << kReferenceSamples << " --reference-cache '" << VGB_STAB_CACHE << "'";
    args << " --out '" << r.dir << "'";
    vgb_test::RunResult res = vgb_test::run_sample(args.str());
    INFO("pdfsim_vulkan_gbuffer " << args.str() << "\n" << res.output);
    REQUIRE(res.status == 0);
    r.record = vgb_test::read_record(r.dir);
    if (!traced) return r;
    REQUIRE(r.record.contains("trace"));
    const nlohmann::json& t = r.record["trace"];
    REQUIRE(t.at("frames").size() == size_t(frames));
    for (const nlohmann::json& f : t["frames"]) {
        Frame x;
        x.frame = f.at("frame").get<int>();
        x.smape = number(f, "smape");
        x.bias = number(f, "bias");
        x.smape_contact = number(f, "smape_contact");
        x.bias_contact = number(f, "bias_contact");
        x.smape_glossy = number(f, "smape_glossy");
        x.bias_glossy = number(f, "bias_glossy");
        x.smape_young = number(f, "smape_young");
        x.smape_changed = number(f, "smape_changed");
        x.bias_changed = number(f, "bias_changed");
        x.smape_brightened = number(f, "smape_brightened");
        x.smape_darkened = number(f, "smape_darkened");
        x.brightened_pixels = f.at("brightened_pixels").get<long>();
        x.darkened_pixels = f.at("darkened_pixels").get<long>();
        x.young_pixels = f.at("young_pixels").get<long>();
        x.changed_pixels = f.at("changed_pixels").get<long>();
        x.contact_pixels = f.at("contact_pixels").get<long>();
        x.glossy_pixels = f.at("glossy_pixels").get<long>();
        x.surface_pixels = f.at("surface_pixels").get<long>();
        REQUIRE(std::isfinite(x.smape));
        r.frames.push_back(x);
    }
    for (const nlohmann::json& a : t.at("age")) {
        AgeBin b;
        b.age = a.at("age").get<int>();
        b.smape = number(a, "smape");
        b.bias = number(a, "bias");
        b.pixels = a.at("pixels").get<long>();
        r.age.push_back(b);
    }
    REQUIRE(r.age.size() == 16);
    return r;
}

}  // namespace

Run run_traced(const std::string& scene, const std::string& variant, int frames, uint32_t seed, const std::string& extra,
               const std::string& size) {
    return run(scene, variant, frames, seed, extra, size, true);
}

Run run_plain(const std::string& scene, const std::string& variant, int frames, uint32_t seed, const std::string& extra,
              const std::string& size) {
    return run(scene, variant, frames, seed, extra, size, false);
}

double masked_mean(const Run& r, double Frame::*field, long Frame::*pixels, int first, int last) {
    double s = 0, n = 0;
    for (const Frame& f : r.frames) {
        // A masked field is -1 exactly when its mask is empty (pixels 0); biases may be negative.
        if (f.frame < first || f.frame > last || f.*pixels <= 0)
            continue;
        s += f.*field * double(f.*pixels);
        n += double(f.*pixels);
    }
    return n > 0 ? s / n : -1.0;
}

double frame_mean(const Run& r, double Frame::*field, int first, int last) {
    double s = 0;
    int n = 0;
    for (const Frame& f : r.frames)
        if (f.frame >= first && f.frame <= last) s += f.*field, ++n;
    return n > 0 ? s / n : 0.0;
}

double mean(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / double(v.size());
}

double standard_error(const std::vector<double>& v) {
    if (v.size() < 2) return 0.0;
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / double(v.size() - 1) / double(v.size()));
}

std::string describe(const std::vector<double>& v) {
    std::ostringstream s;
    s.precision(4);
    s << std::fixed << mean(v) << " +- " << standard_error(v) << " (";
    for (size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
    s << ")";
    return s.str();
}

}  // namespace stab
