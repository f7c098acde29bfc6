// pdfsim_bench_gpu - GPU cost of the neighbour-rejection heuristics in a spatial-reuse-shaped
// compute pass (shaders/neighbour_bench.h), on whatever Vulkan device the loader picks
// (lavapipe when VK_DRIVER_FILES points at lvp_icd.x86_64.json).
//
// Per pixel, 8 neighbours on pdfsim_spatial_offset's golden-angle spiral (radius 30 px) are
// tested with (a) pdfsim_accept_geometric on a G-buffer, (b) pdfsim_comparison_lobe_unpack +
// pdfsim_comparison_acceptance on 4-byte packed lobe states, (c) pdfsim_acceptance_with_lobes with
// PDFSIM_HEURISTIC_HYBRID; the pass writes the sum of the acceptance weights per pixel. Each
// variant is built from GLSL and from HLSL. Inputs: a small analytic scene (ground, wall, three
// spheres, two spherical lights with shadows) rendered on the CPU into a G-buffer and into the
// lobe states a converged mean-direction estimator would hold, plus estimator noise.
//
// Timing: one untimed warm-up dispatch per pipeline (it compiles the pipeline), then --repeats
// rounds; each round runs every pipeline once (round-robin, so background load hits all
// variants alike) and reads its timestamp-query time. Reported: median (and min/max) ms per
// pass. The GPU results are checked against the same kernel compiled as C++ on a subsample of
// pixels, and the program fails when the validation layer reports anything.
//
//   pdfsim_bench_gpu [--size WxH] [--repeats N] [--history blocks|scattered]
//   defaults 1920x1080, 5, blocks (see make_scene for the two history layouts)
#include <pdfsim/pdfsim.hpp>

#include "vk_compute.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <random>
#include <string>
#include <vector>

#ifndef PDFSIM_BENCH_SPV_GLSL_0
#error "the build defines PDFSIM_BENCH_SPV_{GLSL,HLSL}_{0,1,2} to the .spv paths"
#endif

// The kernel, compiled as C++ for the reference check (same text as the shaders).
namespace bench_ref {
using namespace pdfsim;
const glm::uvec4* g_gbuffer = nullptr;
const std::uint32_t* g_lobes = nullptr;
inline pdfsim_uint4 bench_load_gbuffer(pdfsim_uint i) { return g_gbuffer[i]; }
inline pdfsim_uint bench_load_lobe(pdfsim_uint i) { return g_lobes[i]; }
#include "shaders/neighbour_bench.h"
}  // namespace bench_ref

namespace {

using pdfsim_test::ComputeBuffer;
using pdfsim_test::VulkanCompute;

const char* const kVariantNames[3] = {"geometric", "similarity", "hybrid"};

struct Options {
    uint32_t width = 1920;
    uint32_t height = 1080;
    uint32_t repeats = 5;
    bool scattered_history = false;
};

[[noreturn]] void usage(const char* msg) {
    std::fprintf(stderr, "pdfsim_bench_gpu: %s\nusage: pdfsim_bench_gpu [--size WxH] [--repeats N] [--history blocks|scattered]\n", msg);
    std::exit(2);
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&](const std::string& name) -> std::string {
            if (a.rfind(name + "=", 0) == 0) return a.substr(name.size() + 1);
            if (a == name && i + 1 < argc) return argv[++i];
            usage(("missing value for " + name).c_str());
        };
        if (a == "--help" || a == "-h") {
            std::printf("usage: pdfsim_bench_gpu [--size WxH] [--repeats N] [--history blocks|scattered]\n"
                        "  (defaults 1920x1080, 5, blocks)\n");
            std::exit(0);
        } else if (a.rfind("--size", 0) == 0) {
            std::string v = value("--size");
            unsigned w = 0, h = 0;
            char x = 0, extra = 0;
            if (std::sscanf(v.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w == 0 ||
                h == 0 || w > 8192 || h > 8192)
                usage("--size must be WxH with 1 <= W, H <= 8192");
            o.width = w;
            o.height = h;
        } else if (a.rfind("--repeats", 0) == 0) {
            std::string v = value("--repeats");
            char* end = nullptr;
            long n = std::strtol(v.c_str(), &end, 10);
            if (!end || *end != 0 || n < 1 || n > 1000) usage("--repeats must be in 1..1000");
            o.repeats = static_cast<uint32_t>(n);
        } else if (a.rfind("--history", 0) == 0) {
            std::string v = value("--history");
            if (v != "blocks" && v != "scattered") usage("--history must be blocks or scattered");
            o.scattered_history = v == "scattered";
        } else {
            usage(("unknown argument " + a).c_str());
        }
    }
    return o;
}

