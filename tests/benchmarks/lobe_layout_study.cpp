// pdfsim_lobe_layout_study - bytes per pixel of the lobe state against the error they cost.
//
// For each stored layout of the mean-direction state (0 = the float state itself, the talk's
// 16-byte class; 8 = PdfsimPackedLobeState8; 4 = PdfsimPackedLobeState, the default) it measures
//  (a) what the comparison sees: |S^beta(unpacked) - S^beta(float)| at the default parameters
//      (alpha 100, beta 30) over random pairs of states, half of them nearly identical lobes
//      (axes up to 0.3 rad apart, sharpness within a factor 2), where S^beta is steepest;
//  (b) what the image sees: the CPU scene of integration_samples/cpu_frame (64 x 64, 32 frames,
//      metrics over the second half, 1/M), mean absolute error of the whole image and of the
//      contact-shadow pixels at 1 and 2 shadow rays per pixel, for each seed, so that the change
//      can be set against the seed-to-seed spread.
// Writes one CSV (scripts/lobe_layout_chart.py draws docs/lobe_layout.png from it) and prints a
// summary. docs/math.md ("Lobe state packing") quotes the numbers.
//
//   pdfsim_lobe_layout_study [--seeds N] [--pairs N] [--csv FILE]     defaults 8, 1000000, lobe_layout.csv
#include "cpu_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace pdfsim_cpu_scene;

[[noreturn]] void usage(const char* msg)
{
    std::fprintf(stderr, "pdfsim_lobe_layout_study: %s\nusage: pdfsim_lobe_layout_study [--seeds N] [--pairs N] [--csv FILE]\n",
                 msg);
    std::exit(2);
}

long parse_long(const char* s, long lo, long hi, const char* what)
{
    char* end = nullptr;
    long v = std::strtol(s, &end, 10);
    if (!end || *end != 0 || v < lo || v > hi) usage(what);
    return v;
}

// A state of the layout `bytes` after a round trip (what the buffer keeps).
PdfsimLobeState stored(const PdfsimLobeState& s, int bytes, float alpha)
{
    RunConfig cfg;
    cfg.params.vmf_alpha = alpha;
    cfg.lobe_bytes = bytes;
    return store_lobe(s, cfg);
}

