// run.cpp - see run.hpp. Reads top to bottom: scene, parameters, Vulkan, error trace set-up, frame loop (with the trace),
// reference, outputs, record.
#include "run.hpp"

#include "neighbor_scaling.hpp"
#include "outputs.hpp"
#include "params_record.hpp"
#include "reference_cache.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "trace_metrics.hpp"

#include <pdfsim/host.hpp>

#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <unistd.h>

namespace vgb {

namespace {

uint32_t heuristic_of(const std::string& m) {
    if (m == "none") return PDFSIM_HEURISTIC_NONE;
    if (m == "geometric") return PDFSIM_HEURISTIC_GEOMETRIC;
    if (m == "material") return PDFSIM_HEURISTIC_MATERIAL;
    if (m == "lin") return PDFSIM_HEURISTIC_LIN;
    if (m == "pdfsim") return PDFSIM_HEURISTIC_SIMILARITY;
    return PDFSIM_HEURISTIC_HYBRID;
}

uint32_t normalization_of(const std::string& n) {
    if (n == "pairwise") return PDFSIM_NORMALIZATION_PAIRWISE;
    if (n == "pairwise_soft") return PDFSIM_NORMALIZATION_PAIRWISE_SOFT;
    return PDFSIM_NORMALIZATION_INV_M;
}

// Vulkan clip-from-world of a pinhole camera: right-handed look-at, depth 0..1, y down.
glm::mat4 view_projection(const CameraPose& c, float aspect) {
    const float fov_x = glm::radians(std::clamp(c.fov_x_deg, 1.0f, 179.0f));
    const float fov_y = 2.0f * std::atan(std::tan(0.5f * fov_x) / aspect);
    glm::mat4 proj = glm::perspectiveRH_ZO(fov_y, aspect, 0.01f, 1000.0f);  // near/far in m
    proj[1][1] *= -1.0f;  // Vulkan's framebuffer y points down
    return proj * glm::lookAtRH(c.position, c.target, c.up);
}

void set_columns(pdfsim_float4* dst, const glm::mat4& m) {
    for (int i = 0; i < 4; ++i) dst[i] = m[i];
}

double median(std::vector<double> v) {
    if (v.empty()) return -1.0;
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string spirv_dir() {
    const char* env = std::getenv("PDFSIM_VGB_SPIRV_DIR");
    return env && *env ? env : VGB_SPIRV_DIR;
}

ImageRGBA plane_image(const std::vector<float>& buf, uint32_t w, uint32_t h, uint32_t plane) {
    ImageRGBA im;
    im.width = w;
    im.height = h;
    size_t n = size_t(w) * h;
    im.rgba.assign(buf.begin() + long(plane * n * 4), buf.begin() + long((plane + 1) * n * 4));
    return im;
}

// One channel of a float4 plane broadcast to rgb, a = 1.
ImageRGBA channel_image(const std::vector<float>& buf, uint32_t w, uint32_t h, uint32_t plane, int channel) {
    ImageRGBA im = plane_image(buf, w, h, plane);
    for (size_t i = 0; i < size_t(w) * h; ++i) {
        float v = im.rgba[i * 4 + channel];
        im.rgba[i * 4 + 0] = im.rgba[i * 4 + 1] = im.rgba[i * 4 + 2] = v;
        im.rgba[i * 4 + 3] = 1.0f;
    }
    return im;
}

// The reference sums (VGB_B_REFERENCE) as an image: rgb the mean, a the standard error of the
// luminance.
ImageRGBA reference_image(const std::vector<float>& ref, uint32_t w, uint32_t h) {
    const size_t pixels = size_t(w) * h;
    ImageRGBA im;
    im.width = w;
    im.height = h;
    im.rgba.assign(pixels * 4, 0.0f);
    for (size_t i = 0; i < pixels; ++i) {
        double n = std::max(1.0f, ref[i * 4 + 3]);
        for (int k = 0; k < 3; ++k) im.rgba[i * 4 + k] = float(ref[i * 4 + k] / n);
        double lum = pdfsim_luminance(glm::vec3(im.rgba[i * 4], im.rgba[i * 4 + 1], im.rgba[i * 4 + 2]));
        double var = std::max(0.0, ref[(pixels + i) * 4] / n - lum * lum) * n / std::max(1.0, n - 1.0);
        im.rgba[i * 4 + 3] = float(std::sqrt(var / n));  // a: standard error of the luminance
    }
    return im;
}

std::string read_file(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    if (!f) throw std::runtime_error("cannot read " + path);
    return s.str();
}

}  // namespace

int run(const Options& o) {
    const auto t_start = std::chrono::steady_clock::now();
    // ---- scene ----------------------------------------------------------------------------------
    Scene scene;
    std::string error;
    const std::string scene_path = resolve_scene_path(o.scene);
    if (!load_scene(scene_path, scene, error)) throw UsageError(error);
    if (o.vpls > 0) scene.vpl_count = static_cast<uint32_t>(o.vpls);
    const SceneStaticData static_data = build_static_data(scene);
    if (static_data.triangles.empty()) throw UsageError(scene_path + ": the scene has no triangles");

    // ---- output folder (relative to the working directory) ----------------------------------------
    namespace fs = std::filesystem;
    const fs::path out = fs::absolute(fs::path(o.out)).lexically_normal();
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw std::runtime_error("cannot create the output folder " + out.string() + ": " + ec.message());

    // ---- parameters -------------------------------------------------------------------------------
    PdfsimParams params = pdfsim_params_default();
    params.heuristic = heuristic_of(o.method);
    params.normalization = normalization_of(o.normalization);
    params.bias_correction = o.bias_correction == "ray_traced" ? PDFSIM_BIAS_CORRECTION_RAY_TRACED : PDFSIM_BIAS_CORRECTION_OFF;
    params.initial_candidates = o.candidates;
    params.spatial_samples = o.neighbors;
    params.spatial_radius = o.radius;
    // --no-visibility-reuse puts visibility into every target (sample_bridge.h) instead; with reuse
    // the default keeps pdfsim_params_default()'s mode (the dark-history test under the lobe heuristics).
    if (!o.visibility_reuse) params.visibility_reuse = PDFSIM_VISIBILITY_REUSE_OFF;
    else if (o.dark_history_test == std::string("off")) params.visibility_reuse = PDFSIM_VISIBILITY_REUSE_ON;
    else if (o.dark_history_test == std::string("all")) params.visibility_reuse = PDFSIM_VISIBILITY_REUSE_DARK_HISTORY_ALL;
    else if (o.dark_history_test) params.visibility_reuse = PDFSIM_VISIBILITY_REUSE_DARK_HISTORY;
    // Variant knobs (cli.hpp): only the ones given change the defaults.
    if (o.hybrid_count) params.hybrid_count = *o.hybrid_count == "reservoir" ? PDFSIM_HYBRID_COUNT_RESERVOIR : PDFSIM_HYBRID_COUNT_LOBE;
    if (o.n0) params.hybrid_count_scale = *o.n0;
    if (o.moving_light_lambda) params.moving_light_lambda = *o.moving_light_lambda;
    if (o.visibility_change_factor) params.visibility_change_factor = *o.visibility_change_factor;
    if (o.history_rise_ratio) params.history_rise_ratio = *o.history_rise_ratio;
    if (o.estimator_cap) params.estimator_cap = *o.estimator_cap;
    if (o.history_cap) params.history_cap = *o.history_cap;
    if (o.alpha) params.vmf_alpha = *o.alpha;
    if (o.beta) params.vmf_beta = *o.beta;
    if (o.acceptance) params.acceptance = *o.acceptance == "hard" ? PDFSIM_ACCEPTANCE_HARD : PDFSIM_ACCEPTANCE_SOFT;
    if (o.estimator_sample)
        params.estimator_sample = *o.estimator_sample == "independent" ? PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT : PDFSIM_ESTIMATOR_SAMPLE_SHARED;
    // The frame context (include/pdfsim/frame_context.hpp) keeps the frame index, the viewport,
    // the slot each pass binds and each pass's parameter block (here the same block for every
    // pass). frame_index seeds the SDK's random streams: it starts at seed * 0x9E3779B9, so the
    // seed moves every run to another stream, and advances by one per frame (end_frame()).
    FrameContext frame(o.width, o.height, params, o.seed * 0x9E3779B9u);
    frame.set_separate_initial_pass(true);  // the sample's initial pass stores its result (VGB_B_INITIAL, _ESTIMATOR)
    frame.set_spatial_lobes(o.spatial_lobes == "previous" ? SpatialLobes::previous_frame : SpatialLobes::current_frame);
    const std::string bad = frame.validate();
    if (!bad.empty()) throw UsageError("parameters: " + bad);

    // ---- Vulkan -----------------------------------------------------------------------------------
    // Shadow rays: ray queries where asked for (auto or ray-query) and the language has a
    // ray-query build (glslang's HLSL has none); else the shader BVH. Both trace the same triangles.
    const bool want_rq = o.shadow_rays != "bvh" && o.shader_lang != "hlsl";
    Context ctx(ContextOptions{o.validate, o.device, want_rq});
    if (o.shadow_rays == "ray-query" && !ctx.ray_query)
        throw VulkanError(std::string("--shadow-rays ray-query: ") + ctx.props.deviceName + " lacks " + ctx.ray_query_missing +
                          " (Debian 12's lavapipe has none, bookworm-backports' Mesa 25 has them; --shadow-rays bvh traces through the shader BVH)");
    const bool ray_query = want_rq && ctx.ray_query;
    std::printf("device: %s (driver %s), shaders: %s, shadow rays: %s\n", ctx.props.deviceName, ctx.driver.c_str(),
                o.shader_lang.c_str(), ray_query ? "ray queries" : "shader BVH");
    // SPIR-V file names: spirv/<pass>.glsl.spv, .hlsl.spv (glslang) and .hlsl.dxc-hv2021.spv (DXC);
    // the ray-query builds of the compute passes insert .rq (spirv/<pass>.rq.glsl.spv).
    Renderer renderer(ctx, RendererConfig{o.width, o.height, spirv_dir(), o.shader_lang == "dxc" ? "hlsl.dxc-hv2021" : o.shader_lang,
                                          ray_query, o.light_tiles, o.light_tile_size},
                      frame);
    renderer.upload_static(static_data);

    VgbFrameConstants c{};
    c.sizes = pdfsim_uint4(o.width, o.height, static_cast<uint32_t>(static_data.vpls.size()), 0u);
    const uint32_t quarters = static_cast<uint32_t>(std::lround((o.rpp - 1.0f) * 4.0f));
    c.modes = pdfsim_uint4(quarters, o.adaptive ? 1u : 0u, o.writeback ? 1u : 0u, o.visibility_reuse ? 0u : 1u);
    c.options = pdfsim_uint4(frame.spatial_lobes() == SpatialLobes::previous_frame ? 1u : 0u, o.light_tiles,
                             o.light_tiles > 0 ? o.light_tile_size : 0u, 0u);
    const float aspect = float(o.width) / float(o.height);

    // ---- error trace: a reference at every frame's primary hits (trace_metrics.hpp) ---------------
    const uint32_t pixels = o.width * o.height;
    // Renders samples 0 .. samples - 1 of the reference pass at the G-buffer of the last render(),
    // in batches of kBatch; returns the GPU ms of each batch. The samples' random numbers depend on
    // their index only, so the batch size does not change the image.
    constexpr uint32_t kBatch = 64;  // the --reference batch since issue 6: a short dispatch on lavapipe
    static_assert(kBatch <= VGB_MAX_REFERENCE_BATCH, "the shader loop stops at VGB_MAX_REFERENCE_BATCH");
    auto render_reference = [&](VgbFrameConstants& k, uint32_t samples, uint32_t stream, bool progress) {
        renderer.clear_reference();
        std::vector<double> batch_ms;
        for (uint32_t done = 0; done < samples;) {
            k.reference.x = done;
            k.reference.y = std::min<uint32_t>(kBatch, samples - done);
            k.reference.w = stream;
            renderer.reference(k, frame);
            batch_ms.push_back(renderer.pass_ms[kPassReference]);
            done += k.reference.y;
            if (progress) std::fprintf(stderr, "\rreference: %u / %u samples per pixel", done, samples);  // as before the trace
        }
        if (progress) std::fprintf(stderr, "\n");
        return batch_ms;
    };
    const bool progress_line = ::isatty(::fileno(stderr)) != 0;  // "\r" progress only on a terminal
    std::unique_ptr<ErrorTrace> trace;
    std::unique_ptr<ReferenceCache> cache;
    ReferenceKey key;
    ImageRGBA trace_reference, trace_beauty;  // the last frame's
    std::vector<float> trace_gbuf0, trace_gbuf1;
    size_t cache_hits = 0;
    if (o.trace_reference > 0) {
        trace = std::make_unique<ErrorTrace>(o.width, o.height);
        cache = std::make_unique<ReferenceCache>(o.reference_cache);
        key.scene_content = read_file(scene_path);
        key.vpls = static_cast<uint32_t>(static_data.vpls.size());
        key.width = o.width;
        key.height = o.height;
        key.samples = o.trace_reference;
    }

    // ---- frame loop -------------------------------------------------------------------------------
    std::map<int, std::vector<double>> pass_times;
    std::vector<double> frame_times, rays_per_frame;
    uint32_t last = o.frames - 1;
    for (uint32_t f = 0; f < o.frames; ++f) {
        // The previous frame ends here, so that every `continue` below passes it and `frame`
        // still describes the last frame after the loop (its slots hold the outputs).
        if (f > 0) frame.end_frame();
        SceneFrameData fd = build_frame_data(scene, f);
        renderer.upload_frame(fd);
        c.sizes.w = static_cast<uint32_t>(fd.lights.size());
        set_columns(c.view_proj, view_projection(fd.camera, aspect));
        set_columns(c.prev_view_proj, view_projection(fd.prev_camera, aspect));
        c.camera_position = pdfsim_float4(fd.camera.position, 0.0f);
        c.prev_camera_position = pdfsim_float4(fd.prev_camera.position, 0.0f);
        c.reference = pdfsim_uint4(0u, 0u, frame.history_valid() ? 1u : 0u, frame.frame_index() & 0xffffu);
        const bool restir = !o.reference;
        if (o.reference && f != last) continue;  // the reference needs only the last frame's G-buffer
        renderer.render(c, frame, restir);
        double frame_ms = 0.0;
        for (int p = 0; p < kPassCount; ++p) frame_ms += std::max(0.0, renderer.pass_ms[p]);
        if (f >= o.warmup || o.frames <= o.warmup) {
            for (int p = 0; p < kPassCount; ++p)
                if (renderer.pass_ms[p] >= 0.0) pass_times[p].push_back(renderer.pass_ms[p]);
            frame_times.push_back(frame_ms);
        }
        if (!restir) continue;
        std::vector<float> dbg = renderer.read_floats(VGB_B_DEBUG);
        double rays = 0.0;
        for (uint32_t i = 0; i < pixels; ++i) rays += dbg[(size_t(pixels) + i) * 4 + 3];
        rays_per_frame.push_back(rays);
        if (!trace) continue;
        // The trace's reference of this frame: from the cache, or rendered now at this frame's
        // G-buffer (still the current slot) with the seed-independent stream.
        key.scene_state = reference_scene_state(fd);
        ImageRGBA ref;
        double ref_ms = 0.0;
        const bool hit = cache->load(key, ref);
        if (hit) {
            ++cache_hits;
        } else {
            for (double ms : render_reference(c, o.trace_reference, VGB_TRACE_REFERENCE_STREAM, false)) ref_ms += std::max(0.0, ms);
            ref = reference_image(renderer.read_floats(VGB_B_REFERENCE), o.width, o.height);
            cache->store(key, ref);
        }
        std::vector<float> beauty_buf = renderer.read_floats(VGB_B_BEAUTY);
        std::vector<float> gbuf0 = renderer.read_floats(VGB_B_GBUFFER), gbuf1 = renderer.read_floats(VGB_B_GBUFFER + 1);
        TraceFrameImages ti;
        ti.beauty = beauty_buf.data();
        ti.reference = ref.rgba.data();
        ti.position = gbuf0.data();
        ti.normal = gbuf1.data();
        ti.age = dbg.data() + size_t(2) * pixels * 4;
        TraceFrameMetrics& m = trace->add_frame(f, ti, frame_ms);
        m.reference_ms = ref_ms;
        m.reference_cached = hit;
        if (progress_line) std::fprintf(stderr, "\rtrace: frame %u / %u, smape %.4f, bias %+.4f%s", f + 1, o.frames, m.smape, m.bias, f == last ? "\n" : "");
        if (f == last) {
            trace_reference = std::move(ref);
            trace_gbuf0 = std::move(gbuf0);
            trace_gbuf1 = std::move(gbuf1);
        }
    }

    // ---- reference: batches of independent samples at the last frame's primary hits -------------
    // (stream: per seed and frame, as before the trace existed)
    uint32_t ref_done = 0;
    if (o.reference) {
        pass_times[kPassReference] = render_reference(c, o.reference_samples, frame.frame_index() & 0xffffu, true);
        ref_done = o.reference_samples;
    }

    // ---- outputs ----------------------------------------------------------------------------------
    const uint32_t w = o.width, h = o.height;
    std::vector<float> gbuf = renderer.read_floats(VGB_B_GBUFFER);
    size_t surface_pixels = 0;
    for (uint32_t i = 0; i < pixels; ++i) surface_pixels += gbuf[size_t(i) * 4 + 3] > 0.0f;
    std::vector<std::string> written;
    auto save = [&](const std::string& name, const ImageRGBA& im, float exposure) {
        write_exr((out / (name + ".exr")).string(), im);
        write_png((out / (name + ".png")).string(), im, exposure);
        written.push_back(name);
    };
    {
        // The primary hits every image was rendered at: world position (m) and linear depth in a.
        ImageRGBA pos = plane_image(gbuf, w, h, 0);
        write_exr((out / "position.exr").string(), pos);
        written.push_back("position");
    }
    size_t non_finite = 0;
    ImageRGBA beauty;
    if (o.reference) {
        beauty = reference_image(renderer.read_floats(VGB_B_REFERENCE), w, h);
        non_finite += count_non_finite(beauty);
        save("reference", beauty, 1.0f);
    } else {
        std::vector<float> b = renderer.read_floats(VGB_B_BEAUTY);
        beauty = plane_image(b, w, h, 0);
        std::vector<float> dbg = renderer.read_floats(VGB_B_DEBUG);
        ImageRGBA axis = plane_image(dbg, w, h, 0);
        for (size_t i = 0; i < pixels; ++i) axis.rgba[i * 4 + 3] = 1.0f;
        ImageRGBA axis_view = axis;  // PNG: axis * 0.5 + 0.5
        for (size_t i = 0; i < pixels; ++i)
            for (int k = 0; k < 3; ++k) axis_view.rgba[i * 4 + k] = axis.rgba[i * 4 + k] * 0.5f + 0.5f;
        ImageRGBA sharp = channel_image(dbg, w, h, 0, 3), accept = channel_image(dbg, w, h, 1, 0);
        ImageRGBA rejected = channel_image(dbg, w, h, 1, 1), m = channel_image(dbg, w, h, 1, 2);
        ImageRGBA accept_view = accept;  // -1 (no neighbour visited) shows black
        for (float& v : accept_view.rgba) v = std::max(v, 0.0f);
        for (const ImageRGBA* im : {&beauty, &axis, &sharp, &accept, &rejected, &m}) non_finite += count_non_finite(*im);
        save("beauty", beauty, 1.0f);
        write_exr((out / "lobe_axis.exr").string(), axis);
        write_png((out / "lobe_axis.png").string(), axis_view, 1.0f);
        written.push_back("lobe_axis");
        save("sharpness", sharp, 0.05f);
        write_exr((out / "acceptance.exr").string(), accept);
        write_png((out / "acceptance.png").string(), accept_view, 1.0f);
        written.push_back("acceptance");
        save("rejected", rejected, o.neighbors > 0 ? 1.0f / float(o.neighbors) : 1.0f);
        save("m", m, 1.0f / 20.0f);
        ImageRGBA age = channel_image(dbg, w, h, 2, 0), lobe_count = channel_image(dbg, w, h, 2, 1);
        non_finite += count_non_finite(age) + count_non_finite(lobe_count);
        save("age", age, 1.0f / 8.0f);
        save("lobe_count", lobe_count, 1.0f / 8.0f);
    }
    double signed_error_scale = -1.0;
    if (trace) {
        // The trace's last frame: its reference, the signed luminance error, the G-buffer plane
        // of the glossy mask (normal.exr: shading normal, roughness in a).
        non_finite += count_non_finite(trace_reference);
        save("reference", trace_reference, 1.0f);
        // Linear beauty and reference as raw float32 for scripts without an EXR reader (sweep charts).
        write_raw_f32((out / "beauty.f32").string(), beauty);
        write_raw_f32((out / "reference.f32").string(), trace_reference);
        TraceFrameImages ti;
        ti.beauty = beauty.rgba.data();
        ti.reference = trace_reference.rgba.data();
        ti.position = trace_gbuf0.data();
        SignedErrorImages se = signed_error_images(ti, w, h);
        non_finite += count_non_finite(se.linear);
        write_exr((out / "signed_error.exr").string(), se.linear);
        write_png_display((out / "signed_error.png").string(), se.view);
        written.push_back("signed_error");
        signed_error_scale = se.scale;
        write_exr((out / "normal.exr").string(), plane_image(trace_gbuf1, w, h, 0));
        written.push_back("normal");
    }

    // ---- paired spatial-pass timing (after the outputs: it overwrites the final reservoirs) ------
    // The heuristics differ only in the spatial pass (the lobe estimator runs under every one), so
    // the frame-time ratio to geometric is the spatial pass's difference over the frame. Timed
    // back to back on the same inputs, the pairs share whatever slows the machine down, which
    // separate runs do not (docs/results.md "Targets").
    nlohmann::json paired;
    if (o.paired_spatial_timing > 0 && !o.reference) {
        PdfsimParams base = frame.params(Pass::spatial);
        base.heuristic = PDFSIM_HEURISTIC_GEOMETRIC;
        std::vector<std::array<double, 2>> t = renderer.time_spatial_pair(c, frame, base, o.paired_spatial_timing);
        std::vector<double> a, b, lr;
        double delta = 0.0;
        for (const auto& p : t) {
            a.push_back(p[0]);
            b.push_back(p[1]);
            if (p[0] > 0.0 && p[1] > 0.0) lr.push_back(std::log(p[0] / p[1]));
            delta += (p[0] - p[1]) / double(t.size());
        }
        paired["pairs"] = t.size();
        paired["baseline_heuristic"] = "geometric";
        paired["ms"] = a;
        paired["baseline_ms"] = b;
        if (lr.size() >= 2) {
            // Geometric mean of the per-pair ratios, with a normal-approximation 95 % interval of
            // the mean log ratio (the pairs are many: 1.96 standard errors).
            double m = 0.0, v = 0.0;
            for (double x : lr) m += x / double(lr.size());
            for (double x : lr) v += (x - m) * (x - m) / double(lr.size() - 1);
            const double se = std::sqrt(v / double(lr.size()));
            paired["ratio"] = std::exp(m);
            paired["ratio_ci95"] = {std::exp(m - 1.96 * se), std::exp(m + 1.96 * se)};
            paired["ms_median"] = median(a);
            paired["baseline_ms_median"] = median(b);
            paired["delta_ms_mean"] = delta;
            const double f = median(frame_times);
            // The frame with the geometric spatial pass instead: f - delta.
            paired["frame_ratio"] = f - delta > 0.0 ? nlohmann::json(f / (f - delta)) : nlohmann::json(nullptr);
            std::printf("paired spatial pass: %s %.3f ms, geometric %.3f ms (medians of %zu pairs), ratio %.4f "
                        "[%.4f, %.4f] (95 %%), frame ratio %.4f\n",
                        o.method.c_str(), median(a), median(b), t.size(), std::exp(m), std::exp(m - 1.96 * se),
                        std::exp(m + 1.96 * se), f - delta > 0.0 ? f / (f - delta) : -1.0);
        } else {
            std::printf("paired spatial pass: no timestamps on this device\n");
        }
    }

    // ---- neighbour scaling (after the outputs, as the paired timing) ----------------------------
    // The spatial pass at k = 0..kScalingNeighbors, interleaved round by round: how its cost grows
    // with k, without the scatter of one run per k (docs/results.md "Scaling"); k = 0 is the pass
    // without neighbours, what the line's intercept estimates.
    nlohmann::json neighbor_scaling;
    if (o.neighbor_scaling_timing > 0 && !o.reference) {
        std::vector<PdfsimParams> sets;
        std::vector<uint32_t> ks;
        for (uint32_t k = 0; k <= kScalingNeighbors; ++k) {
            PdfsimParams p = frame.params(Pass::spatial);
            p.spatial_samples = k;
            sets.push_back(p);
            ks.push_back(k);
        }
        const std::vector<std::vector<double>> t = renderer.time_spatial_sets(c, frame, sets, o.neighbor_scaling_timing);
        if (!t.empty()) {
            neighbor_scaling = neighbor_scaling_record(ks, t);
            const auto num = [&](const char* key) {
                return neighbor_scaling[key].is_number() ? neighbor_scaling[key].get<double>() : -1.0;
            };
            std::printf("neighbour scaling: spatial pass %.3f + %.3f ms per neighbour (k = 0..%u, %zu rounds), "
                        "R^2 %.4f, largest residual %.3f ms (within-round profile)\n",
                        num("intercept_ms"), num("per_neighbor_ms"), kScalingNeighbors, t.size(), num("r2"),
                        num("max_residual_ms"));
        } else {
            std::printf("neighbour scaling: no timestamps on this device\n");
        }
    }

    // ---- rays, timings, memory ------------------------------------------------------------------
    double rays_sum = 0.0;
    for (double r : rays_per_frame) rays_sum += r;
    const double rpp_traced = surface_pixels && !rays_per_frame.empty() ? rays_sum / double(rays_per_frame.size()) / double(surface_pixels) : 0.0;
    nlohmann::json rec;
    rec["scene"] = scene.name;
    rec["scene_path"] = scene_path;
    rec["method"] = o.method;
    rec["normalization"] = o.normalization;
    rec["bias_correction"] = o.bias_correction.empty() ? "off" : o.bias_correction;
    rec["visibility_reuse"] = o.visibility_reuse;
    // Whether the temporal pass ran the dark-history test here (params.h PDFSIM_VISIBILITY_REUSE_*).
    rec["dark_history_test"] = pdfsim_dark_history_test_active(params);
    rec["adaptive"] = o.adaptive;
    rec["writeback"] = o.writeback;
    rec["rpp_asked"] = o.rpp;
    rec["rpp_traced"] = rpp_traced;
    rec["width"] = w;
    rec["height"] = h;
    rec["frames"] = o.frames;
    rec["warmup"] = o.warmup;
    rec["seed"] = o.seed;
    rec["candidates"] = o.candidates;
    rec["neighbors"] = o.neighbors;
    rec["radius"] = o.radius;
    rec["vpls"] = static_data.vpls.size();
    rec["light_tiles"] = o.light_tiles;
    rec["light_tile_size"] = o.light_tiles > 0 ? o.light_tile_size : 0u;
    rec["shader_lang"] = o.shader_lang;
    rec["shadow_rays"] = ray_query ? "ray_query" : "bvh";
    rec["spatial_lobes"] = o.spatial_lobes;
    if (const AccelerationStructure* as = renderer.acceleration_structure()) {
        rec["acceleration_structure_builds"] = as->builds();
        rec["acceleration_structure_last_build_ms"] = as->last_build_ms();
    }
    rec["device"] = ctx.props.deviceName;
    rec["driver"] = ctx.driver;
    rec["validation"] = o.validate;
    rec["validation_messages"] = ctx.validation_messages();
    rec["reference"] = o.reference;
    rec["reference_samples"] = ref_done;
    rec["non_finite_values"] = non_finite;
    rec["surface_pixels"] = surface_pixels;
    // The parameters of the last frame as the shaders saw them (frame_index included; every
    // pass has the same block).
    rec["params"] = params_json(frame.params(Pass::spatial));
    nlohmann::json ms, ms_frames;
    std::printf("%-10s %10s\n", "pass", "median ms");
    for (const auto& [p, v] : pass_times) {
        ms[pass_name(p)] = median(v);
        ms_frames[pass_name(p)] = v;
        std::printf("%-10s %10.3f\n", pass_name(p), median(v));
    }
    rec["pass_ms_median"] = ms;
    rec["pass_ms"] = ms_frames;  // per frame after warm-up (reference: per batch)
    rec["frame_ms_median"] = o.reference ? -1.0 : median(frame_times);
    rec["frame_ms"] = o.reference ? std::vector<double>() : frame_times;
    if (!paired.is_null()) rec["paired_spatial"] = paired;
    if (!neighbor_scaling.is_null()) rec["neighbor_scaling"] = neighbor_scaling;
    if (trace) {
        nlohmann::json t = trace->to_json(o.trace_reference, o.warmup);
        t["reference_cache"] = cache->enabled() ? o.reference_cache : "";
        t["reference_cache_hits"] = cache_hits;
        t["signed_error_scale"] = signed_error_scale;
        rec["trace"] = t;
        rec["reference_cache_hits"] = cache_hits;
        rec["signed_error_scale"] = signed_error_scale;
        const nlohmann::json& sm = t["summary"];
        std::printf("trace (%u spp reference, mean over frames >= %u): smape %.4f, relmse %.4f, bias %+.4f, flicker %.4f, "
                    "recover frame %lld, cache hits %zu / %u\n",
                    o.trace_reference, o.warmup, sm["smape"].get<double>(), sm["relmse"].get<double>(), sm["bias"].get<double>(),
                    sm["flicker"].get<double>(), static_cast<long long>(sm["recover_frames"].get<int64_t>()), cache_hits, o.frames);
    }
    if (!o.reference) std::printf("%-10s %10.3f  (median over %zu frames after %u warm-up)\n", "frame", median(frame_times), frame_times.size(), o.warmup);
    nlohmann::json mem = nlohmann::json::array();
    double total_bpp = 0.0;
    std::printf("per-pixel buffers:\n");
    for (const BufferInfo& b : renderer.per_pixel_buffers()) {
        mem.push_back({{"buffer", b.name}, {"bytes_per_pixel", b.bytes_per_pixel}});
        total_bpp += b.bytes_per_pixel;
        std::printf("  %-52s %6.0f B\n", b.name.c_str(), b.bytes_per_pixel);
    }
    std::printf("  %-52s %6.0f B\n", "total", total_bpp);
    rec["bytes_per_pixel"] = mem;
    rec["bytes_per_pixel_total"] = total_bpp;
    rec["outputs"] = written;
    rec["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    if (!o.reference) std::printf("rays per pixel: asked %.2f, traced %.3f (mean over %zu frames, %zu surface pixels)\n", o.rpp, rpp_traced,
                                  rays_per_frame.size(), surface_pixels);
    if (!o.export_dir.empty()) {
        const fs::path dir = fs::absolute(fs::path(o.export_dir)).lexically_normal();
        if (!export_scene(scene, last, dir.string(), error)) throw std::runtime_error("--export: " + error);
        rec["export"] = dir.string();
        std::printf("scene exported to %s\n", dir.string().c_str());
    }
    {
        std::ofstream f(out / "record.json");
        f << rec.dump(2) << "\n";
        if (!f) throw std::runtime_error("cannot write " + (out / "record.json").string());
    }
    std::printf("output: %s\n", out.string().c_str());
    if (o.validate) std::printf("validation messages: %zu\n", ctx.validation_messages());
    if (non_finite) std::fprintf(stderr, "error: %zu NaN/Inf values in the outputs\n", non_finite);
    return (o.validate && ctx.validation_messages() > 0) || non_finite ? 1 : 0;
}

}  // namespace vgb