// ---------------------------------------------------------------------------------------------
// The synthetic scene.
// ---------------------------------------------------------------------------------------------
struct Sphere {
    glm::vec3 c;
    float r;
    float roughness;
    float albedo;
};
const Sphere kSpheres[3] = {
    {{-1.5f, 1.0f, 0.5f}, 1.0f, 0.25f, 0.7f},
    {{1.3f, 0.7f, -0.8f}, 0.7f, 0.05f, 0.9f},
    {{0.4f, 0.4f, 1.8f}, 0.4f, 0.6f, 0.3f},
};
struct Light {
    glm::vec3 c;
    float r;
    float power;
};
const Light kLights[2] = {
    {{-3.0f, 4.0f, -2.0f}, 0.4f, 40.0f},
    {{3.5f, 2.5f, 2.5f}, 0.6f, 25.0f},
};

float hit_sphere(glm::vec3 o, glm::vec3 d, const Sphere& s) {
    glm::vec3 oc = o - s.c;
    float b = glm::dot(oc, d);
    float c = glm::dot(oc, oc) - s.r * s.r;
    float disc = b * b - c;
    if (disc < 0.0f) return -1.0f;
    float sq = std::sqrt(disc);
    float t = -b - sq;
    if (t > 1e-4f) return t;
    t = -b + sq;
    return t > 1e-4f ? t : -1.0f;
}

bool occluded(glm::vec3 p, glm::vec3 to_light, float dist) {
    for (const Sphere& s : kSpheres) {
        float t = hit_sphere(p, to_light, s);
        if (t > 0.0f && t < dist) return true;
    }
    return false;
}

struct SceneBuffers {
    std::vector<glm::uvec4> gbuffer;
    std::vector<std::uint32_t> lobes;  // PdfsimPackedLobeState.data (4 bytes)
};

