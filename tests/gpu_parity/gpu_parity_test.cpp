// tests/gpu_parity/gpu_parity_test.cpp - GPU parity: the GLSL and the HLSL build of one parity
// shader (parity_body.h) evaluate every public pdfsim function, the analytic bridge and the three
// stages on a shared input table; the results must match the C++ mirror (same text, pdfsim::
// with GLM). Also: a PdfsimParams pushed as push constants and stored in a storage buffer is read
// back field by field, in both languages. Every run must leave the validation layer silent.
//
// Needs a Vulkan device (lavapipe: VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json);
// without one the harness throws and the test fails.
#include <catch2/catch.hpp>

// The packed-lobes build of this test (tests/gpu_parity/CMakeLists.txt) names its cases apart.
#ifndef PARITY_TEST_PREFIX
#define PARITY_TEST_PREFIX "gpu_parity: "
#endif

#include "parity_layout.h"
#include "parity_mirror.hpp"
#include "vk_compute.hpp"

#include <pdfsim/pdfsim.hpp>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <type_traits>
#include <string>
#include <vector>

#if !defined(PARITY_GLSL_SPVS) || !defined(PARITY_HLSL_SPVS) || !defined(PARITY_DXC_SPVS) || !defined(PARITY_SLANG_SPVS)
#error "PARITY_{GLSL,HLSL,DXC,SLANG}_SPVS must list the parts of the parity shader (\"a.spv\", \"b.spv\", ...)"
#endif

using pdfsim_test::ComputeBuffer;
using pdfsim_test::VulkanCompute;

namespace {

struct Push {
    uint32_t rows;
    uint32_t functions;
};

const parity::Table& table()
{
    static const parity::Table t = parity::make_table();
    return t;
}
const std::vector<uint32_t>& scene()
{
    static const std::vector<uint32_t> s = parity::make_scene();
    return s;
}
const parity::Evaluation& cpu()
{
    static const parity::Evaluation e = parity::evaluate_cpu(table(), scene());
    return e;
}

const std::vector<std::string> kGlslParts = {PARITY_GLSL_SPVS};
const std::vector<std::string> kHlslParts = {PARITY_HLSL_SPVS};
// The same HLSL built by DXC (-spirv -HV 2021) and by Slang (-lang hlsl); empty when the build
// found no DXC/Slang (tests/tools/hlsl_compilers.cmake), and then those cases fail, not skip.
const std::vector<std::string> kDxcParts = {PARITY_DXC_SPVS};
const std::vector<std::string> kSlangParts = {PARITY_SLANG_SPVS};

void require_built(const char* compiler, const std::vector<std::string>& parts)
{
    if (parts.empty() || parts.front().empty())
        FAIL(compiler << " SPIR-V was not built: run scripts/install-deps.sh (it fetches DXC and Slang), "
                         "then configure and build again");
}

// Runs every part of one language's parity shader over the whole table, into one output buffer
// (each part writes only its own functions; the others keep the sentinel).
std::vector<uint32_t> run_gpu(VulkanCompute& vk, const std::vector<std::string>& parts)
{
    const parity::Table& t = table();
    ComputeBuffer in = pdfsim_test::make_buffer(t.words);
    ComputeBuffer out = pdfsim_test::make_buffer(std::vector<uint32_t>(cpu().out.size(), parity::kSentinel));
    ComputeBuffer sc = pdfsim_test::make_buffer(scene());
    const Push push{t.rows, parity::function_count()};
    REQUIRE(parts.size() == size_t(PARITY_PARTS));
    for (const std::string& spv : parts)
        vk.run(pdfsim_test::load_spirv(spv), {&in, &out, &sc}, &push, sizeof push, t.rows / parity::group_size(),
               parity::function_count(), 1);
    return pdfsim_test::read_buffer<uint32_t>(out);
}

// How many mismatches the failure message lists (PARITY_MAX_REPORT overrides the default 40).
size_t max_report()
{
    const char* v = std::getenv("PARITY_MAX_REPORT");
    return v ? static_cast<size_t>(std::strtoul(v, nullptr, 10)) : 40;
}

// Prints the statistics and writes them to <build>/tests/gpu_parity/gpu_parity_report_<name>.md.
void write_report(const std::string& name, const std::string& title, const std::string& device, const parity::Comparison& c)
{
    std::ostringstream o;
    o << "## GPU parity: " << title << "\n\nDevice: " << device << "\nTable: " << table().rows << " rows x "
      << parity::function_count() << " functions\nTolerance: float words |gpu - cpu| <= max(1e-5 |cpu|, floor), floor per "
      << "function (1e-6 for unit-scale outputs, 1e-6/(4 pi) for vMF densities, FLT_MIN for purely relative ones); "
      << "integer, packed and exact-by-construction words bit for bit.\n\n"
      << parity::report(title.c_str(), c);
    std::cout << o.str() << std::endl;
    std::ofstream f(std::string(PARITY_REPORT_DIR) + "/gpu_parity_report_" + name + ".md");
    f << o.str();
}

void check_language(const char* language, const std::vector<std::string>& spv)
{
    VulkanCompute vk;
    const std::string device = vk.device_name();
    INFO("device: " << device);
    const std::vector<uint32_t> gpu = run_gpu(vk, spv);
    // PARITY_DUMP_DIR=<dir>: also write the raw GPU and C++ outputs and the table, for debugging.
    if (const char* dir = std::getenv("PARITY_DUMP_DIR")) {
        std::ofstream(std::string(dir) + "/parity_" + language + "_gpu.bin", std::ios::binary)
            .write(reinterpret_cast<const char*>(gpu.data()), std::streamsize(gpu.size() * 4));
        std::ofstream(std::string(dir) + "/parity_cpu.bin", std::ios::binary)
            .write(reinterpret_cast<const char*>(cpu().out.data()), std::streamsize(cpu().out.size() * 4));
        std::ofstream(std::string(dir) + "/parity_in.bin", std::ios::binary)
            .write(reinterpret_cast<const char*>(table().words.data()), std::streamsize(table().words.size() * 4));
    }
    const parity::Comparison c = parity::compare(table(), cpu(), gpu, max_report());
    write_report(language, std::string(language) + " vs C++", device, c);
    INFO("first mismatches:\n" << c.first_mismatches);
    CHECK(c.mismatches == 0);
    // Known answers (closed forms and IEEE bit patterns computed on the host): agreement with the
    // C++ mirror checks the compilers; these check the logic on the GPU too.
    const parity::KnownCheck k = parity::check_known_answers(table(), gpu);
    INFO(language << ": " << k.failures << " of " << k.checked << " known answers missed:\n" << k.text);
    CHECK(k.checked > 0u);
    CHECK(k.failures == 0u);
    CHECK(vk.validation_messages() == 0);
}

}  // namespace

