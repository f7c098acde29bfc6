// test_reference_cache.cpp - the trace's reference cache (integration_samples/vulkan_gbuffer/
// reference_cache.*) under concurrent writers, in one process (no GPU): 6 threads store
// different images under one key at the same time while 3 threads load it. Once a store has
// returned, every load must hit (the file under the key's name is always whole: a miss means a
// half-written file) and return one of the written images exactly; no store may throw, and no
// temporary file may be left. This is what lets parallel sweep jobs share
// one --reference-cache DIR (test_trace.cpp runs three sample processes on one cache too).
#include "reference_cache.hpp"
#include "sample_vulkan_support.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

using namespace vgb_test;

TEST_CASE("sample_vulkan: concurrent stores and loads of one reference cache key never tear a file", "[sample_vulkan]") {
    const std::string dir = fresh_dir("reference_cache_concurrent");
    const vgb::ReferenceCache cache(dir);
    vgb::ReferenceKey key;
    key.scene_content = "{\"test\": true}";
    key.vpls = 16;
    key.width = 256;
    key.height = 256;  // 1 MiB of floats: an EXR write long enough for writers to overlap
    key.samples = 64;
    constexpr int kWriters = 6, kReaders = 3, kRounds = 4;
    auto image_of = [&](int writer) {
        vgb::ImageRGBA im;
        im.width = key.width;
        im.height = key.height;
        im.rgba.resize(size_t(im.width) * im.height * 4);
        for (size_t i = 0; i < im.rgba.size(); ++i) im.rgba[i] = float(writer + 1) + float(i % 97) * 1e-3f;
        return im;
    };
    std::atomic<int> store_failures{0}, torn{0}, hits{0}, misses_after_store{0};
    std::atomic<bool> writing{true}, stored{false};
    std::vector<std::thread> threads;
    for (int w = 0; w < kWriters; ++w)
        threads.emplace_back([&, w] {
            const vgb::ImageRGBA im = image_of(w);
            for (int r = 0; r < kRounds; ++r) {
                try {
                    cache.store(key, im);
                    stored = true;
                } catch (const std::exception&) {
                    ++store_failures;
                }
            }
        });
    for (int r = 0; r < kReaders; ++r)
        threads.emplace_back([&] {
            while (writing.load()) {
                vgb::ImageRGBA got;
                const bool after_store = stored.load();
                if (!cache.load(key, got)) {
                    misses_after_store += after_store;
                    continue;
                }
                ++hits;
                const int writer = int(got.rgba.empty() ? -1.0f : got.rgba[0]) - 1;
                if (writer < 0 || writer >= kWriters || got.rgba != image_of(writer).rgba) ++torn;
            }
        });
    for (int w = 0; w < kWriters; ++w) threads[w].join();
    writing = false;
    for (size_t t = kWriters; t < threads.size(); ++t) threads[t].join();
    CHECK(store_failures == 0);
    CHECK(torn == 0);
    CHECK(misses_after_store == 0);
    INFO("loads that hit: " << hits.load());
    size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        INFO(e.path().string());
        CHECK(e.path().string().find(".tmp.") == std::string::npos);
        ++files;
    }
    CHECK(files == 1);
    vgb::ImageRGBA last;
    REQUIRE(cache.load(key, last));
    const int writer = int(last.rgba[0]) - 1;
    REQUIRE(writer >= 0);
    REQUIRE(writer < kWriters);
    CHECK(last.rgba == image_of(writer).rgba);
}
