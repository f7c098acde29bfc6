// export.cpp - --export DIR: the scene exactly as the sample sees it at one frame, for another
// renderer: the triangles as PLY, everything else as JSON (docs/scenes.md, "Export").
#include "geometry.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace vgb {
namespace {

using nlohmann::json;

json vec3_json(const glm::vec3& v) { return json::array({v.x, v.y, v.z}); }

// Little-endian bytes of a 32-bit value (the PLY is binary_little_endian on every host).
void put32(std::string& out, uint32_t u)
{
    char b[4] = {char(u & 0xffu), char((u >> 8) & 0xffu), char((u >> 16) & 0xffu), char((u >> 24) & 0xffu)};
    out.append(b, 4);
}
void putf(std::string& out, float f)
{
    uint32_t u;
    std::memcpy(&u, &f, 4);
    put32(out, u);
}

bool write_file(const std::filesystem::path& p, const std::string& bytes, std::string& error)
{
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    if (!f)
    {
        error = p.string() + ": cannot create the file";
        return false;
    }
    f.write(bytes.data(), std::streamsize(bytes.size()));
    f.close();
    if (!f)
    {
        error = p.string() + ": cannot write the file";
        return false;
    }
    return true;
}

}  // namespace

bool export_scene(const Scene& scene, uint32_t frame, const std::string& dir, std::string& error)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path root = fs::absolute(fs::path(dir), ec);
    if (ec)
    {
        error = dir + ": " + ec.message();
        return false;
    }
    fs::create_directories(root, ec);
    if (ec || !fs::is_directory(root))
    {
        error = root.string() + ": cannot create the export folder" + (ec ? " (" + ec.message() + ")" : "");
        return false;
    }
    const SceneStaticData s = build_static_data(scene);
    const SceneFrameData d = build_frame_data(scene, frame);

    // PLY: vertices with position, shading normal and uv; faces with their material index.
    std::string ply;
    ply += "ply\nformat binary_little_endian 1.0\n";
    ply += "comment pdfsim vulkan_gbuffer scene \"" + scene.name + "\" frame " + std::to_string(frame) + "\n";
    ply += "comment units: metres, right-handed, y up; faces counter-clockwise seen from the front\n";
    ply += "element vertex " + std::to_string(d.vertices.size()) + "\n";
    for (const char* p : {"x", "y", "z", "nx", "ny", "nz", "u", "v"})
        ply += std::string("property float ") + p + "\n";
    ply += "element face " + std::to_string(s.triangles.size()) + "\n";
    ply += "property list uchar uint vertex_indices\nproperty uint material_index\nend_header\n";
    for (const SceneVertex& v : d.vertices)
    {
        putf(ply, v.position.x);
        putf(ply, v.position.y);
        putf(ply, v.position.z);
        putf(ply, v.normal.x);
        putf(ply, v.normal.y);
        putf(ply, v.normal.z);
        putf(ply, v.position.w);
        putf(ply, v.prev_position.w);
    }
    for (const SceneTriangle& t : s.triangles)
    {
        ply.push_back(char(3));
        put32(ply, t.data.x);
        put32(ply, t.data.y);
        put32(ply, t.data.z);
        put32(ply, t.data.w);
    }

    json j;
    j["format"] = "pdfsim-vulkan-gbuffer-export-1";
    j["scene"] = scene.name;
    j["frame"] = frame;
    j["time_s"] = d.time;
    j["units"] = "metres, seconds, radiance in W m^-2 sr^-1 (linear RGB); right-handed, y up";
    j["geometry"] = {{"file", "scene.ply"}, {"vertices", d.vertices.size()}, {"triangles", s.triangles.size()}};
    j["camera"] = {{"position", vec3_json(d.camera.position)},
                   {"target", vec3_json(d.camera.target)},
                   {"up", vec3_json(d.camera.up)},
                   {"fov_x_deg", d.camera.fov_x_deg},
                   {"model", "pinhole; fov_x_deg is the full horizontal field of view"}};
    json mats = json::array();
    for (const MaterialDesc& m : scene.materials)
    {
        json jm = {{"name", m.name},
                   {"albedo", vec3_json(m.albedo)},
                   {"roughness", m.roughness},
                   {"ggx_alpha", double(m.roughness) * double(m.roughness)},
                   {"metallic", m.metallic},
                   {"f0", m.f0},
                   {"model", "Lambert (1 - metallic) albedo / pi + GGX, alpha = max(roughness, 0.045)^2, "
                             "height-correlated Smith, Schlick Fresnel, F0 = lerp(f0, albedo, metallic)"}};
        if (m.checker_scale > 0.0f)
            jm["checker"] = {{"scale_per_m", m.checker_scale}, {"albedo", vec3_json(m.checker_albedo)},
                             {"roughness", m.checker_roughness},
                             {"rule", "cell (floor(u s), floor(v s)) with odd sum uses the checker values; uv from the PLY"}};
        if (m.normal_amplitude > 0.0f)
            jm["normal_perturbation"] = {{"amplitude", m.normal_amplitude}, {"frequency_per_m", m.normal_frequency},
                                         {"rule", "bump height A/(2 pi f) sin(2 pi f u) sin(2 pi f v) over the PLY's uv"}};
        mats.push_back(jm);
    }
    j["materials"] = mats;
    json lights = json::array();
    for (size_t i = 0; i < d.lights.size(); ++i)
    {
        const SceneRectLight& l = d.lights[i];
        const glm::vec3 c(l.corner), eu(l.edge_u), ev(l.edge_v);
        lights.push_back({{"name", scene.lights[i].name},
                          {"type", "rect, one-sided, emits towards normalize(cross(edge_u, edge_v))"},
                          {"corners", json::array({vec3_json(c), vec3_json(c + eu), vec3_json(c + eu + ev), vec3_json(c + ev)})},
                          {"corner", vec3_json(c)},
                          {"edge_u", vec3_json(eu)},
                          {"edge_v", vec3_json(ev)},
                          {"normal", vec3_json(glm::normalize(glm::cross(eu, ev)))},
                          {"radiance", vec3_json(glm::vec3(l.radiance))},
                          {"area_m2", l.corner.w},
                          {"vpl_count", l.vpls.y}});
    }
    j["lights"] = lights;
    j["vpls"] = {{"count", s.vpls.size()},
                 {"rule", "light l's VPL j of N_l sits at corner + s edge_u + t edge_v, (s, t) = ((j + 0.5) / N_l, "
                          "radical inverse base 2 of j); each stands for area / N_l; the sample renders this "
                          "discretization of the rectangles"}};

    if (!write_file(root / "scene.ply", ply, error)) return false;
    if (!write_file(root / "scene.json", j.dump(2) + "\n", error)) return false;
    return true;
}

}  // namespace vgb