TEST_CASE(PARITY_TEST_PREFIX "GLSL build matches the C++ mirror on every function and row", "[gpu]")
{
    check_language("GLSL", kGlslParts);
}

// PARITY_MIRROR_GLSL_AND_DXC_ONLY (the packed-lobe suite, CMakeLists.txt): the HLSL-through-glslang
// and Slang builds are not run against the mirror there (CI time); glslang's HLSL is still run
// against GLSL below, and every build is still compiled and validated.
#ifndef PARITY_MIRROR_GLSL_AND_DXC_ONLY
TEST_CASE(PARITY_TEST_PREFIX "HLSL build matches the C++ mirror on every function and row", "[gpu]")
{
    check_language("HLSL", kHlslParts);
}
#endif

TEST_CASE(PARITY_TEST_PREFIX "HLSL built by DXC matches the C++ mirror on every function and row", "[gpu]")
{
    require_built("DXC", kDxcParts);
    check_language("HLSL-DXC", kDxcParts);
}

#ifndef PARITY_MIRROR_GLSL_AND_DXC_ONLY
TEST_CASE(PARITY_TEST_PREFIX "HLSL built by Slang matches the C++ mirror on every function and row", "[gpu]")
{
    require_built("Slang", kSlangParts);
    check_language("HLSL-Slang", kSlangParts);
}
#endif

TEST_CASE(PARITY_TEST_PREFIX "GLSL and HLSL builds agree with each other", "[gpu]")
{
    VulkanCompute vk;
    const std::vector<uint32_t> glsl = run_gpu(vk, kGlslParts);
    const std::vector<uint32_t> hlsl = run_gpu(vk, kHlslParts);
    // Same tolerances as against C++, with the GLSL result in the role of the reference.
    parity::Evaluation as_ref{glsl, cpu().kind};
    const parity::Comparison c = parity::compare(table(), as_ref, hlsl);
    write_report("HLSL-vs-GLSL", "HLSL vs GLSL", vk.device_name(), c);
    INFO("first mismatches (\"C++\" = GLSL, \"GPU\" = HLSL):\n" << c.first_mismatches);
    CHECK(c.mismatches == 0);
    CHECK(vk.validation_messages() == 0);
}

