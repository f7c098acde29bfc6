// pdfsim_cpu_frame - renders the synthetic scene of cpu_scene.hpp with several rejection
// heuristics, prints their errors against the brute-force reference (all pixels and the
// contact-shadow pixels, at 1 and 2 shadow rays per pixel) and writes the images.
//
//   pdfsim_cpu_frame [--frames N] [--size N] [--out DIR] [--heuristic NAME[,NAME...]] ...
//   pdfsim_cpu_frame --help
#include "cpu_scene.hpp"

#include <pdfsim/host.hpp>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace pdfsim_cpu_scene;

struct Options
{
    // 32 frames: with the talk's N0 = 20 (--hybrid-scale 20) the hybrid's blend reaches the
    // similarity only at frame 21, so a shorter default would show the geometric test under
    // another name (the SDK default N0 = 4 gets there at frame 5).
    std::uint32_t frames = 32;
    int size = 64;
    std::string out = "pdfsim_cpu_frame_out";
    std::vector<pdfsim::pdfsim_uint> heuristics = {pdfsim::PDFSIM_HEURISTIC_GEOMETRIC, pdfsim::PDFSIM_HEURISTIC_SIMILARITY,
                                                   pdfsim::PDFSIM_HEURISTIC_HYBRID};
    pdfsim::pdfsim_uint normalization = pdfsim::PDFSIM_NORMALIZATION_INV_M;
    std::uint32_t seeds = 2;
    int quadrature = 48;
    // Overrides of the SDK defaults (negative: keep the default).
    double beta = -1.0, alpha = -1.0, hybrid_scale = -1.0, radius = -1.0, history_cap = -1.0,
           history_rise = -1.0;
    int estimator = -1;        // PDFSIM_ESTIMATOR_SAMPLE_*
    int visibility_reuse = -1;  // PDFSIM_VISIBILITY_REUSE_*; -1: the SDK default (DARK_HISTORY)
    pdfsim::pdfsim_uint bias_correction = pdfsim::PDFSIM_BIAS_CORRECTION_OFF;
    bool sweep = false;
    bool bias_table = false;
    bool previous_lobes = false;  // RunConfig::spatial_uses_previous_lobes
    bool heuristics_given = false;
};

void print_usage(std::FILE* f)
{
    std::fprintf(f,
                 "usage: pdfsim_cpu_frame [options]\n"
                 "Renders a synthetic contact-shadow scene with ReSTIR DI (pdfsim stages, CPU) and compares\n"
                 "rejection heuristics against a brute-force reference, at 1 and 2 shadow rays per pixel.\n"
                 "\n"
                 "  --frames N          frames per run, 1..1024 (default 32; metrics over the second half)\n"
                 "  --size N            image width and height in pixels, 8..1024 (default 64)\n"
                 "  --out DIR           output folder for PFM/PPM images (default ./pdfsim_cpu_frame_out)\n"
                 "  --heuristic LIST    comma-separated: none, geometric, material, lin, similarity, hybrid,\n"
                 "                      or 'all' (default geometric,similarity,hybrid)\n"
                 "  --normalization M   inv_m, pairwise or pairwise_soft (default inv_m, the talk's setting)\n"
                 "  --seeds N           independent runs averaged in the table, 1..64 (default 2)\n"
                 "  --quadrature N      reference points per light side, 4..512 (default 48)\n"
                 "  --beta X            similarity exponent (SDK default 30)\n"
                 "  --alpha X           vMF smoothing sharpness (SDK default 100; 0 = off)\n"
                 "  --hybrid-scale X    hybrid count scale N0 (SDK default 4)\n"
                 "  --history-cap X     temporal M cap in units of the current M, 0..1e4 (SDK default 4; RTXDI's 20)\n"
                 "  --history-rise-ratio X  history rise ratio r: 0 (off, the talk's merge) or 1..1e4 (SDK default 2;\n"
                 "                      r >= the history cap changes nothing; only with visibility reuse, inv_m\n"
                 "                      and no bias correction)\n"
                 "  --radius X          spatial radius in pixels (default size / 8)\n"
                 "  --estimator S       shared or independent (SDK default shared)\n"
                 "  --no-visibility-reuse  do not shadow-test the initial sample\n"
                 "  --dark-history-test D  off, lobes or all: with visibility reuse, shadow-test the history's sample\n"
                 "                      where the lobe has seen no light and this frame's sample was occluded, under\n"
                 "                      the lobe heuristics or every heuristic (SDK default lobes)\n"
                 "  --bias-correction C off or ray_traced (default off): ray_traced puts the conservative\n"
                 "                      visibility into the MIS weights (unbiased pairwise MIS with visibility reuse)\n"
                 "  --previous-lobes    the spatial pass compares last frame's lobes (with --estimator independent\n"
                 "                      the acceptance weights then do not depend on the merged samples)\n"
                 "  --bias-table        instead of the heuristic table: normalization x bias correction x\n"
                 "                      visibility reuse x heuristic (default all) -> bias of the image and of the\n"
                 "                      contact shadow at 2 and 1 rays per pixel (+- standard error over the\n"
                 "                      seeds) and rays per pixel (the table of docs/math.md s.9)\n"
                 "  --sweep             instead of the heuristic table: contact-shadow errors of parameter\n"
                 "                      variants (beta, alpha, estimator sample, hybrid count) and the\n"
                 "                      per-frame contact-shadow brightness of geometric/similarity/hybrid\n"
                 "  --help              this text\n"
                 "Exit status: 0 on success, 2 on a bad argument, 1 on an I/O error or a non-finite output.\n");
}

