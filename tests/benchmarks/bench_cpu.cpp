// pdfsim_bench_cpu - single-threaded CPU cost of the core pdfsim functions (the C++ build of the
// portable headers, the same text the shaders compile).
//
// Every benchmark walks a table of kCount pre-generated random inputs (one call per iteration,
// the index wraps), so nothing can be constant-folded, and passes each result to
// benchmark::DoNotOptimize. Consecutive calls are independent, so the numbers are throughput
// (the CPU may overlap neighbouring calls), in ns per call. BM_baseline_load is the loop, load
// and DoNotOptimize alone.
//
//   pdfsim_bench_cpu [Google Benchmark flags, e.g. --benchmark_min_time=0.01]
#include <pdfsim/pdfsim.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace {

using namespace pdfsim;

constexpr std::size_t kCount = 1024;  // power of two; the tables fit in L1/L2
constexpr std::size_t kMask = kCount - 1;

struct Inputs {
    std::vector<PdfsimVmf> vmf_a, vmf_b;
    std::vector<PdfsimSurfaceInfo> surf_a, surf_b;
    std::vector<PdfsimNeighborInfo> nb_a, nb_b;
    std::vector<PdfsimLobeState> lobe;
    std::vector<glm::vec3> dir;
    std::vector<float> weight;
    std::vector<PdfsimReservoir> res_dst, res_src;
    std::vector<float> target, scale, confidence, u;
    std::vector<float> scalar;
};

glm::vec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<float> g(0.0f, 1.0f);
    for (;;) {
        glm::vec3 v(g(rng), g(rng), g(rng));
        float l = glm::length(v);
        if (l > 1e-3f) return v / l;
    }
}

// A unit vector within about `angle` radians of v.
glm::vec3 perturb(std::mt19937& rng, glm::vec3 v, float angle) {
    return glm::normalize(v + angle * random_unit(rng));
}

// Random but plausible inputs: lobe sharpness log-uniform in [0.1, 2000]; half of the pairs are
// close (the neighbour sees nearly the same lighting), half unrelated; surfaces likewise.
const Inputs& inputs() {
    static const Inputs in = [] {
        Inputs d;
        std::mt19937 rng(2023u);
        std::uniform_real_distribution<float> uni(0.0f, 1.0f);
        auto log_uniform = [&](float lo, float hi) { return lo * std::pow(hi / lo, uni(rng)); };
        for (std::size_t i = 0; i < kCount; ++i) {
            bool close = uni(rng) < 0.5f;
            glm::vec3 axis = random_unit(rng);
            float ka = log_uniform(0.1f, 2000.0f);
            d.vmf_a.push_back(pdfsim_vmf_make(axis, ka));
            d.vmf_b.push_back(close ? pdfsim_vmf_make(perturb(rng, axis, 0.2f), ka * log_uniform(0.5f, 2.0f))
                                    : pdfsim_vmf_make(random_unit(rng), log_uniform(0.1f, 2000.0f)));

            PdfsimSurfaceInfo sa;
            sa.normal = random_unit(rng);
            sa.linear_depth = log_uniform(0.5f, 200.0f);
            sa.roughness = uni(rng);
            sa.albedo_luminance = uni(rng);
            PdfsimSurfaceInfo sb = sa;
            if (close) {
                sb.normal = perturb(rng, sa.normal, 0.3f);
                sb.linear_depth = sa.linear_depth * (0.85f + 0.3f * uni(rng));
            } else {
                sb.normal = random_unit(rng);
                sb.linear_depth = log_uniform(0.5f, 200.0f);
            }
            sb.roughness = uni(rng);
            d.surf_a.push_back(sa);
            d.surf_b.push_back(sb);

            auto state_of = [&](const PdfsimVmf& v) {
                PdfsimLobeState s;
                s.mean = v.axis * pdfsim_vmf_mean_cosine(v.sharpness);
                s.weight = log_uniform(1e-3f, 1e3f);
                s.count = std::floor(uni(rng) * 21.0f);
                return s;
            };
            PdfsimNeighborInfo na, nb;
            na.surface = sa;
            na.lobe = state_of(d.vmf_a.back());
            na.reservoir_m = std::floor(1.0f + uni(rng) * 20.0f);
            na.connection_length = log_uniform(0.05f, 50.0f);
            nb.surface = sb;
            nb.lobe = state_of(d.vmf_b.back());
            nb.reservoir_m = std::floor(1.0f + uni(rng) * 20.0f);
            nb.connection_length = log_uniform(0.05f, 50.0f);
            d.nb_a.push_back(na);
            d.nb_b.push_back(nb);
            d.lobe.push_back(na.lobe);

            // One in eight samples is occluded (weight 0), as in the estimator's real input.
            d.dir.push_back(perturb(rng, axis, 0.1f));
            d.weight.push_back(uni(rng) < 0.125f ? 0.0f : log_uniform(1e-3f, 1e2f));

            PdfsimReservoir r = pdfsim_reservoir_empty();
            r.light_id = uint32_t(i * 7u);
            r.light_uv = glm::vec2(uni(rng), uni(rng));
            r.target = log_uniform(1e-3f, 1e2f);
            r.weight_sum = log_uniform(1e-3f, 1e3f);
            r.W = log_uniform(1e-3f, 1e2f);
            r.M = std::floor(1.0f + uni(rng) * 400.0f);
            PdfsimReservoir s = r;
            s.light_id = uni(rng) < 0.05f ? PDFSIM_INVALID_LIGHT : uint32_t(i * 13u + 1u);
            s.light_uv = glm::vec2(uni(rng), uni(rng));
            s.target = log_uniform(1e-3f, 1e2f);
            s.weight_sum = 0.0f;
            s.W = log_uniform(1e-3f, 1e2f);
            s.M = std::floor(1.0f + uni(rng) * 400.0f);
            d.res_dst.push_back(r);
            d.res_src.push_back(s);
            d.target.push_back(log_uniform(1e-3f, 1e2f));
            d.scale.push_back(uni(rng));
            d.confidence.push_back(std::floor(1.0f + uni(rng) * 20.0f));
            d.u.push_back(uni(rng));
            d.scalar.push_back(uni(rng));
        }
        return d;
    }();
    return in;
}