// ---- PdfsimParams across the boundary ------------------------------------------------------------
// (Once: the packed-lobes build, PARITY_SKIP_PARAMS_LAYOUT, changes nothing here.)
#ifndef PARITY_SKIP_PARAMS_LAYOUT
namespace {

// Every field in declaration order, read by name on the host (the shader writes them by name).
#define PARITY_PARAMS_FIELDS(X) \
    X(heuristic) X(normalization) X(acceptance) X(hybrid_count) X(normal_threshold) X(depth_threshold) \
    X(roughness_threshold) X(albedo_threshold) X(lin_min_roughness) X(lin_min_distance) X(vmf_alpha) X(vmf_beta) \
    X(hard_threshold) X(large_sharpness_approx) X(hybrid_count_scale) X(estimator_cap) X(moving_light_lambda) \
    X(history_cap) X(initial_candidates) X(spatial_samples) X(spatial_radius) X(visibility_reuse) X(estimator_sample) \
    X(frame_index) X(viewport_width) X(viewport_height) X(bias_correction) X(temporal_search_radius) \
    X(temporal_normal_threshold) X(temporal_depth_threshold) X(visibility_change_factor) X(history_rise_ratio)

template <class T>
uint32_t field_bits(T v)
{
    static_assert(sizeof(T) == 4, "PdfsimParams fields are 32-bit");
    uint32_t u;
    std::memcpy(&u, &v, 4);
    return u;
}
template <class T>
void set_field(T& field, uint32_t i, uint32_t salt)
{
    if constexpr (std::is_same<T, float>::value)
        field = 1.5f + static_cast<float>(i) * 0.25f + static_cast<float>(salt);  // distinct per field and copy
    else
        field = 0x01000000u * (salt + 1u) + 0x100u * i + 7u;
}

pdfsim::PdfsimParams distinct_params(uint32_t salt)
{
    pdfsim::PdfsimParams p{};
    uint32_t i = 0;
#define PARITY_SET(name) set_field(p.name, i++, salt);
    PARITY_PARAMS_FIELDS(PARITY_SET)
#undef PARITY_SET
    return p;
}

std::vector<std::pair<const char*, uint32_t>> fields_of(const pdfsim::PdfsimParams& p)
{
    std::vector<std::pair<const char*, uint32_t>> v;
#define PARITY_GET(name) v.emplace_back(#name, field_bits(p.name));
    PARITY_PARAMS_FIELDS(PARITY_GET)
#undef PARITY_GET
    return v;
}

void check_params_layout(const char* spv)
{
    VulkanCompute vk;
    INFO("device: " << vk.device_name());
    const pdfsim::PdfsimParams pushed = distinct_params(0);
    const pdfsim::PdfsimParams stored = distinct_params(16);
    const auto want_push = fields_of(pushed);
    const auto want_buf = fields_of(stored);
    REQUIRE(want_push.size() == sizeof(pdfsim::PdfsimParams) / 4);  // the list names every field
    ComputeBuffer buf = pdfsim_test::make_buffer(std::vector<pdfsim::PdfsimParams>{stored});
    ComputeBuffer out = pdfsim_test::make_buffer(std::vector<uint32_t>(2 * want_push.size(), parity::kSentinel));
    vk.run(pdfsim_test::load_spirv(spv), {&buf, &out}, &pushed, sizeof pushed, 1, 1, 1);
    const std::vector<uint32_t> got = pdfsim_test::read_buffer<uint32_t>(out);
    for (size_t i = 0; i < want_push.size(); ++i) {
        INFO("field " << want_push[i].first << " (word " << i << ")");
        CHECK(got[i] == want_push[i].second);
        CHECK(got[want_push.size() + i] == want_buf[i].second);
    }
    CHECK(vk.validation_messages() == 0);
}

}  // namespace

TEST_CASE(PARITY_TEST_PREFIX "PdfsimParams as push constant and storage buffer, field by field (GLSL)", "[gpu]")
{
    check_params_layout(PARAMS_LAYOUT_GLSL_SPV);
}

TEST_CASE(PARITY_TEST_PREFIX "PdfsimParams as push constant and storage buffer, field by field (HLSL)", "[gpu]")
{
    check_params_layout(PARAMS_LAYOUT_HLSL_SPV);
}

TEST_CASE(PARITY_TEST_PREFIX "PdfsimParams as push constant and storage buffer, field by field (HLSL, DXC)", "[gpu]")
{
    require_built("DXC", {PARAMS_LAYOUT_DXC_SPV});
    check_params_layout(PARAMS_LAYOUT_DXC_SPV);
}

TEST_CASE(PARITY_TEST_PREFIX "PdfsimParams as push constant and storage buffer, field by field (HLSL, Slang)", "[gpu]")
{
    require_built("Slang", {PARAMS_LAYOUT_SLANG_SPV});
    check_params_layout(PARAMS_LAYOUT_SLANG_SPV);
}
#endif  // PARITY_SKIP_PARAMS_LAYOUT
