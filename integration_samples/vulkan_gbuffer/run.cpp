// run.cpp - see run.hpp. Reads top to bottom: scene, parameters, Vulkan, frame loop,
// reference, outputs, record.
#include "run.hpp"

#include "outputs.hpp"
#include "renderer.hpp"
#include "scene.hpp"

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
    // --no-visibility-reuse puts visibility into every target (sample_bridge.h) instead.
    params.visibility_reuse = o.visibility_reuse ? 1u : 0u;
    params.viewport_width = o.width;
    params.viewport_height = o.height;
    const std::string bad = pdfsim::validate_params(params);
    if (!bad.empty()) throw UsageError("parameters: " + bad);

    // ---- Vulkan -----------------------------------------------------------------------------------
    Context ctx(ContextOptions{o.validate, o.device});
    std::printf("device: %s (driver %s), shaders: %s\n", ctx.props.deviceName, ctx.driver.c_str(), o.shader_lang.c_str());
    // SPIR-V file names: spirv/<pass>.glsl.spv, .hlsl.spv (glslang) and .hlsl.dxc-hv2021.spv (DXC).
    Renderer renderer(ctx, RendererConfig{o.width, o.height, spirv_dir(), o.shader_lang == "dxc" ? "hlsl.dxc-hv2021" : o.shader_lang});
    renderer.upload_static(static_data);

    VgbFrameConstants c{};
    c.sizes = pdfsim_uint4(o.width, o.height, static_cast<uint32_t>(static_data.vpls.size()), 0u);
    const uint32_t quarters = static_cast<uint32_t>(std::lround((o.rpp - 1.0f) * 4.0f));
    c.modes = pdfsim_uint4(quarters, o.adaptive ? 1u : 0u, o.writeback ? 1u : 0u, o.visibility_reuse ? 0u : 1u);
    const float aspect = float(o.width) / float(o.height);

    // ---- frame loop -------------------------------------------------------------------------------
    std::map<int, std::vector<double>> pass_times;
    std::vector<double> frame_times, rays_per_frame;
    const uint32_t pixels = o.width * o.height;
    uint32_t last = o.frames - 1;
    for (uint32_t f = 0; f < o.frames; ++f) {
        SceneFrameData fd = build_frame_data(scene, f);
        renderer.upload_frame(fd);
        c.params = params;
        // frame_index seeds the SDK's random streams: the seed moves every run to another stream.
        c.params.frame_index = f + o.seed * 0x9E3779B9u;
        c.sizes.w = static_cast<uint32_t>(fd.lights.size());
        set_columns(c.view_proj, view_projection(fd.camera, aspect));
        set_columns(c.prev_view_proj, view_projection(fd.prev_camera, aspect));
        c.camera_position = pdfsim_float4(fd.camera.position, 0.0f);
        c.prev_camera_position = pdfsim_float4(fd.prev_camera.position, 0.0f);
        c.reference = pdfsim_uint4(0u, 0u, f > 0 ? 1u : 0u, 0u);
        const bool restir = !o.reference;
        if (o.reference && f != last) continue;  // the reference needs only the last frame's G-buffer
        renderer.render(c, f, restir);
        if (restir) {
            std::vector<float> dbg = renderer.read_floats(VGB_B_DEBUG, f);
            double rays = 0.0;
            for (uint32_t i = 0; i < pixels; ++i) rays += dbg[(size_t(pixels) + i) * 4 + 3];
            rays_per_frame.push_back(rays);
        }
        if (f >= o.warmup || o.frames <= o.warmup) {
            double total = 0.0;
            for (int p = 0; p < kPassCount; ++p)
                if (renderer.pass_ms[p] >= 0.0) {
                    pass_times[p].push_back(renderer.pass_ms[p]);
                    total += renderer.pass_ms[p];
                }
            frame_times.push_back(total);
        }
    }

    // ---- reference: batches of independent samples at the last frame's primary hits -------------
    uint32_t ref_done = 0;
    if (o.reference) {
        renderer.clear_reference();
        const uint32_t batch = 64;  // <= VGB_MAX_REFERENCE_BATCH (passes.h)
        std::vector<double> ref_ms;
        while (ref_done < o.reference_samples) {
            c.reference.x = ref_done;
            c.reference.y = std::min(batch, o.reference_samples - ref_done);
            renderer.reference(c, last);
            ref_ms.push_back(renderer.pass_ms[kPassReference]);
            ref_done += c.reference.y;
            std::fprintf(stderr, "\rreference: %u / %u samples per pixel", ref_done, o.reference_samples);
        }
        std::fprintf(stderr, "\n");
        pass_times[kPassReference] = ref_ms;
    }

    // ---- outputs ----------------------------------------------------------------------------------
    const uint32_t w = o.width, h = o.height;
    std::vector<float> gbuf = renderer.read_floats(VGB_B_GBUFFER, last);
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
        std::vector<float> ref = renderer.read_floats(VGB_B_REFERENCE, last);
        beauty.width = w;
        beauty.height = h;
        beauty.rgba.assign(size_t(pixels) * 4, 0.0f);
        for (size_t i = 0; i < pixels; ++i) {
            double n = std::max(1.0f, ref[i * 4 + 3]);
            double lum = 0.0;
            for (int k = 0; k < 3; ++k) beauty.rgba[i * 4 + k] = float(ref[i * 4 + k] / n);
            lum = pdfsim_luminance(glm::vec3(beauty.rgba[i * 4], beauty.rgba[i * 4 + 1], beauty.rgba[i * 4 + 2]));
            double var = std::max(0.0, ref[(pixels + i) * 4] / n - lum * lum) * n / std::max(1.0, n - 1.0);
            beauty.rgba[i * 4 + 3] = float(std::sqrt(var / n));  // a: standard error of the luminance
        }
        non_finite += count_non_finite(beauty);
        save("reference", beauty, 1.0f);
    } else {
        std::vector<float> b = renderer.read_floats(VGB_B_BEAUTY, last);
        beauty = plane_image(b, w, h, 0);
        std::vector<float> dbg = renderer.read_floats(VGB_B_DEBUG, last);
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
    rec["shader_lang"] = o.shader_lang;
    rec["device"] = ctx.props.deviceName;
    rec["driver"] = ctx.driver;
    rec["validation"] = o.validate;
    rec["validation_messages"] = ctx.validation_messages();
    rec["reference"] = o.reference;
    rec["reference_samples"] = ref_done;
    rec["non_finite_values"] = non_finite;
    rec["surface_pixels"] = surface_pixels;
    nlohmann::json ms;
    std::printf("%-10s %10s\n", "pass", "median ms");
    for (const auto& [p, v] : pass_times) {
        ms[pass_name(p)] = median(v);
        std::printf("%-10s %10.3f\n", pass_name(p), median(v));
    }
    rec["pass_ms_median"] = ms;
    rec["frame_ms_median"] = o.reference ? -1.0 : median(frame_times);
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