void BM_baseline_load(benchmark::State& state) {
    const Inputs& d = inputs();
    std::size_t i = 0;
    for (auto _ : state) {
        float x = d.scalar[i];
        benchmark::DoNotOptimize(x);
        i = (i + 1) & kMask;
    }
}

void BM_vmf_similarity(benchmark::State& state) {
    const Inputs& d = inputs();
    std::size_t i = 0;
    for (auto _ : state) {
        float s = pdfsim_vmf_similarity(d.vmf_a[i], d.vmf_b[i]);
        benchmark::DoNotOptimize(s);
        i = (i + 1) & kMask;
    }
}

void BM_vmf_similarity_large_sharpness(benchmark::State& state) {
    const Inputs& d = inputs();
    std::size_t i = 0;
    for (auto _ : state) {
        float s = pdfsim_vmf_similarity_large_sharpness(d.vmf_a[i], d.vmf_b[i]);
        benchmark::DoNotOptimize(s);
        i = (i + 1) & kMask;
    }
}

// Default parameters: smoothing with alpha = 100 on both lobes, exact similarity.
void BM_lobe_similarity(benchmark::State& state) {
    const Inputs& d = inputs();
    const PdfsimParams p = pdfsim_params_default();
    std::size_t i = 0;
    for (auto _ : state) {
        float s = pdfsim_lobe_similarity(d.vmf_a[i], d.vmf_b[i], p);
        benchmark::DoNotOptimize(s);
        i = (i + 1) & kMask;
    }
}

void BM_accept_geometric(benchmark::State& state) {
    const Inputs& d = inputs();
    const PdfsimParams p = pdfsim_params_default();
    std::size_t i = 0;
    for (auto _ : state) {
        float a = pdfsim_accept_geometric(d.surf_a[i], d.surf_b[i], p.normal_threshold, p.depth_threshold);
        benchmark::DoNotOptimize(a);
        i = (i + 1) & kMask;
    }
}

// The dispatcher with the default heuristic (HYBRID): geometric test, two lobe fits from the
// states, smoothed exact similarity, S^beta and the count blend.
void BM_acceptance_hybrid(benchmark::State& state) {
    const Inputs& d = inputs();
    PdfsimParams p = pdfsim_params_default();
    p.heuristic = PDFSIM_HEURISTIC_HYBRID;
    std::size_t i = 0;
    for (auto _ : state) {
        float a = pdfsim_acceptance(d.nb_a[i], d.nb_b[i], p);
        benchmark::DoNotOptimize(a);
        i = (i + 1) & kMask;
    }
}

