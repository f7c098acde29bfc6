// pdfsim_bench_spatial_stage - GPU cost of the whole spatial stage (pdfsim_spatial_resampling) with
// today's lobe path (the bridge unpacks each neighbour's 4-byte state, the stage fits its comparison
// lobe) against PDFSIM_BRIDGE_PACKED_LOBES (the stage decodes the comparison lobe from the bits,
// pdfsim_comparison_lobe_unpack, and the pixel's own lobe through pdfsim_spatial_resampling_packed).
// Bridge and body: shaders/spatial_stage_bench.h, one portable text compiled as GLSL (timed) and
// HLSL (run once, compared), each with PDFSIM_BRIDGE_PACKED_LOBES = 0 and 1.
//
// Per pixel: 8 neighbours (radius 30 px), 1/M, no bias correction (no shadow rays), geometric,
// similarity and hybrid heuristics (push constants). Inputs: a synthetic G-buffer (tilted normals,
// a depth step every 64 columns), reservoirs of two point lights, and lobe states packed from
// converged estimates pointing at the pixel's light (regions of 37 px, so neighbours disagree at
// region borders), 10 % of them with short histories.
//
// Timing: one untimed warm-up dispatch per pipeline, then --repeats rounds; each round runs, per
// heuristic, the two modes back to back (A B, then B A in the next round), so load from other
// processes hits both alike; the ratio packed / unpacked is taken within each round and its median
// reported with the medians of the times. Checks (exit 1 when they fail): the geometric heuristic
// gives bit-identical outputs in both modes (it reads no lobe); elsewhere each pixel's
// acceptance sum agrees within 8 x 2e-3 (tests/stage_contracts, test_packed_lobes.cpp); the
// validation layer stays silent. The load is printed: load average before, and the cores other
// processes used during the run (/proc/stat minus this process's CPU time).
//
//   pdfsim_bench_spatial_stage [--size WxH] [--repeats N]     defaults 960x540, 7
#include <pdfsim/pdfsim.hpp>

#include "vk_compute.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#ifndef PDFSIM_STAGE_BENCH_SPV_GLSL_0
#error "the build defines PDFSIM_STAGE_BENCH_SPV_{GLSL,HLSL}_{0,1} to the .spv paths"
#endif

