// Self-test of the Vulkan compute harness (tests/support/vk_compute.hpp). Needs a Vulkan device:
// run with VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json to force lavapipe.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include "vk_compute.hpp"

#include <cstdint>
#include <vector>

#ifndef PDFSIM_VK_SELFTEST_SPV
#error "PDFSIM_VK_SELFTEST_SPV must be defined to the path of the doubling shader's .spv"
#endif
#ifndef PDFSIM_VK_SELFTEST_PUSH_SPV
#error "PDFSIM_VK_SELFTEST_PUSH_SPV must be defined to the path of the push-constant shader's .spv"
#endif

using namespace pdfsim_test;

namespace {

constexpr uint32_t kCount = 1001;  // 4004 bytes: not a multiple of 16, exercises the padding
constexpr uint32_t kGroupSize = 64;  // local_size_x of vk_compute_selftest.comp
constexpr uint32_t kNoId = 0xFFFFFFFFu;

// Matches `Push` in vk_compute_selftest.comp.
struct Push {
    float scale;
    uint32_t count;
};
static_assert(sizeof(Push) == 8, "Push must match the shader's push constant block");

std::vector<float> inputs() {
    std::vector<float> v(kCount);
    for (uint32_t i = 0; i < kCount; ++i) v[i] = 0.5f * static_cast<float>(i) - 100.0f;
    return v;
}

uint32_t groups() { return (kCount + kGroupSize - 1) / kGroupSize; }

}  // namespace

TEST_CASE("doubling shader scales floats and writes gl_GlobalInvocationID.x", "[gpu]") {
    VulkanCompute vk;
    INFO("device: " << vk.device_name());
    const std::vector<uint32_t> spirv = load_spirv(PDFSIM_VK_SELFTEST_SPV);
    const std::vector<float> in = inputs();

    SECTION("one dispatch") {
        ComputeBuffer values = make_buffer(in);
        ComputeBuffer ids = make_buffer(std::vector<uint32_t>(kCount, kNoId));
        vk.run(spirv, {&values, &ids}, nullptr, 0, groups(), 1, 1);

        REQUIRE(values.bytes.size() == kCount * sizeof(float));
        const std::vector<float> out = read_buffer<float>(values);
        const std::vector<uint32_t> id = read_buffer<uint32_t>(ids);
        for (uint32_t i = 0; i < kCount; ++i) {
            INFO("i = " << i);
            REQUIRE(out[i] == 2.0f * in[i]);
            REQUIRE(id[i] == i);
        }
        CHECK(vk.validation_messages() == 0);
    }

    SECTION("four dispatches in one command buffer, timed") {
        ComputeBuffer values = make_buffer(in);
        ComputeBuffer ids = make_buffer(std::vector<uint32_t>(kCount, kNoId));
        double ms = -1.0;
        vk.run(spirv, {&values, &ids}, nullptr, 0, groups(), 1, 1, &ms, 4);

        const std::vector<float> out = read_buffer<float>(values);
        for (uint32_t i = 0; i < kCount; ++i) {
            INFO("i = " << i);
            REQUIRE(out[i] == 16.0f * in[i]);  // each dispatch sees the previous one's result
        }
        CHECK(read_buffer<uint32_t>(ids)[kCount - 1] == kCount - 1);
        INFO("gpu ms per dispatch: " << ms);
        CHECK(ms > 0.0);
        CHECK(vk.validation_messages() == 0);
    }
}

TEST_CASE("push constants reach the shader", "[gpu]") {
    VulkanCompute vk;
    const std::vector<uint32_t> spirv = load_spirv(PDFSIM_VK_SELFTEST_PUSH_SPV);
    const std::vector<float> in = inputs();
    const Push push{3.0f, kCount - 1};  // the last element must stay untouched

    for (uint32_t repeats : {1u, 4u}) {
        INFO("repeats = " << repeats);
        ComputeBuffer values = make_buffer(in);
        ComputeBuffer ids = make_buffer(std::vector<uint32_t>(kCount, kNoId));
        double ms = -1.0;
        vk.run(spirv, {&values, &ids}, &push, sizeof push, groups(), 1, 1, &ms, repeats);

        const std::vector<float> out = read_buffer<float>(values);
        const std::vector<uint32_t> id = read_buffer<uint32_t>(ids);
        for (uint32_t i = 0; i < kCount - 1; ++i) {
            float expected = in[i];
            for (uint32_t r = 0; r < repeats; ++r) expected *= push.scale;
            INFO("i = " << i);
            REQUIRE(out[i] == expected);
            REQUIRE(id[i] == i);
        }
        CHECK(out[kCount - 1] == in[kCount - 1]);
        CHECK(id[kCount - 1] == kNoId);
        CHECK(ms > 0.0);
    }
    CHECK(vk.validation_messages() == 0);
}

TEST_CASE("teardown reports no leaked objects", "[gpu]") {
    const size_t before = VulkanCompute::process_validation_messages();
    {
        VulkanCompute vk;
        ComputeBuffer values = make_buffer(inputs());
        ComputeBuffer ids = make_buffer(std::vector<uint32_t>(kCount, kNoId));
        const Push push{2.0f, kCount};
        vk.run(load_spirv(PDFSIM_VK_SELFTEST_SPV), {&values, &ids}, nullptr, 0, groups(), 1, 1);
        vk.run(load_spirv(PDFSIM_VK_SELFTEST_PUSH_SPV), {&values, &ids}, &push, sizeof push,
               groups(), 1, 1);
        ComputeBuffer empty;  // 0 bytes: the device buffer is still 16 bytes
        vk.run(load_spirv(PDFSIM_VK_SELFTEST_SPV), {&empty, &ids}, nullptr, 0, 1, 1, 1);
        CHECK(empty.bytes.empty());
    }
    // Messages reported while destroying the instance (leaks) land here after the destructor.
    CHECK(VulkanCompute::process_validation_messages() == before);
}

TEST_CASE("the messenger counts validation errors", "[gpu]") {
    VulkanCompute vk;
    const std::vector<uint32_t> spirv = load_spirv(PDFSIM_VK_SELFTEST_PUSH_SPV);
    ComputeBuffer values = make_buffer(inputs());
    ComputeBuffer ids = make_buffer(std::vector<uint32_t>(kCount, kNoId));
    const Push push{3.0f, kCount};
    WARN("a validation ERROR about the push constant range is expected on stderr next");
    // 4 bytes of push constants for an 8-byte block: the layer reports the pipeline, the harness
    // refuses to run it and does not cache it.
    CHECK_THROWS_WITH(vk.run(spirv, {&values, &ids}, &push, 4, groups(), 1, 1),
                      Catch::Contains("validation layer reported an error"));
    const size_t after_first = vk.validation_messages();
    CHECK(after_first > 0);
    CHECK_THROWS(vk.run(spirv, {&values, &ids}, &push, 4, groups(), 1, 1));
    CHECK(vk.validation_messages() > after_first);
    CHECK(read_buffer<uint32_t>(ids)[0] == kNoId);  // nothing ran
}

TEST_CASE("host helpers", "[host]") {
    const std::vector<uint16_t> v{1, 2, 3};
    const ComputeBuffer b = make_buffer(v);
    CHECK(b.bytes.size() == 6);
    CHECK(read_buffer<uint16_t>(b) == v);
    CHECK_THROWS_AS(read_buffer<uint32_t>(b), std::invalid_argument);
    CHECK_THROWS_WITH(load_spirv("/nonexistent/x.spv"), Catch::Contains("/nonexistent/x.spv"));
}