void BM_lobe_state_update(benchmark::State& state) {
    const Inputs& d = inputs();
    std::vector<PdfsimLobeState> s = d.lobe;  // evolves in place (steady state after one lap)
    std::size_t i = 0;
    for (auto _ : state) {
        pdfsim_lobe_state_update(s[i], d.dir[i], d.weight[i], 20.0f);
        benchmark::DoNotOptimize(s[i]);
        i = (i + 1) & kMask;
    }
}

void BM_lobe_state_pack_unpack(benchmark::State& state) {
    const Inputs& d = inputs();
    const float alpha = pdfsim_params_default().vmf_alpha;
    std::size_t i = 0;
    for (auto _ : state) {
        PdfsimLobeState s = pdfsim_lobe_state_unpack(pdfsim_lobe_state_pack(d.lobe[i], alpha), alpha);
        benchmark::DoNotOptimize(s);
        i = (i + 1) & kMask;
    }
}

// The two halves on their own (the estimator pass packs; the comparison reads
// pdfsim_comparison_lobe_unpack instead of unpacking).
void BM_lobe_state_pack(benchmark::State& state) {
    const Inputs& d = inputs();
    const float alpha = pdfsim_params_default().vmf_alpha;
    std::size_t i = 0;
    for (auto _ : state) {
        PdfsimPackedLobeState p = pdfsim_lobe_state_pack(d.lobe[i], alpha);
        benchmark::DoNotOptimize(p);
        i = (i + 1) & kMask;
    }
}

void BM_lobe_state_unpack(benchmark::State& state) {
    const Inputs& d = inputs();
    const float alpha = pdfsim_params_default().vmf_alpha;
    std::vector<PdfsimPackedLobeState> packed;
    for (const PdfsimLobeState& s : d.lobe) packed.push_back(pdfsim_lobe_state_pack(s, alpha));
    std::size_t i = 0;
    for (auto _ : state) {
        PdfsimLobeState s = pdfsim_lobe_state_unpack(packed[i], alpha);
        benchmark::DoNotOptimize(s);
        i = (i + 1) & kMask;
    }
}

// What the neighbour loop runs per neighbour: the comparison lobe from the 4-byte state and the
// fused S^beta against the pixel's own lobe.
void BM_comparison_unpack_acceptance(benchmark::State& state) {
    const Inputs& d = inputs();
    const PdfsimParams p = pdfsim_params_default();
    std::vector<PdfsimPackedLobeState> packed;
    std::vector<PdfsimVmf> own;
    for (std::size_t k = 0; k < d.lobe.size(); ++k) {
        packed.push_back(pdfsim_lobe_state_pack(d.nb_b[k].lobe, p.vmf_alpha));
        own.push_back(pdfsim_comparison_lobe(d.nb_a[k].lobe, p));
    }
    std::size_t i = 0;
    for (auto _ : state) {
        float a = pdfsim_comparison_acceptance(own[i], pdfsim_comparison_lobe_unpack(packed[i], p), p);
        benchmark::DoNotOptimize(a);
        i = (i + 1) & kMask;
    }
}

void BM_reservoir_combine(benchmark::State& state) {
    const Inputs& d = inputs();
    std::size_t i = 0;
    for (auto _ : state) {
        PdfsimReservoir r = d.res_dst[i];
        bool taken = pdfsim_reservoir_combine(r, d.res_src[i], d.target[i], d.scale[i], d.confidence[i], d.u[i]);
        benchmark::DoNotOptimize(taken);
        benchmark::DoNotOptimize(r);
        i = (i + 1) & kMask;
    }
}

void BM_reservoir_pack_unpack(benchmark::State& state) {
    const Inputs& d = inputs();
    std::size_t i = 0;
    for (auto _ : state) {
        PdfsimReservoir r = pdfsim_reservoir_unpack(pdfsim_reservoir_pack(d.res_dst[i]));
        benchmark::DoNotOptimize(r);
        i = (i + 1) & kMask;
    }
}

}  // namespace

BENCHMARK(BM_baseline_load);
BENCHMARK(BM_vmf_similarity);
BENCHMARK(BM_vmf_similarity_large_sharpness);
BENCHMARK(BM_lobe_similarity);
BENCHMARK(BM_accept_geometric);
BENCHMARK(BM_acceptance_hybrid);
BENCHMARK(BM_lobe_state_update);
BENCHMARK(BM_lobe_state_pack_unpack);
BENCHMARK(BM_lobe_state_pack);
BENCHMARK(BM_lobe_state_unpack);
BENCHMARK(BM_comparison_unpack_acceptance);
BENCHMARK(BM_reservoir_combine);
BENCHMARK(BM_reservoir_pack_unpack);

BENCHMARK_MAIN();
