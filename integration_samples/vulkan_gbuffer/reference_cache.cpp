// reference_cache.cpp - see reference_cache.hpp.
#include "reference_cache.hpp"

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

namespace vgb {

namespace {

// 64-bit FNV-1a (Fowler-Noll-Vo): a stable, dependency-free name hash (not a security hash).
struct Fnv1a {
    uint64_t h = 14695981039346656037ull;
    void add(const void* data, size_t n) {
        const unsigned char* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    }
    void add_u32(uint32_t v) {
        const unsigned char b[4] = {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)};  // little-endian on every host
        add(b, 4);
    }
};

}  // namespace

uint64_t reference_scene_state(const SceneFrameData& d) {
    Fnv1a f;
    const CameraPose& c = d.camera;
    const float cam[10] = {c.position.x, c.position.y, c.position.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, c.fov_x_deg};
    f.add(cam, sizeof(cam));
    f.add_u32(uint32_t(d.vertices.size()));
    if (!d.vertices.empty()) f.add(d.vertices.data(), d.vertices.size() * sizeof(d.vertices[0]));
    f.add_u32(uint32_t(d.lights.size()));
    if (!d.lights.empty()) f.add(d.lights.data(), d.lights.size() * sizeof(d.lights[0]));
    return f.h;
}

std::string reference_cache_name(const ReferenceKey& k) {
    Fnv1a f;
    const char tag[] = "pdfsim vgb trace reference";
    f.add(tag, sizeof(tag) - 1);
    f.add_u32(kReferenceCacheVersion);
    f.add_u32(uint32_t(k.scene_content.size()));
    f.add(k.scene_content.data(), k.scene_content.size());
    for (uint32_t v : {k.vpls, k.width, k.height, k.samples}) f.add_u32(v);
    f.add_u32(uint32_t(k.scene_state));
    f.add_u32(uint32_t(k.scene_state >> 32));
    char name[64];
    std::snprintf(name, sizeof(name), "vgb_trace_ref_%016llx.exr", static_cast<unsigned long long>(f.h));
    return name;
}

ReferenceCache::ReferenceCache(const std::string& dir) {
    if (dir.empty()) return;
    namespace fs = std::filesystem;
    dir_ = fs::absolute(fs::path(dir)).lexically_normal().string();
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec || !fs::is_directory(dir_)) throw std::runtime_error("--reference-cache: cannot create the folder " + dir_ + (ec ? ": " + ec.message() : ""));
}

bool ReferenceCache::load(const ReferenceKey& key, ImageRGBA& image) const {
    if (dir_.empty()) return false;
    const std::string path = dir_ + "/" + reference_cache_name(key);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    try {
        ImageRGBA im = read_exr(path);
        if (im.width != key.width || im.height != key.height || count_non_finite(im) != 0) {
            std::fprintf(stderr, "warning: %s does not hold a %ux%u reference; rendering it again\n", path.c_str(), key.width, key.height);
            return false;
        }
        image = std::move(im);
        return true;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "warning: %s; rendering it again\n", e.what());
        return false;
    }
}

void ReferenceCache::store(const ReferenceKey& key, const ImageRGBA& image) const {
    if (dir_.empty()) return;
    static std::atomic<uint32_t> counter{0};
    const std::string path = dir_ + "/" + reference_cache_name(key);
    // Same folder (rename stays on one file system), a name no other process or call uses.
    const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    write_exr(tmp, image);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error("cannot rename " + tmp + " to " + path);
    }
}

}  // namespace vgb