[[noreturn]] void bad_argument(const std::string& msg)
{
    std::fprintf(stderr, "pdfsim_cpu_frame: %s\n(run with --help for the options)\n", msg.c_str());
    std::exit(2);
}

long parse_int(const std::string& opt, const std::string& v, long lo, long hi)
{
    char* end = nullptr;
    errno = 0;
    long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || errno != 0 || !end || *end != '\0')
        bad_argument(opt + " expects an integer, got '" + v + "'");
    if (x < lo || x > hi)
        bad_argument(opt + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v);
    return x;
}

double parse_double(const std::string& opt, const std::string& v, double lo, double hi)
{
    char* end = nullptr;
    errno = 0;
    double x = std::strtod(v.c_str(), &end);
    if (v.empty() || errno != 0 || !end || *end != '\0' || !std::isfinite(x))
        bad_argument(opt + " expects a number, got '" + v + "'");
    if (x < lo || x > hi) bad_argument(opt + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v);
    return x;
}

Options parse(int argc, char** argv)
{
    Options o;
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) bad_argument(a + " needs a value");
            return std::string(argv[++i]);
        };
        if (a == "--help" || a == "-h")
        {
            print_usage(stdout);
            std::exit(0);
        }
        else if (a == "--frames") o.frames = std::uint32_t(parse_int(a, value(), 1, 1024));
        else if (a == "--size") o.size = int(parse_int(a, value(), 8, 1024));
        else if (a == "--out")
        {
            o.out = value();
            if (o.out.empty()) bad_argument("--out expects a folder name");
        }
        else if (a == "--heuristic")
        {
            std::string v = value();
            o.heuristics.clear();
            o.heuristics_given = true;
            if (v == "all")
            {
                for (pdfsim::pdfsim_uint h = 0; h <= pdfsim::PDFSIM_HEURISTIC_HYBRID; ++h) o.heuristics.push_back(h);
                continue;
            }
            std::stringstream ss(v);
            std::string item;
            while (std::getline(ss, item, ','))
            {
                pdfsim::pdfsim_uint h;
                if (!parse_heuristic(item, h))
                    bad_argument("unknown heuristic '" + item + "' (none, geometric, material, lin, similarity, hybrid, all)");
                o.heuristics.push_back(h);
            }
            if (o.heuristics.empty()) bad_argument("--heuristic expects at least one name");
        }
        else if (a == "--normalization")
        {
            std::string v = value();
            if (!parse_normalization(v, o.normalization))
                bad_argument("unknown normalization '" + v + "' (inv_m, pairwise, pairwise_soft)");
        }
        else if (a == "--seeds") o.seeds = std::uint32_t(parse_int(a, value(), 1, 64));
        else if (a == "--quadrature") o.quadrature = int(parse_int(a, value(), 4, 512));
        else if (a == "--beta") o.beta = parse_double(a, value(), 0.0, 1e4);
        else if (a == "--alpha") o.alpha = parse_double(a, value(), 0.0, 1e6);
        else if (a == "--hybrid-scale") o.hybrid_scale = parse_double(a, value(), 0.0, 1e4);
        else if (a == "--history-cap") o.history_cap = parse_double(a, value(), 0.0, 1e4);
        else if (a == "--history-rise-ratio") o.history_rise = parse_double(a, value(), 0.0, 1e4);
        else if (a == "--radius") o.radius = parse_double(a, value(), 1.0, 4096.0);
        else if (a == "--estimator")
        {
            std::string v = value();
            if (v == "shared") o.estimator = int(pdfsim::PDFSIM_ESTIMATOR_SAMPLE_SHARED);
            else if (v == "independent") o.estimator = int(pdfsim::PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT);
            else bad_argument("--estimator expects shared or independent, got '" + v + "'");
        }
        else if (a == "--no-visibility-reuse") o.visibility_reuse = int(pdfsim::PDFSIM_VISIBILITY_REUSE_OFF);
        else if (a == "--dark-history-test")
        {
            std::string v = value();
            int mode = -1;
            if (v == "off") mode = int(pdfsim::PDFSIM_VISIBILITY_REUSE_ON);
            else if (v == "lobes") mode = int(pdfsim::PDFSIM_VISIBILITY_REUSE_DARK_HISTORY);
            else if (v == "all") mode = int(pdfsim::PDFSIM_VISIBILITY_REUSE_DARK_HISTORY_ALL);
            else bad_argument("--dark-history-test expects off, lobes or all, got '" + v + "'");
            if (o.visibility_reuse != int(pdfsim::PDFSIM_VISIBILITY_REUSE_OFF)) o.visibility_reuse = mode;
        }
        else if (a == "--sweep") o.sweep = true;
        else if (a == "--bias-table") o.bias_table = true;
        else if (a == "--previous-lobes") o.previous_lobes = true;
        else if (a == "--bias-correction")
        {
            std::string v = value();
            if (v == "off") o.bias_correction = pdfsim::PDFSIM_BIAS_CORRECTION_OFF;
            else if (v == "ray_traced") o.bias_correction = pdfsim::PDFSIM_BIAS_CORRECTION_RAY_TRACED;
            else bad_argument("--bias-correction expects off or ray_traced, got '" + v + "'");
        }
        else bad_argument("unknown argument '" + a + "'");
    }
    return o;
}