namespace {

using pdfsim_test::ComputeBuffer;
using pdfsim_test::VulkanCompute;

[[noreturn]] void usage(const char* why)
{
    std::fprintf(stderr, "pdfsim_bench_spatial_stage: %s\nusage: pdfsim_bench_spatial_stage [--size WxH] [--repeats N]\n", why);
    std::exit(2);
}

struct Options
{
    uint32_t width = 960, height = 540, repeats = 7;
};

Options parse(int argc, char** argv)
{
    Options o;
    for (int i = 1; i < argc; ++i)
    {
        std::string a = argv[i];
        if (a == "--help" || a == "-h")
        {
            std::printf("usage: pdfsim_bench_spatial_stage [--size WxH] [--repeats N]   (defaults 960x540, 7)\n");
            std::exit(0);
        }
        if (i + 1 >= argc) usage(("missing value for " + a).c_str());
        std::string v = argv[++i];
        if (a == "--size")
        {
            unsigned w = 0, h = 0;
            char x = 0, extra = 0;
            if (std::sscanf(v.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 8 || h < 8 ||
                w > 4096 || h > 4096)
                usage("--size must be WxH with 8 <= W, H <= 4096");
            o.width = w;
            o.height = h;
        }
        else if (a == "--repeats")
        {
            char* end = nullptr;
            long n = std::strtol(v.c_str(), &end, 10);
            if (!end || *end != 0 || n < 1 || n > 1000) usage("--repeats must be in 1..1000");
            o.repeats = uint32_t(n);
        }
        else
            usage(("unknown argument " + a).c_str());
    }
    return o;
}

struct Scene
{
    std::vector<glm::uvec4> gbuffer;
    std::vector<glm::uvec4> reservoirs;
    std::vector<uint32_t> lobes;
};

Scene make_scene(uint32_t W, uint32_t H, float alpha)
{
    using namespace pdfsim;
    Scene s;
    const size_t n = size_t(W) * H;
    s.gbuffer.resize(n);
    s.reservoirs.resize(n);
    s.lobes.resize(n);
    std::mt19937 g(12345u);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const glm::vec3 light_dir[2] = {glm::normalize(glm::vec3(-0.6f, 0.8f, 0.3f)), glm::normalize(glm::vec3(0.6f, 0.5f, 0.6f))};
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x)
        {
            const size_t i = size_t(y) * W + x;
            const glm::vec3 nrm = glm::normalize(glm::vec3(0.15f * std::sin(0.05f * float(x)), 1.0f, 0.15f * std::cos(0.07f * float(y))));
            const float depth = 5.0f + 0.01f * float(y) + ((x / 64u) % 2u ? 1.0f : 0.0f);
            const bool checker = ((x / 16u) + (y / 16u)) % 2u != 0u;
            s.gbuffer[i] = glm::uvec4(pdfsim_pack_oct(nrm, 16u), pdfsim_asuint(depth), pdfsim_asuint(checker ? 0.3f : 0.7f),
                                      pdfsim_asuint(checker ? 0.2f : 0.6f));
            const uint32_t light = ((x / 37u) + (y / 37u)) % 3u == 0u ? 1u : 0u;
            PdfsimReservoir r = pdfsim_reservoir_empty();
            r.light_id = light;
            r.light_uv = pdfsim_float2(u(g), u(g));
            r.target = 1.0f;
            r.weight_sum = 1.0f;
            r.W = 1.0f;
            r.M = 20.0f;
            s.reservoirs[i] = pdfsim_reservoir_pack(r).data;
            PdfsimLobeState l = pdfsim_lobe_state_reset();
            const bool short_history = ((x / 29u) * 7u + (y / 29u)) % 10u == 0u;
            l.count = short_history ? float(g() % 21u) : 21.0f;
            const float len = 0.7f + 0.29f * u(g);
            const glm::vec3 d = glm::normalize(light_dir[light] + 0.01f * glm::vec3(u(g) - 0.5f, u(g) - 0.5f, u(g) - 0.5f));
            l.mean = d * len;
            l.weight = l.count > 0.0f ? l.count : 0.0f;
            if (!(l.weight > 0.0f)) l.mean = glm::vec3(0.0f);
            s.lobes[i] = pdfsim_lobe_state_pack(l, alpha).data;
        }
    return s;
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Busy ticks of all CPUs (/proc/stat: user nice system irq softirq steal) and this process's CPU time.
double busy_seconds()
{
    std::ifstream f("/proc/stat");
    std::string cpu;
    double v[8] = {};
    f >> cpu >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5] >> v[6] >> v[7];
    return (v[0] + v[1] + v[2] + v[5] + v[6] + v[7]) / double(sysconf(_SC_CLK_TCK));
}
double own_seconds()
{
    rusage r{};
    getrusage(RUSAGE_SELF, &r);
    return double(r.ru_utime.tv_sec + r.ru_stime.tv_sec) + 1e-6 * double(r.ru_utime.tv_usec + r.ru_stime.tv_usec);
}
std::string loadavg()
{
    std::ifstream f("/proc/loadavg");
    std::string a, b, c;
    f >> a >> b >> c;
    return a + " " + b + " " + c;
}

const char* const kHeuristicNames[3] = {"geometric", "similarity", "hybrid"};
const uint32_t kHeuristics[3] = {pdfsim::PDFSIM_HEURISTIC_GEOMETRIC, pdfsim::PDFSIM_HEURISTIC_SIMILARITY,
                                 pdfsim::PDFSIM_HEURISTIC_HYBRID};

struct Output
{
    std::vector<uint32_t> reservoir;
    std::vector<float> sum;
};

}  // namespace