// Primary visibility from a pinhole camera, and per pixel the lobe state a converged estimator
// would hold: the mean direction of the visible lights' solid angles, weighted by their
// irradiance, shortened by each light's angular size, with a little estimator noise; pixels
// that see no light keep the uniform lobe. A converged estimator holds count 21 (the cap of 20,
// then this frame's sample: pdfsim_lobe_state_update). About 10 % of the pixels have a short
// history (count 0..20, as after a disocclusion): with `scattered` each pixel independently,
// with `blocks` (the default) whole 16 x 16-pixel tiles with one count each, since a disocclusion
// restarts a connected region together.
SceneBuffers make_scene(uint32_t width, uint32_t height, bool scattered) {
    SceneBuffers sb;
    const size_t n = size_t(width) * height;
    sb.gbuffer.resize(n);
    sb.lobes.resize(n);
    std::mt19937 rng(12345u);
    std::normal_distribution<float> gauss(0.0f, 1.0f);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    const uint32_t tiles_x = (width + 15) / 16, tiles_y = (height + 15) / 16;
    std::vector<float> tile_count(size_t(tiles_x) * tiles_y, 21.0f);
    for (float& c : tile_count)
        if (uni(rng) < 0.1f) c = std::floor(uni(rng) * 21.0f);
    const pdfsim::PdfsimParams defaults = pdfsim::pdfsim_params_default();

    const glm::vec3 eye(0.0f, 1.6f, -6.0f);
    const glm::vec3 forward = glm::normalize(glm::vec3(0.0f, 0.8f, 0.0f) - eye);
    const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), forward));
    const glm::vec3 up = glm::cross(forward, right);
    const float tan_half = std::tan(0.5f * 55.0f * 3.14159265f / 180.0f);
    const float aspect = float(width) / float(height);

    for (uint32_t y = 0; y < height; ++y) {
        for (uint32_t x = 0; x < width; ++x) {
            const size_t i = size_t(y) * width + x;
            float sx = (2.0f * (x + 0.5f) / width - 1.0f) * tan_half * aspect;
            float sy = (1.0f - 2.0f * (y + 0.5f) / height) * tan_half;
            glm::vec3 d = glm::normalize(forward + sx * right + sy * up);

            float t_best = 1e30f;
            glm::vec3 nrm(0.0f);
            float rough = 0.0f, albedo = 0.0f;
            // ground y = 0 and back wall z = 8 (up to y = 6)
            if (d.y < 0.0f) {
                float t = -eye.y / d.y;
                glm::vec3 p = eye + t * d;
                if (t < t_best && std::abs(p.x) < 12.0f && p.z < 8.0f) {
                    t_best = t;
                    nrm = {0.0f, 1.0f, 0.0f};
                    bool check = (int(std::floor(p.x)) + int(std::floor(p.z))) & 1;
                    rough = check ? 0.7f : 0.35f;
                    albedo = check ? 0.6f : 0.2f;
                }
            }
            if (d.z > 0.0f) {
                float t = (8.0f - eye.z) / d.z;
                glm::vec3 p = eye + t * d;
                if (t < t_best && p.y >= 0.0f && p.y < 6.0f && std::abs(p.x) < 12.0f) {
                    t_best = t;
                    nrm = {0.0f, 0.0f, -1.0f};
                    rough = 0.9f;
                    albedo = 0.5f;
                }
            }
            for (const Sphere& s : kSpheres) {
                float t = hit_sphere(eye, d, s);
                if (t > 0.0f && t < t_best) {
                    t_best = t;
                    nrm = glm::normalize(eye + t * d - s.c);
                    rough = s.roughness;
                    albedo = s.albedo;
                }
            }

            pdfsim::PdfsimLobeState lobe = pdfsim::pdfsim_lobe_state_reset();
            if (t_best >= 1e29f) {  // sky: depth 0 (rejected by the geometric test), no lobe
                sb.gbuffer[i] = glm::uvec4(pdfsim::pdfsim_pack_oct(-d, 16u), 0u, 0u, 0u);
            } else {
                glm::vec3 p = eye + t_best * d;
                float depth = t_best * glm::dot(d, forward);
                sb.gbuffer[i] = glm::uvec4(pdfsim::pdfsim_pack_oct(nrm, 16u), pdfsim::pdfsim_asuint(depth),
                                           pdfsim::pdfsim_asuint(rough), pdfsim::pdfsim_asuint(albedo));
                glm::vec3 sum(0.0f);
                float wsum = 0.0f;
                for (const Light& l : kLights) {
                    glm::vec3 v = l.c - p;
                    float dist = glm::length(v);
                    glm::vec3 dir = v / dist;
                    float cosn = glm::dot(dir, nrm);
                    if (cosn <= 0.0f || occluded(p + 1e-3f * nrm, dir, dist - l.r)) continue;
                    float w = l.power * cosn / (dist * dist);
                    // mean cosine of a uniform cone of half-angle asin(r / dist): (1 + cos) / 2
                    float sin_h = std::min(l.r / dist, 0.99f);
                    float mean_len = 0.5f * (1.0f + std::sqrt(1.0f - sin_h * sin_h));
                    sum += w * mean_len * dir;
                    wsum += w;
                }
                if (wsum > 0.0f) {
                    glm::vec3 mean = sum / wsum;
                    float len = glm::length(mean);
                    glm::vec3 jitter(gauss(rng), gauss(rng), gauss(rng));
                    glm::vec3 noisy = mean + 0.01f * jitter;  // estimator noise
                    float noisy_len = glm::length(noisy);
                    lobe.mean = noisy * (std::min(len, 0.9995f) / noisy_len);
                    lobe.weight = wsum * 20.0f;
                }
                if (scattered)
                    lobe.count = uni(rng) < 0.1f ? std::floor(uni(rng) * 21.0f) : 21.0f;
                else
                    lobe.count = tile_count[size_t(y / 16) * tiles_x + x / 16];
                if (!(lobe.weight > 0.0f)) lobe.mean = glm::vec3(0.0f);
            }
            sb.lobes[i] = pdfsim::pdfsim_lobe_state_pack(lobe, defaults.vmf_alpha).data;
        }
    }
    return sb;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