// Banerjee's r for sharpness k, by bisection in double (independent of the SDK's inverse).
double banerjee_r(double k)
{
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 64; ++i)
    {
        double mid = 0.5 * (lo + hi);
        double km = mid * (3.0 - mid * mid) / (1.0 - mid * mid);
        (km < k ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

struct PairStats
{
    double max = 0.0, p999 = 0.0, p99 = 0.0, mean = 0.0;
};

PairStats pair_errors(int bytes, int pairs)
{
    std::mt19937_64 rng(0x5eed1234u);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    auto log_uniform = [&](double a, double b) { return a * std::pow(b / a, uni(rng)); };
    auto sphere = [&]() {
        double z = 2.0 * uni(rng) - 1.0, phi = 6.283185307179586 * uni(rng), r = std::sqrt(std::max(0.0, 1.0 - z * z));
        return glm::dvec3(r * std::cos(phi), r * std::sin(phi), z);
    };
    const PdfsimParams p = pdfsim_params_default();
    std::vector<float> err;
    err.reserve(std::size_t(pairs));
    for (int i = 0; i < pairs; ++i)
    {
        glm::dvec3 a1 = sphere(), a2;
        double k1 = log_uniform(1e-2, 1e4), k2;
        if (i % 2 == 0)
        {
            double th = log_uniform(1e-6, 0.3);
            glm::dvec3 h = std::fabs(a1.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
            glm::dvec3 t = glm::normalize(h - a1 * glm::dot(h, a1)), b = glm::cross(a1, t);
            double phi = 6.283185307179586 * uni(rng);
            a2 = glm::normalize(a1 * std::cos(th) + (t * std::cos(phi) + b * std::sin(phi)) * std::sin(th));
            k2 = std::min(1e4, std::max(1e-2, k1 * log_uniform(0.5, 2.0)));
        }
        else
        {
            a2 = sphere();
            k2 = log_uniform(1e-2, 1e4);
        }
        PdfsimLobeState s1, s2;
        s1.mean = glm::vec3(a1 * banerjee_r(k1));
        s2.mean = glm::vec3(a2 * banerjee_r(k2));
        s1.weight = s2.weight = 20.0f;
        s1.count = s2.count = 21.0f;
        float ref = pdfsim_accept_similarity(pdfsim_lobe_state_to_vmf(s1), pdfsim_lobe_state_to_vmf(s2), p);
        float got = pdfsim_accept_similarity(pdfsim_lobe_state_to_vmf(stored(s1, bytes, p.vmf_alpha)),
                                             pdfsim_lobe_state_to_vmf(stored(s2, bytes, p.vmf_alpha)), p);
        err.push_back(std::fabs(got - ref));
    }
    std::sort(err.begin(), err.end());
    PairStats st;
    double sum = 0.0;
    for (float e : err) sum += e;
    st.mean = sum / double(pairs);
    st.max = err.back();
    st.p999 = err[std::size_t(0.999 * (pairs - 1))];
    st.p99 = err[std::size_t(0.99 * (pairs - 1))];
    return st;
}

const char* heuristic_label(pdfsim_uint h)
{
    return h == PDFSIM_HEURISTIC_GEOMETRIC ? "geometric" : (h == PDFSIM_HEURISTIC_SIMILARITY ? "similarity" : "hybrid");
}

}  // namespace

int main(int argc, char** argv)
{
    int seeds = 8, pairs = 1000000;
    std::string csv = "lobe_layout.csv";
    for (int i = 1; i < argc; ++i)
    {
        std::string a = argv[i];
        if (a == "--help" || a == "-h")
        {
            std::printf("usage: pdfsim_lobe_layout_study [--seeds N] [--pairs N] [--csv FILE]  (defaults 8, 1000000, lobe_layout.csv)\n");
            return 0;
        }
        if (i + 1 >= argc) usage(("missing value for " + a).c_str());
        if (a == "--seeds") seeds = int(parse_long(argv[++i], 1, 64, "--seeds must be in 1..64"));
        else if (a == "--pairs") pairs = int(parse_long(argv[++i], 1000, 100000000, "--pairs must be in 1000..1e8"));
        else if (a == "--csv") csv = argv[++i];
        else usage(("unknown argument " + a).c_str());
    }
    std::FILE* out = std::fopen(csv.c_str(), "w");
    if (!out)
    {
        std::fprintf(stderr, "pdfsim_lobe_layout_study: cannot write '%s'\n", csv.c_str());
        return 1;
    }
    const int layouts[3] = {0, 8, 4};
    std::fprintf(out, "kind,bytes,heuristic,seed,mae_all_1rpp,mae_contact_1rpp,mae_all_2rpp,mae_contact_2rpp,"
                      "pair_max,pair_p999,pair_p99,pair_mean\n");
    std::printf("S^beta change over %d pairs (alpha 100, beta 30), against the float state:\n", pairs);
    for (int bytes : layouts)
    {
        PairStats st = bytes == 0 ? PairStats() : pair_errors(bytes, pairs);
        std::printf("  %2d bytes (%s): max %.4f  99.9 %% %.4f  99 %% %.4f  mean %.5f\n", bytes == 0 ? 20 : bytes,
                    bytes == 0 ? "float" : "packed", st.max, st.p999, st.p99, st.mean);
        std::fprintf(out, "pairs,%d,,,,,,,%.6g,%.6g,%.6g,%.6g\n", bytes, st.max, st.p999, st.p99, st.mean);
        std::fflush(out);
    }

    const int size = 64;
    const Scene scene = make_scene(size, size);
    const GBuffer gbuffer = build_gbuffer(scene);
    const Reference ref = compute_reference(scene, gbuffer, 48);
    const PdfsimParams base = scene_default_params(size);
    const pdfsim_uint heuristics[3] = {PDFSIM_HEURISTIC_GEOMETRIC, PDFSIM_HEURISTIC_SIMILARITY, PDFSIM_HEURISTIC_HYBRID};
    std::printf("\nCPU scene %dx%d, 32 frames, %d seeds: mean absolute error, mean [seed-to-seed std]\n", size, size, seeds);
    std::printf("%-10s %5s | %-19s %-19s | %-19s %-19s\n", "heuristic", "bytes", "all 1rpp", "contact 1rpp", "all 2rpp",
                "contact 2rpp");
    int bad = 0;
    for (pdfsim_uint h : heuristics)
        for (int bytes : layouts)
        {
            double m[4] = {0, 0, 0, 0}, q[4] = {0, 0, 0, 0};
            for (int s = 0; s < seeds; ++s)
            {
                RunConfig cfg;
                cfg.params = base;
                cfg.params.heuristic = h;
                cfg.frames = 32;
                cfg.stats_from_frame = 16;
                cfg.seed = std::uint32_t(s);
                cfg.lobe_bytes = bytes;
                RunResult r = run_frames(scene, gbuffer, &ref, cfg);
                bad += r.nonfinite != 0;
                const double v[4] = {r.rpp1.all.mae, r.rpp1.contact.mae, r.rpp2.all.mae, r.rpp2.contact.mae};
                for (int k = 0; k < 4; ++k)
                {
                    m[k] += v[k];
                    q[k] += v[k] * v[k];
                }
                std::fprintf(out, "scene,%d,%s,%d,%.7g,%.7g,%.7g,%.7g,,,,\n", bytes, heuristic_label(h), s, v[0], v[1], v[2], v[3]);
            }
            std::printf("%-10s %5d |", heuristic_label(h), bytes);
            for (int k = 0; k < 4; ++k)
            {
                double mean = m[k] / seeds;
                double sd = seeds > 1 ? std::sqrt(std::max(0.0, (q[k] - seeds * mean * mean) / (seeds - 1))) : 0.0;
                std::printf(" %.5f [%.5f] ", mean, sd);
            }
            std::printf("\n");
            std::fflush(stdout);
            std::fflush(out);
        }
    std::fclose(out);
    std::printf("\n(bytes 0 = the float state, no packing.) CSV: %s\n", csv.c_str());
    if (bad)
    {
        std::fprintf(stderr, "pdfsim_lobe_layout_study: %d runs produced non-finite values\n", bad);
        return 1;
    }
    return 0;
}