bool write_both(const std::string& dir, const std::string& name, const std::vector<glm::vec3>& img, int size, float exposure,
                std::size_t& cleaned_total)
{
    std::size_t c1 = 0, c2 = 0;
    bool ok = write_pfm(dir + "/" + name + ".pfm", img, size, size, &c1) &&
              write_ppm(dir + "/" + name + ".ppm", img, size, size, exposure, &c2);
    cleaned_total += c1;
    if (!ok) std::fprintf(stderr, "pdfsim_cpu_frame: cannot write %s/%s.{pfm,ppm}\n", dir.c_str(), name.c_str());
    return ok;
}

// --sweep: the parameters the brief asks to investigate, each against the same base.
int run_sweep(const Options& opt, const Scene& scene, const GBuffer& gbuffer, const Reference& ref,
              const pdfsim::PdfsimParams& base)
{
    using pdfsim::PdfsimParams;
    struct Variant
    {
        const char* name;
        pdfsim::pdfsim_uint heuristic;
        void (*apply)(PdfsimParams&);
    };
    const Variant variants[] = {
        {"geometric", pdfsim::PDFSIM_HEURISTIC_GEOMETRIC, [](PdfsimParams&) {}},
        {"similarity (base)", pdfsim::PDFSIM_HEURISTIC_SIMILARITY, [](PdfsimParams&) {}},
        {"similarity beta 3", pdfsim::PDFSIM_HEURISTIC_SIMILARITY, [](PdfsimParams& p) { p.vmf_beta = 3.0f; }},
        {"similarity beta 10", pdfsim::PDFSIM_HEURISTIC_SIMILARITY, [](PdfsimParams& p) { p.vmf_beta = 10.0f; }},
        {"similarity beta 100", pdfsim::PDFSIM_HEURISTIC_SIMILARITY, [](PdfsimParams& p) { p.vmf_beta = 100.0f; }},
        {"similarity alpha 30", pdfsim::PDFSIM_HEURISTIC_SIMILARITY, [](PdfsimParams& p) { p.vmf_alpha = 30.0f; }},
        {"similarity alpha 300", pdfsim::PDFSIM_HEURISTIC_SIMILARITY, [](PdfsimParams& p) { p.vmf_alpha = 300.0f; }},
        {"similarity alpha off", pdfsim::PDFSIM_HEURISTIC_SIMILARITY, [](PdfsimParams& p) { p.vmf_alpha = 0.0f; }},
        {"similarity estimator independent", pdfsim::PDFSIM_HEURISTIC_SIMILARITY,
         [](PdfsimParams& p) { p.estimator_sample = pdfsim::PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT; }},
        {"similarity hard threshold", pdfsim::PDFSIM_HEURISTIC_SIMILARITY,
         [](PdfsimParams& p) { p.acceptance = pdfsim::PDFSIM_ACCEPTANCE_HARD; }},
        {"hybrid (base)", pdfsim::PDFSIM_HEURISTIC_HYBRID, [](PdfsimParams&) {}},
        {"hybrid N0 4", pdfsim::PDFSIM_HEURISTIC_HYBRID, [](PdfsimParams& p) { p.hybrid_count_scale = 4.0f; }},
        {"hybrid N0 8", pdfsim::PDFSIM_HEURISTIC_HYBRID, [](PdfsimParams& p) { p.hybrid_count_scale = 8.0f; }},
        {"hybrid count = reservoir M", pdfsim::PDFSIM_HEURISTIC_HYBRID,
         [](PdfsimParams& p) { p.hybrid_count = pdfsim::PDFSIM_HYBRID_COUNT_RESERVOIR; }},
        {"hybrid estimator independent", pdfsim::PDFSIM_HEURISTIC_HYBRID,
         [](PdfsimParams& p) { p.estimator_sample = pdfsim::PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT; }},
    };
    std::printf("\nsweep: %u frames, metrics over frames %u..%u, %u seeds; contact-shadow pixels unless marked 'all'\n",
                opt.frames, opt.frames / 2, opt.frames - 1, opt.seeds);
    std::printf("%-28s | %8s %8s | %9s %7s %8s | %9s %7s %8s | %5s\n", "variant", "MAE all1", "MAE all2", "MAE 1rpp", "SMAPE",
                "bias", "MAE 2rpp", "SMAPE", "bias", "rays");
    std::uint64_t nonfinite = 0;
    for (const Variant& v : variants)
    {
        RunConfig cfg;
        cfg.params = base;
        cfg.params.heuristic = v.heuristic;
        v.apply(cfg.params);
        cfg.frames = opt.frames;
        cfg.stats_from_frame = opt.frames / 2;
        ErrorMetrics a[2], c[2];
        double rays = 0.0;
        for (std::uint32_t s = 0; s < opt.seeds; ++s)
        {
            cfg.seed = s;
            RunResult r = run_frames(scene, gbuffer, &ref, cfg);
            const double wgt = 1.0 / double(opt.seeds);
            accumulate(a[0], r.rpp1.all, wgt);
            accumulate(a[1], r.rpp2.all, wgt);
            accumulate(c[0], r.rpp1.contact, wgt);
            accumulate(c[1], r.rpp2.contact, wgt);
            rays += r.stage_rays_per_pixel * wgt;
            nonfinite += r.nonfinite;
        }
        std::printf("%-28s | %8.5f %8.5f | %9.5f %7.4f %+8.3f | %9.5f %7.4f %+8.3f | %5.2f\n", v.name, a[0].mae, a[1].mae,
                    c[0].mae, c[0].smape, c[0].bias, c[1].mae, c[1].smape, c[1].bias, rays);
        std::fflush(stdout);
    }
    // Per-frame mean brightness of the contact shadow relative to the reference (1 rpp, seed 0).
    const std::uint32_t curve_frames = std::max<std::uint32_t>(opt.frames, 64u);
    const Variant* curve[] = {&variants[0], &variants[1], &variants[10], &variants[12], &variants[13]};
    std::vector<std::vector<double>> lum;
    for (const Variant* v : curve)
    {
        RunConfig cfg;
        cfg.params = base;
        cfg.params.heuristic = v->heuristic;
        v->apply(cfg.params);
        cfg.frames = curve_frames;
        cfg.shade_2rpp = false;
        RunResult r = run_frames(scene, gbuffer, &ref, cfg);
        nonfinite += r.nonfinite;
        lum.push_back(r.rpp1.frame_lum_contact);
    }
    double ref_lum = 0.0;
    for (std::size_t i = 0; i < ref.radiance.size(); ++i)
        if (ref.contact_mask[i]) ref_lum += luminance_d(ref.radiance[i]);
    ref_lum /= double(std::max<std::size_t>(ref.contact_count, 1));
    std::printf("\ncontact-shadow mean luminance / reference, 1 rpp, per frame (seed 0):\n%5s", "frame");
    for (const Variant* v : curve) std::printf(" %27s", v->name);
    std::printf("\n");
    for (std::uint32_t f = 0; f < curve_frames; f += (f < 8 ? 1 : 4))
    {
        std::printf("%5u", f);
        for (const std::vector<double>& l : lum) std::printf(" %27.3f", ref_lum > 0.0 ? l[f] / ref_lum : 0.0);
        std::printf("\n");
    }
    if (nonfinite > 0) std::fprintf(stderr, "pdfsim_cpu_frame: %llu non-finite stage outputs\n", (unsigned long long)nonfinite);
    return nonfinite == 0 ? 0 : 1;
}