struct Pipeline {
    const char* lang;
    uint32_t variant;
    std::vector<uint32_t> spirv;
    std::vector<double> ms;
    std::vector<float> result;
};

}  // namespace

int main(int argc, char** argv) {
    try {
        const Options opt = parse(argc, argv);
        const uint32_t W = opt.width, H = opt.height;
        const size_t n = size_t(W) * H;

        auto t0 = std::chrono::steady_clock::now();
        SceneBuffers scene = make_scene(W, H, opt.scattered_history);
        double scene_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

        pdfsim::PdfsimParams params = pdfsim::pdfsim_params_default();
        params.heuristic = pdfsim::PDFSIM_HEURISTIC_HYBRID;
        params.spatial_samples = bench_ref::BENCH_NEIGHBOURS;
        params.spatial_radius = 30.0f;
        params.viewport_width = W;
        params.viewport_height = H;
        params.frame_index = 7u;
        static_assert(sizeof(params) <= 128, "push constant block is one PdfsimParams, within the 128-byte minimum");

        std::vector<Pipeline> pipes = {
            {"GLSL", 0, pdfsim_test::load_spirv(PDFSIM_BENCH_SPV_GLSL_0), {}, {}},
            {"GLSL", 1, pdfsim_test::load_spirv(PDFSIM_BENCH_SPV_GLSL_1), {}, {}},
            {"GLSL", 2, pdfsim_test::load_spirv(PDFSIM_BENCH_SPV_GLSL_2), {}, {}},
            {"HLSL", 0, pdfsim_test::load_spirv(PDFSIM_BENCH_SPV_HLSL_0), {}, {}},
            {"HLSL", 1, pdfsim_test::load_spirv(PDFSIM_BENCH_SPV_HLSL_1), {}, {}},
            {"HLSL", 2, pdfsim_test::load_spirv(PDFSIM_BENCH_SPV_HLSL_2), {}, {}},
        };

        VulkanCompute vk;
        ComputeBuffer gbuf = pdfsim_test::make_buffer(scene.gbuffer);
        ComputeBuffer lobes = pdfsim_test::make_buffer(scene.lobes);
        ComputeBuffer out = pdfsim_test::make_buffer(std::vector<float>(n, -1.0f));
        const uint32_t gx = (W + 7) / 8, gy = (H + 7) / 8;

        std::printf("pdfsim_bench_gpu: neighbour rejection pass, %ux%u, %u neighbours, radius %.0f px\n", W, H,
                    bench_ref::BENCH_NEIGHBOURS, params.spatial_radius);
        std::printf("device: %s\n", vk.device_name().c_str());
        std::printf("inputs: G-buffer %zu B/px, lobe states %zu B/px, output 4 B/px, short histories %s (scene built in %.2f s)\n",
                    sizeof(glm::uvec4), sizeof(pdfsim::PdfsimPackedLobeState), opt.scattered_history ? "scattered" : "in blocks", scene_s);
        std::fflush(stdout);

        // Warm-up: compiles each pipeline (hundreds of ms on lavapipe unless Mesa's cache has it).
        for (Pipeline& p : pipes) {
            auto w0 = std::chrono::steady_clock::now();
            std::fill(out.bytes.begin(), out.bytes.end(), uint8_t(0xff));
            vk.run(p.spirv, {&gbuf, &lobes, &out}, &params, sizeof(params), gx, gy, 1);
            p.result = pdfsim_test::read_buffer<float>(out);
            double ws = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
            std::printf("warm-up %s %-10s %.2f s (pipeline creation + one pass + transfers)\n", p.lang,
                        kVariantNames[p.variant], ws);
            std::fflush(stdout);
        }
        for (uint32_t r = 0; r < opt.repeats; ++r) {
            for (Pipeline& p : pipes) {
                double ms = -1.0;
                vk.run(p.spirv, {&gbuf, &lobes, &out}, &params, sizeof(params), gx, gy, 1, &ms, 1);
                p.ms.push_back(ms);
            }
        }

        // Reference check: the same kernel as C++ on a subsample of pixels.
        bench_ref::g_gbuffer = scene.gbuffer.data();
        bench_ref::g_lobes = scene.lobes.data();
        const size_t stride = std::max<size_t>(1, n / 20000);
        size_t checked = 0, bad = 0;
        double worst = 0.0;
        std::vector<double> mean_accept(pipes.size(), 0.0);
        for (size_t k = 0; k < pipes.size(); ++k) {
            double s = 0.0;
            for (float v : pipes[k].result) s += v;
            mean_accept[k] = s / (double(n) * bench_ref::BENCH_NEIGHBOURS);
        }
        for (size_t i = 0; i < n; i += stride) {
            glm::uvec2 px(uint32_t(i % W), uint32_t(i / W));
            for (uint32_t v = 0; v < 3; ++v) {
                float ref = bench_ref::bench_pixel(px, params, v);
                for (const Pipeline& p : pipes) {
                    if (p.variant != v) continue;
                    double diff = std::abs(double(p.result[i]) - double(ref));
                    worst = std::max(worst, diff);
                    ++checked;
                    if (!(diff <= 1e-2)) ++bad;  // NaN counts as bad
                }
            }
        }

        std::printf("\n%-5s %-11s %10s %10s %10s %12s\n", "lang", "variant", "median_ms", "min_ms", "max_ms",
                    "mean_accept");
        double med[2][3] = {};
        for (size_t k = 0; k < pipes.size(); ++k) {
            const Pipeline& p = pipes[k];
            double m = median(p.ms);
            med[std::strcmp(p.lang, "GLSL") == 0 ? 0 : 1][p.variant] = m;
            std::printf("%-5s %-11s %10.3f %10.3f %10.3f %12.4f\n", p.lang, kVariantNames[p.variant], m,
                        *std::min_element(p.ms.begin(), p.ms.end()), *std::max_element(p.ms.begin(), p.ms.end()),
                        mean_accept[k]);
        }
        std::printf("\n%-5s %22s %22s\n", "lang", "similarity/geometric", "hybrid/geometric");
        for (int l = 0; l < 2; ++l)
            std::printf("%-5s %22.2f %22.2f\n", l == 0 ? "GLSL" : "HLSL", med[l][1] / med[l][0], med[l][2] / med[l][0]);
        std::printf("\nms per pass: timestamp queries around one dispatch, median of %u rounds after 1 warm-up\n",
                    opt.repeats);
        std::printf("reference check (C++ build of the same kernel): %zu pixel-variants, %zu differ by > 0.01, "
                    "max |diff| %.3g\n",
                    checked, bad, worst);
        const size_t validation = vk.validation_messages();
        std::printf("validation messages: %zu\n", validation);

        int rc = 0;
        if (validation != 0) {
            std::fprintf(stderr, "pdfsim_bench_gpu: the validation layer reported %zu messages\n", validation);
            rc = 1;
        }
        // A few threshold flips (a dot product exactly at normal_threshold, exp/log rounding
        // amplified by beta = 30) are expected; more than 0.5 % means a broken shader build.
        if (bad * 200 > checked) {
            std::fprintf(stderr, "pdfsim_bench_gpu: GPU results disagree with the C++ kernel\n");
            rc = 1;
        }
        return rc;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pdfsim_bench_gpu: %s\n", e.what());
        return 1;
    }
}
