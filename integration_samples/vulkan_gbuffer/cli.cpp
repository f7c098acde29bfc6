// cli.cpp - see cli.hpp. Strict parsing: whole-string numbers, ranges checked here so that a bad
// value never reaches the GPU.
#include "cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>

namespace vgb {

const char* usage_text() {
    return "usage: pdfsim_vulkan_gbuffer [options]\n"
           "  --scene NAME|PATH     built-in scene (contact, glossy, materials, animated, detail) or a JSON file; default contact\n"
           "  --method M            none|geometric|material|lin|pdfsim|hybrid; default hybrid\n"
           "  --normalization N     inv_m|pairwise|pairwise_soft; default inv_m (the talk's 1/M)\n"
           "  --bias-correction B   off|ray_traced (visibility in the MIS weights, with visibility reuse); default off\n"
           "  --rpp R               1|1.25|1.5|1.75|2 shadow rays per pixel; default 1 (visibility reuse only)\n"
           "  --adaptive            final rays go first to pixels with a short history\n"
           "  --no-visibility-reuse visibility evaluated in every resampled target instead\n"
           "  --writeback           write final visibility back into the stored reservoir\n"
           "  --frames N            frames to render (1..100000); default 8\n"
           "  --warmup N            frames left out of the timing medians; default 2\n"
           "  --width W --height H  1..8192; default 640x360\n"
           "  --seed S              random seed (0..2^31); default 1\n"
           "  --candidates M        initial RIS candidates 1..64; default 32\n"
           "  --neighbors K         spatial neighbours 0..16; default 4\n"
           "  --radius PX           spatial radius in pixels 1..4096; default 30\n"
           "  --vpls N              virtual point lights per scene 1..4000000; default: the scene's (1M)\n"
           "  --light-tiles T       presample T tiles of light samples per frame and draw each 8x8 block's\n"
           "                        initial candidates from one of them (0..4096; 0: off, the alias table\n"
           "                        directly); default 0; 128 is the usual choice\n"
           "  --light-tile-size S   VPLs per tile 8..65536; default 1024 (tiles x size at most 4194304)\n"
           "  --out DIR             output folder; default ./pdfsim_vgb_out\n"
           "  --reference           render the converged reference (full visibility, no reuse)\n"
           "  --reference-samples N light samples per pixel for --reference 1..1048576; default 1024\n"
           "  --shader-lang L       glsl|hlsl|dxc: GLSL, HLSL through glslang, HLSL through DXC (builds with DXC); default glsl\n"
           "  --shadow-rays S       auto|bvh|ray-query: shadow rays through the shader BVH or the device's\n"
           "                        acceleration structure (VK_KHR_ray_query; GLSL and DXC builds); auto: ray\n"
           "                        queries where the device has them; default auto\n"
           "  --validate            Khronos validation + synchronization validation\n"
           "  --device D            physical device index or name substring\n"
           "  --export DIR          write the scene (PLY + JSON) as the sample sees it at the last frame\n"
           "  --paired-spatial-timing N  after the last frame, time the spatial pass N times with the run's\n"
           "                        parameters and N times with the geometric heuristic, interleaved in one\n"
           "                        submission on the same inputs (1..1000; record.json \"paired_spatial\")\n"
           "  --neighbor-scaling-timing R  after the last frame, time the spatial pass at k = 0..8\n"
           "                        neighbours, R rounds interleaved in one submission on the same inputs\n"
           "                        (1..1000; record.json \"neighbor_scaling\")\n"
           "Variant knobs (each sets one PdfsimParams field; default: pdfsim_params_default(), pdfsim/params.h):\n"
           "  --hybrid-count C      lobe|reservoir: the count driving the hybrid blend; default lobe\n"
           "  --n0 F                hybrid_count_scale N0 (frames or candidates), > 0 and <= 1e6; default 4\n"
           "  --moving-light-lambda F  moving-light count reduction, 0..1e9 (0: off); default 1000\n"
           "  --visibility-change-factor F  lobe history scale where a lit lobe's own sample and the history\n"
           "                        sample are occluded now, 0..1 (1: off, no extra ray); default 1\n"
           "  --dark-history-test D off|lobes|all: with visibility reuse, shadow-test the history's sample where\n"
           "                        the lobe has seen no light and this frame's own sample was occluded (one\n"
           "                        ray there), under the lobe heuristics or every heuristic; default lobes\n"
           "  --history-rise-ratio F  r: where this frame's visible sample is r times brighter than the\n"
           "                        history, the history keeps at most r x the current M (with visibility\n"
           "                        reuse, inv_m and no bias correction only); 0 (off) or 1..1e6; default 2\n"
           "  --spatial-lobes L     current|previous: the spatial pass compares this frame's lobe states or the\n"
           "                        previous frame's (FrameContext::set_spatial_lobes); default current\n"
           "  --estimator-cap F     estimator history cap in frames, 1..30.75; default 20\n"
           "  --history-cap F       temporal M cap in units of the current M, > 0 and <= 1e6; default 4\n"
           "  --alpha F             vmf_alpha, smoothing-lobe sharpness 0..1e6 (0: off); default 100\n"
           "  --beta F              vmf_beta, similarity exponent 0..1e6; default 30\n"
           "  --acceptance A        soft|hard; default soft\n"
           "  --estimator-sample S  shared|independent; default shared\n"
           "Error trace (README: \"Error trace\"):\n"
           "  --trace-reference N   after every frame, a reference of N samples per pixel (1..1048576) at that\n"
           "                        frame's primary hits and the frame's errors in record.json \"trace\"\n"
           "  --reference-cache DIR read / write the trace's references in DIR (shared by parallel runs)\n"
           "  --help                this text\n"
           "Exit status: 0 success, 2 bad command line or scene file, 1 runtime failure.\n";
}

namespace {

long long parse_int(const std::string& opt, const char* s, long long lo, long long hi) {
    errno = 0;
    char* end = nullptr;
    long long v = std::strtoll(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi)
        throw UsageError(opt + ": '" + s + "' is not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

float parse_float(const std::string& opt, const char* s, float lo, float hi) {
    errno = 0;
    char* end = nullptr;
    float v = std::strtof(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
        throw UsageError(opt + ": '" + s + "' is not a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

std::string one_of(const std::string& opt, const char* s, const std::set<std::string>& allowed) {
    if (allowed.count(s)) return s;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : "|") + a;
    throw UsageError(opt + ": unknown value '" + std::string(s) + "' (allowed: " + list + ")");
}

// A number v with 0 < v <= hi ("> 0" options: 0 itself would be a silent "off" or a division by 0).
float parse_positive(const std::string& opt, const char* s, float hi) {
    errno = 0;
    char* end = nullptr;
    float v = std::strtof(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !std::isfinite(v) || !(v > 0.0f) || v > hi)
        throw UsageError(opt + ": '" + s + "' is not a number > 0 and <= " + std::to_string(hi));
    return v;
}

}  // namespace

Options parse_command_line(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> const char* {
            if (i + 1 >= argc) throw UsageError(a + ": missing value");
            return argv[++i];
        };
        if (a == "--help" || a == "-h") o.help = true;
        else if (a == "--scene") o.scene = value();
        else if (a == "--method") o.method = one_of(a, value(), {"none", "geometric", "material", "lin", "pdfsim", "hybrid"});
        else if (a == "--normalization") o.normalization = one_of(a, value(), {"inv_m", "pairwise", "pairwise_soft"});
        else if (a == "--bias-correction") o.bias_correction = one_of(a, value(), {"off", "ray_traced"});
        else if (a == "--rpp") {
            const char* s = value();
            float r = parse_float(a, s, 1.0f, 2.0f);
            if (r != 1.0f && r != 1.25f && r != 1.5f && r != 1.75f && r != 2.0f)
                throw UsageError("--rpp: '" + std::string(s) + "' is not one of 1, 1.25, 1.5, 1.75, 2");
            o.rpp = r;
        }
        else if (a == "--adaptive") o.adaptive = true;
        else if (a == "--no-visibility-reuse") o.visibility_reuse = false;
        else if (a == "--writeback") o.writeback = true;
        else if (a == "--frames") o.frames = static_cast<uint32_t>(parse_int(a, value(), 1, 100000));
        else if (a == "--warmup") o.warmup = static_cast<uint32_t>(parse_int(a, value(), 0, 100000));
        else if (a == "--width") o.width = static_cast<uint32_t>(parse_int(a, value(), 1, 8192));
        else if (a == "--height") o.height = static_cast<uint32_t>(parse_int(a, value(), 1, 8192));
        else if (a == "--seed") o.seed = static_cast<uint32_t>(parse_int(a, value(), 0, 2147483648ll));
        else if (a == "--candidates") o.candidates = static_cast<uint32_t>(parse_int(a, value(), 1, 64));
        else if (a == "--neighbors") o.neighbors = static_cast<uint32_t>(parse_int(a, value(), 0, 16));
        else if (a == "--radius") o.radius = parse_float(a, value(), 1.0f, 4096.0f);
        else if (a == "--vpls") o.vpls = parse_int(a, value(), 1, 4000000);
        else if (a == "--light-tiles") o.light_tiles = static_cast<uint32_t>(parse_int(a, value(), 0, 4096));
        else if (a == "--light-tile-size") o.light_tile_size = static_cast<uint32_t>(parse_int(a, value(), 8, 65536));
        else if (a == "--out") o.out = value();
        else if (a == "--reference") o.reference = true;
        else if (a == "--reference-samples") o.reference_samples = static_cast<uint32_t>(parse_int(a, value(), 1, 1048576));
        else if (a == "--shader-lang") o.shader_lang = one_of(a, value(), {"glsl", "hlsl", "dxc"});
        else if (a == "--shadow-rays") o.shadow_rays = one_of(a, value(), {"auto", "bvh", "ray-query"});
        else if (a == "--validate") o.validate = true;
        else if (a == "--device") o.device = value();
        else if (a == "--export") o.export_dir = value();
        else if (a == "--hybrid-count") o.hybrid_count = one_of(a, value(), {"lobe", "reservoir"});
        else if (a == "--n0") o.n0 = parse_positive(a, value(), 1.0e6f);
        else if (a == "--moving-light-lambda") o.moving_light_lambda = parse_float(a, value(), 0.0f, 1.0e9f);
        else if (a == "--visibility-change-factor") o.visibility_change_factor = parse_float(a, value(), 0.0f, 1.0f);
        else if (a == "--dark-history-test") o.dark_history_test = one_of(a, value(), {"off", "lobes", "all"});
        else if (a == "--history-rise-ratio") {
            const char* s = value();
            const float r = parse_float(a, s, 0.0f, 1.0e6f);
            if (r != 0.0f && r < 1.0f) throw UsageError(a + ": '" + s + "' is neither 0 (off) nor a ratio in [1, 1e6]");
            o.history_rise_ratio = r;
        }
        else if (a == "--spatial-lobes") o.spatial_lobes = one_of(a, value(), {"current", "previous"});
        else if (a == "--estimator-cap") o.estimator_cap = parse_float(a, value(), 1.0f, 30.75f);
        else if (a == "--history-cap") o.history_cap = parse_positive(a, value(), 1.0e6f);
        else if (a == "--alpha") o.alpha = parse_float(a, value(), 0.0f, 1.0e6f);
        else if (a == "--beta") o.beta = parse_float(a, value(), 0.0f, 1.0e6f);
        else if (a == "--acceptance") o.acceptance = one_of(a, value(), {"soft", "hard"});
        else if (a == "--estimator-sample") o.estimator_sample = one_of(a, value(), {"shared", "independent"});
        else if (a == "--paired-spatial-timing") o.paired_spatial_timing = static_cast<uint32_t>(parse_int(a, value(), 1, 1000));
        else if (a == "--neighbor-scaling-timing") o.neighbor_scaling_timing = static_cast<uint32_t>(parse_int(a, value(), 1, 1000));
        else if (a == "--trace-reference") o.trace_reference = static_cast<uint32_t>(parse_int(a, value(), 1, 1048576));
        else if (a == "--reference-cache") {
            o.reference_cache = value();
            if (o.reference_cache.empty()) throw UsageError("--reference-cache: empty path");
        }
        else throw UsageError("unknown option '" + a + "' (see --help)");
    }
    if (o.out.empty()) throw UsageError("--out: empty path");
    if (o.trace_reference > 0 && o.reference)
        throw UsageError("--trace-reference: cannot be combined with --reference (the trace renders ReSTIR frames)");
    if (o.shadow_rays == "ray-query" && o.shader_lang == "hlsl")
        throw UsageError("--shadow-rays ray-query: glslang's HLSL front end has no RayQuery; use --shader-lang dxc or glsl");
    if (o.paired_spatial_timing > 0 && o.reference)
        throw UsageError("--paired-spatial-timing: cannot be combined with --reference (it times ReSTIR's spatial pass)");
    if (o.neighbor_scaling_timing > 0 && o.reference)
        throw UsageError("--neighbor-scaling-timing: cannot be combined with --reference (it times ReSTIR's spatial pass)");
    if (!o.reference_cache.empty() && o.trace_reference == 0) throw UsageError("--reference-cache: needs --trace-reference N");
    if (uint64_t(o.light_tiles) * o.light_tile_size > 4194304u)
        throw UsageError("--light-tiles x --light-tile-size: " + std::to_string(uint64_t(o.light_tiles) * o.light_tile_size) +
                         " entries, more than 4194304 (80 MiB of tiles)");
    return o;
}

}  // namespace vgb