// --bias-table: the bias of every normalization x bias correction x visibility reuse x heuristic.
// Bias = (sum e - sum r) / sum r of the luminance, per frame, averaged over the stats frames of a
// seed; the table shows the mean over the seeds and its standard error (spread of the per-seed
// values / sqrt(seeds)). Without visibility reuse the correction traces nothing and changes
// nothing (pdfsim_bias_correction_active), so that row is shown once.
int run_bias_table(const Options& opt, const Scene& scene, const GBuffer& gbuffer, const Reference& ref,
                   const pdfsim::PdfsimParams& base)
{
    std::vector<pdfsim::pdfsim_uint> heuristics = opt.heuristics;
    const pdfsim::pdfsim_uint base_reuse =
        base.visibility_reuse != pdfsim::PDFSIM_VISIBILITY_REUSE_OFF ? base.visibility_reuse : pdfsim::pdfsim_params_default().visibility_reuse;
    if (!opt.heuristics_given)
    {
        heuristics.clear();
        for (pdfsim::pdfsim_uint h = 0; h <= pdfsim::PDFSIM_HEURISTIC_HYBRID; ++h) heuristics.push_back(h);
    }
    std::printf("\nbias table: %u frames, metrics over frames %u..%u, %u seeds (+- = standard error over seeds)\n", opt.frames,
                opt.frames / 2, opt.frames - 1, opt.seeds);
    std::printf("| normalization | bias correction | visibility reuse | heuristic | image 2 rpp | contact 2 rpp | image 1 rpp | "
                "contact 1 rpp | rays/px (stages) | of which correction |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    std::uint64_t nonfinite = 0, miscounted = 0;
    auto mean_se = [](const std::vector<double>& x, double& m, double& se) {
        m = 0.0;
        se = 0.0;
        for (double v : x) m += v;
        m /= double(x.size());
        if (x.size() < 2) return;
        double ss = 0.0;
        for (double v : x) ss += (v - m) * (v - m);
        se = std::sqrt(ss / double(x.size() - 1) / double(x.size()));
    };
    for (pdfsim::pdfsim_uint norm = 0; norm <= pdfsim::PDFSIM_NORMALIZATION_PAIRWISE_SOFT; ++norm)
        for (int vis = 1; vis >= 0; --vis)
            for (pdfsim::pdfsim_uint corr = 0; corr <= pdfsim::PDFSIM_BIAS_CORRECTION_RAY_TRACED; ++corr)
            {
                if (vis == 0 && corr != 0) continue;
                for (pdfsim::pdfsim_uint h : heuristics)
                {
                    RunConfig cfg;
                    cfg.params = base;
                    cfg.params.heuristic = h;
                    cfg.params.normalization = norm;
                    // On: the run's mode (the SDK default unless --dark-history-test names another).
                    cfg.params.visibility_reuse = vis != 0 ? base_reuse : pdfsim::PDFSIM_VISIBILITY_REUSE_OFF;
                    cfg.params.bias_correction = corr;
                    cfg.frames = opt.frames;
                    cfg.stats_from_frame = opt.frames / 2;
                    cfg.spatial_uses_previous_lobes = opt.previous_lobes;
                    std::vector<double> b[4];
                    double rays = 0.0, corr_rays = 0.0;
                    for (std::uint32_t s = 0; s < opt.seeds; ++s)
                    {
                        cfg.seed = s;
                        RunResult r = run_frames(scene, gbuffer, &ref, cfg);
                        b[0].push_back(r.rpp2.all.bias);
                        b[1].push_back(r.rpp2.contact.bias);
                        b[2].push_back(r.rpp1.all.bias);
                        b[3].push_back(r.rpp1.contact.bias);
                        rays += (r.stage_rays_per_pixel + r.correction_rays_per_pixel) / double(opt.seeds);
                        corr_rays += r.correction_rays_per_pixel / double(opt.seeds);
                        nonfinite += r.nonfinite;
                        const double reported = double(r.correction_rays_reported);
                        const double counted = r.correction_rays_per_pixel * double(opt.frames) * double(ref.all_count);
                        if (std::abs(reported - counted) > 0.5) ++miscounted;
                    }
                    std::printf("| %s | %s | %s | %s |", normalization_name(norm),
                                corr == pdfsim::PDFSIM_BIAS_CORRECTION_RAY_TRACED ? "ray_traced" : (vis ? "off" : "either (inactive)"),
                                vis ? "on" : "off", heuristic_name(h));
                    for (int k = 0; k < 4; ++k)
                    {
                        double m, se;
                        mean_se(b[k], m, se);
                        std::printf(" %+.1f %% +- %.1f |", 100.0 * m, 100.0 * se);
                    }
                    std::printf(" %.2f | %.2f |\n", rays, corr_rays);
                    std::fflush(stdout);
                }
            }
    std::printf("\n'rays/px (stages)' = shadow rays the stages traced per pixel and frame (visibility reuse, estimator,\n"
                "bias correction), without the final shading ray of the 2 rpp image.\n");
    if (miscounted > 0)
        std::fprintf(stderr, "pdfsim_cpu_frame: %llu runs where the stages' shadow_rays differ from the bridge's count\n",
                     (unsigned long long)miscounted);
    if (nonfinite > 0) std::fprintf(stderr, "pdfsim_cpu_frame: %llu non-finite stage outputs\n", (unsigned long long)nonfinite);
    return (nonfinite == 0 && miscounted == 0) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv)
{
    const Options opt = parse(argc, argv);
    const auto t_start = std::chrono::steady_clock::now();

    const Scene scene = make_scene(opt.size, opt.size);
    const GBuffer gbuffer = build_gbuffer(scene);
    const Reference ref = compute_reference(scene, gbuffer, opt.quadrature);
    const double t_ref = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

    pdfsim::PdfsimParams base = scene_default_params(opt.size);
    base.normalization = opt.normalization;
    if (opt.visibility_reuse >= 0) base.visibility_reuse = pdfsim::pdfsim_uint(opt.visibility_reuse);
    base.bias_correction = opt.bias_correction;
    if (opt.beta >= 0.0) base.vmf_beta = float(opt.beta);
    if (opt.alpha >= 0.0) base.vmf_alpha = float(opt.alpha);
    if (opt.hybrid_scale >= 0.0) base.hybrid_count_scale = float(opt.hybrid_scale);
    if (opt.history_cap >= 0.0) base.history_cap = float(opt.history_cap);
    if (opt.history_rise >= 0.0) base.history_rise_ratio = float(opt.history_rise);
    if (opt.radius >= 0.0) base.spatial_radius = float(opt.radius);
    if (opt.estimator >= 0) base.estimator_sample = pdfsim::pdfsim_uint(opt.estimator);
    base.viewport_width = base.viewport_height = pdfsim::pdfsim_uint(opt.size);  // run_frames sets it per frame too
    const std::string invalid = pdfsim::validate_params(base);
    if (!invalid.empty()) bad_argument("invalid parameters: " + invalid);

    std::error_code ec;
    std::filesystem::create_directories(opt.out, ec);
    if (ec)
    {
        std::fprintf(stderr, "pdfsim_cpu_frame: cannot create '%s': %s\n", opt.out.c_str(), ec.message().c_str());
        return 1;
    }

    std::printf("pdfsim_cpu_frame: %dx%d pixels, %u frames x %u seeds, normalization %s, visibility reuse %s, bias correction %s\n",
                opt.size, opt.size, opt.frames, opt.seeds, normalization_name(base.normalization),
                base.visibility_reuse == pdfsim::PDFSIM_VISIBILITY_REUSE_OFF ? "off"
                : base.visibility_reuse == pdfsim::PDFSIM_VISIBILITY_REUSE_ON ? "on (no dark-history test)"
                : base.visibility_reuse == pdfsim::PDFSIM_VISIBILITY_REUSE_DARK_HISTORY ? "on (dark-history test, lobe heuristics)"
                                                                                        : "on (dark-history test, every heuristic)",
                base.bias_correction == pdfsim::PDFSIM_BIAS_CORRECTION_RAY_TRACED ? "ray_traced" : "off");
    std::printf("params: candidates %u, spatial %u x radius %.1f px, alpha %g, beta %g, hybrid N0 %g (count %s), "
                "estimator %s, history cap %g, history rise ratio %g\n",
                base.initial_candidates, base.spatial_samples, double(base.spatial_radius), double(base.vmf_alpha),
                double(base.vmf_beta), double(base.hybrid_count_scale),
                base.hybrid_count == pdfsim::PDFSIM_HYBRID_COUNT_LOBE ? "lobe" : "reservoir",
                base.estimator_sample == pdfsim::PDFSIM_ESTIMATOR_SAMPLE_SHARED ? "shared" : "independent",
                double(base.history_cap), double(base.history_rise_ratio));
    std::printf("reference: %dx%d quadrature per light, %.2f s; %zu pixels, %zu contact-shadow pixels\n", opt.quadrature,
                opt.quadrature, t_ref, ref.all_count, ref.contact_count);
    std::printf("metrics: per-frame errors averaged over frames %u..%u and seeds; rel = sum|e-r|/sum r, "
                "bias = (sum e - sum r)/sum r (luminance)\n",
                opt.frames / 2, opt.frames - 1);

    if (opt.sweep) return run_sweep(opt, scene, gbuffer, ref, base);
    if (opt.bias_table) return run_bias_table(opt, scene, gbuffer, ref, base);

    const float exposure = reference_exposure(ref);
    std::size_t cleaned = 0;
    bool io_ok = write_both(opt.out, "reference", to_float_image(ref.radiance), opt.size, exposure, cleaned);
    {
        // The contact-shadow mask in white over the reference at 30 %.
        std::vector<glm::vec3> mask = to_float_image(ref.radiance);
        for (std::size_t i = 0; i < mask.size(); ++i)
            mask[i] = ref.contact_mask[i] ? glm::vec3(1.0f / exposure) : mask[i] * 0.3f;
        io_ok = write_both(opt.out, "contact_mask", mask, opt.size, exposure, cleaned) && io_ok;
    }

    std::printf("\n%-11s %-4s | %9s %7s %7s %7s | %9s %7s %7s %7s | %5s %5s %6s\n", "heuristic", "rpp", "MAE all", "rel",
                "SMAPE", "bias", "MAE cont", "rel", "SMAPE", "bias", "rays", "nbrs", "time");
    std::printf("----------------------------------------------------------------------------------------------------------\n");
    std::uint64_t nonfinite = 0;
    for (pdfsim::pdfsim_uint h : opt.heuristics)
    {
        RunConfig cfg;
        cfg.params = base;
        cfg.params.heuristic = h;
        cfg.frames = opt.frames;
        cfg.stats_from_frame = opt.frames / 2;
        cfg.spatial_uses_previous_lobes = opt.previous_lobes;
        ErrorMetrics all[2], contact[2];
        double seconds = 0.0, stage_rays = 0.0, final_rays = 0.0, nbrs = 0.0;
        RunResult first;
        for (std::uint32_t s = 0; s < opt.seeds; ++s)
        {
            cfg.seed = s;
            const auto t0 = std::chrono::steady_clock::now();
            RunResult r = run_frames(scene, gbuffer, &ref, cfg);
            seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const double wgt = 1.0 / double(opt.seeds);
            accumulate(all[0], r.rpp1.all, wgt);
            accumulate(all[1], r.rpp2.all, wgt);
            accumulate(contact[0], r.rpp1.contact, wgt);
            accumulate(contact[1], r.rpp2.contact, wgt);
            stage_rays += (r.stage_rays_per_pixel + r.correction_rays_per_pixel) * wgt;
            final_rays += r.final_rays_per_pixel * wgt;
            nbrs += r.neighbors_used * wgt;
            nonfinite += r.nonfinite;
            if (s == 0) first = std::move(r);
        }
        for (int k = 0; k < 2; ++k)
        {
            const double rays = stage_rays + (k == 1 ? final_rays : 0.0);
            std::printf("%-11s %-4s | %9.5f %7.4f %7.4f %+7.4f | %9.5f %7.4f %7.4f %+7.4f | %5.2f %5.2f %5.2fs\n",
                        heuristic_name(h), k == 0 ? "1" : "2", all[k].mae, all[k].rel, all[k].smape, all[k].bias, contact[k].mae,
                        contact[k].rel, contact[k].smape, contact[k].bias, rays, nbrs, seconds);
        }
        const std::string name = heuristic_name(h);
        io_ok = write_both(opt.out, name + "_1rpp", first.rpp1.last, opt.size, exposure, cleaned) && io_ok;
        io_ok = write_both(opt.out, name + "_2rpp", first.rpp2.last, opt.size, exposure, cleaned) && io_ok;
        io_ok = write_both(opt.out, name + "_1rpp_mean", to_float_image(first.rpp1.mean), opt.size, exposure, cleaned) && io_ok;
        io_ok = write_both(opt.out, name + "_2rpp_mean", to_float_image(first.rpp2.mean), opt.size, exposure, cleaned) && io_ok;
    }
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::printf("\n'rays' = shadow rays per pixel per frame actually traced (stages, bias correction included, + final\n"
                "ray); 'nbrs' = spatial\n"
                "neighbours with nonzero confidence per pixel. Images (last frame and mean of the stats frames of\n"
                "seed 0) in %s/. Total %.2f s.\n",
                opt.out.c_str(), total);
    if (cleaned > 0) std::fprintf(stderr, "pdfsim_cpu_frame: %zu non-finite or negative pixel values were written as 0\n", cleaned);
    if (nonfinite > 0) std::fprintf(stderr, "pdfsim_cpu_frame: %llu non-finite stage outputs\n", (unsigned long long)nonfinite);
    return (io_ok && cleaned == 0 && nonfinite == 0) ? 0 : 1;
}