int main(int argc, char** argv)
{
    try
    {
        const Options opt = parse(argc, argv);
        const uint32_t W = opt.width, H = opt.height;
        const size_t n = size_t(W) * H;
        pdfsim::PdfsimParams params = pdfsim::pdfsim_params_default();
        params.spatial_samples = 8u;
        params.spatial_radius = 30.0f;
        params.viewport_width = W;
        params.viewport_height = H;
        params.frame_index = 7u;
        params.bias_correction = pdfsim::PDFSIM_BIAS_CORRECTION_OFF;
        const Scene scene = make_scene(W, H, params.vmf_alpha);

        const std::vector<uint32_t> spv[2][2] = {
            {pdfsim_test::load_spirv(PDFSIM_STAGE_BENCH_SPV_GLSL_0), pdfsim_test::load_spirv(PDFSIM_STAGE_BENCH_SPV_GLSL_1)},
            {pdfsim_test::load_spirv(PDFSIM_STAGE_BENCH_SPV_HLSL_0), pdfsim_test::load_spirv(PDFSIM_STAGE_BENCH_SPV_HLSL_1)}};
        VulkanCompute vk;
        ComputeBuffer gbuf = pdfsim_test::make_buffer(scene.gbuffer);
        ComputeBuffer res = pdfsim_test::make_buffer(scene.reservoirs);
        ComputeBuffer lobes = pdfsim_test::make_buffer(scene.lobes);
        ComputeBuffer out_r = pdfsim_test::make_buffer(std::vector<glm::uvec4>(n, glm::uvec4(0u)));
        ComputeBuffer out_s = pdfsim_test::make_buffer(std::vector<float>(n, 0.0f));
        const uint32_t gx = (W + 7) / 8, gy = (H + 7) / 8;
        std::printf("pdfsim_bench_spatial_stage: pdfsim_spatial_resampling, %ux%u, %u neighbours, radius %.0f px, 1/M, no "
                    "shadow rays\ndevice: %s\nload average before: %s\n",
                    W, H, params.spatial_samples, params.spatial_radius, vk.device_name().c_str(), loadavg().c_str());
        std::fflush(stdout);

        auto run = [&](int lang, int mode, uint32_t heuristic, double* ms) {
            params.heuristic = heuristic;
            vk.run(spv[lang][mode], {&gbuf, &res, &lobes, &out_r, &out_s}, &params, sizeof(params), gx, gy, 1, ms, 1);
        };
        auto read = [&]() {
            Output o;
            o.reservoir = pdfsim_test::read_buffer<uint32_t>(out_r);
            o.sum = pdfsim_test::read_buffer<float>(out_s);
            return o;
        };
        // Warm-up (pipeline creation) and the outputs of every pipeline and heuristic.
        Output result[2][2][3];
        for (int lang = 0; lang < 2; ++lang)
            for (int mode = 0; mode < 2; ++mode)
                for (int h = 0; h < 3; ++h)
                {
                    run(lang, mode, kHeuristics[h], nullptr);
                    result[lang][mode][h] = read();
                }

        const double b0 = busy_seconds(), c0 = own_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<double> ms[3][2], ratio[3];
        for (uint32_t r = 0; r < opt.repeats; ++r)
            for (int h = 0; h < 3; ++h)
            {
                double t[2] = {};
                for (int k = 0; k < 2; ++k)
                {
                    const int mode = (r % 2u == 0u) ? k : 1 - k;  // A B, then B A
                    run(0, mode, kHeuristics[h], &t[mode]);
                    ms[h][mode].push_back(t[mode]);
                }
                ratio[h].push_back(t[1] / t[0]);
            }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double others = (busy_seconds() - b0 - (own_seconds() - c0)) / wall;

        std::printf("\n%-11s %-9s %10s %10s %10s   %s\n", "heuristic", "mode", "median_ms", "min_ms", "max_ms", "packed/unpacked (median of rounds) [min-max]");
        for (int h = 0; h < 3; ++h)
            for (int mode = 0; mode < 2; ++mode)
            {
                const std::vector<double>& v = ms[h][mode];
                std::printf("%-11s %-9s %10.2f %10.2f %10.2f", kHeuristicNames[h], mode ? "packed" : "unpacked", median(v),
                            *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end()));
                if (mode)
                    std::printf("   %.3f [%.3f-%.3f]", median(ratio[h]), *std::min_element(ratio[h].begin(), ratio[h].end()),
                                *std::max_element(ratio[h].begin(), ratio[h].end()));
                std::printf("\n");
            }
        std::printf("\nGLSL timed, %u rounds after 1 warm-up per pipeline; wall %.1f s; other processes used %.2f cores on "
                    "average (of %ld)\n",
                    opt.repeats, wall, others, sysconf(_SC_NPROCESSORS_ONLN));

        // Checks.
        int rc = 0;
        for (int lang = 0; lang < 2; ++lang)
            for (int h = 0; h < 3; ++h)
            {
                const Output &a = result[lang][0][h], &b = result[lang][1][h];
                size_t same = 0, bad = 0;
                double worst = 0.0, mean = 0.0;
                for (size_t i = 0; i < n; ++i)
                {
                    const bool eq = std::memcmp(&a.reservoir[4 * i], &b.reservoir[4 * i], 16) == 0 &&
                                    std::memcmp(&a.sum[i], &b.sum[i], 4) == 0;
                    same += eq ? 1u : 0u;
                    const double d = std::fabs(double(a.sum[i]) - double(b.sum[i]));
                    worst = std::max(worst, d);
                    mean += a.sum[i] > 0.0f ? a.sum[i] : 0.0f;
                    if (!(d <= 8 * 2e-3)) ++bad;
                }
                std::printf("%s %-10s packed vs unpacked: %.4f of pixels bit-identical, max |d acceptance sum| %.3g "
                            "(bound 0.016), mean acceptance sum %.3f\n",
                            lang ? "HLSL" : "GLSL", kHeuristicNames[h], double(same) / double(n), worst, mean / double(n));
                if (bad != 0 || (h == 0 && same != n))
                {
                    std::fprintf(stderr, "pdfsim_bench_spatial_stage: %s %s: the modes disagree (%zu pixels beyond the bound, "
                                 "%zu of %zu bit-identical)\n", lang ? "HLSL" : "GLSL", kHeuristicNames[h], bad, same, n);
                    rc = 1;
                }
            }
        const size_t validation = vk.validation_messages();
        std::printf("validation messages: %zu\n", validation);
        if (validation != 0) rc = 1;
        return rc;
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "pdfsim_bench_spatial_stage: %s\n", e.what());
        return 1;
    }
}
