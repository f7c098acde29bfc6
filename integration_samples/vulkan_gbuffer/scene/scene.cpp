// scene.cpp - a loaded scene at a frame: tessellated, placed, its lights turned into VPLs, its
// BVH built; the flat arrays of scene.hpp.
#include "geometry.hpp"

#include <glm/gtc/matrix_inverse.hpp>

#include <algorithm>
#include <cmath>

namespace vgb {

#ifndef VGB_SCENES_DIR
#define VGB_SCENES_DIR "scenes"
#endif

std::vector<std::string> builtin_scene_names() { return {"contact", "glossy", "materials", "animated", "detail"}; }

std::string resolve_scene_path(const std::string& name_or_path)
{
    for (const std::string& n : builtin_scene_names())
        if (n == name_or_path)
            return std::string(VGB_SCENES_DIR) + "/" + n + ".json";
    return name_or_path;
}

namespace {

// The VPL count actually used: at least one per light, at most kMaxVplCount.
uint32_t scene_vpl_count(const Scene& scene)
{
    const uint32_t lights = uint32_t(std::min<size_t>(scene.lights.size(), kMaxVplCount));
    return std::max(lights, std::min(scene.vpl_count, kMaxVplCount));
}

// A light's rectangle in world space: corner, edge_u (local +x), edge_v (local +z), so
// cross(edge_u, edge_v) is the world image of local -y, the emitting side (scene.hpp).
void light_pose(const RectLightDesc& l, double time, glm::vec3& corner, glm::vec3& eu, glm::vec3& ev)
{
    const glm::mat4 m = transform_matrix(transform_at(l.keys, time));
    const glm::vec3 c = glm::vec3(m * glm::vec4(-0.5f * l.size.x, 0.0f, -0.5f * l.size.y, 1.0f));
    corner = c;
    eu = glm::vec3(m * glm::vec4(l.size.x, 0.0f, 0.0f, 0.0f));
    ev = glm::vec3(m * glm::vec4(0.0f, 0.0f, l.size.y, 0.0f));
}

}  // namespace

SceneStaticData build_static_data(const Scene& scene)
{
    SceneStaticData s;
    uint32_t base = 0;
    for (const ObjectDesc& o : scene.objects)
    {
        const LocalMesh m = tessellate(o);
        for (const glm::uvec3& t : m.triangles)
        {
            s.indices.push_back(base + t.x);
            s.indices.push_back(base + t.y);
            s.indices.push_back(base + t.z);
            SceneTriangle tri;
            tri.data = glm::uvec4(base + t.x, base + t.y, base + t.z, o.material);
            s.triangles.push_back(tri);
        }
        base += uint32_t(m.positions.size());
    }
    s.vertex_count = base;

    for (const MaterialDesc& m : scene.materials)
    {
        SceneMaterial g;
        g.albedo_roughness = glm::vec4(m.albedo, m.roughness);
        g.specular = glm::vec4(m.metallic, m.f0, m.normal_amplitude, m.normal_frequency);
        g.checker_albedo_roughness = glm::vec4(m.checker_albedo, m.checker_roughness);
        g.checker = glm::vec4(m.checker_scale, 0.0f, 0.0f, 0.0f);
        s.materials.push_back(g);
    }

    // VPLs: shared by area (every VPL stands for about the same area), Hammersley points on each
    // rectangle; power_i = luminance(L) * (A / N) * pi (scene_lights.h).
    std::vector<double> areas;
    for (const RectLightDesc& l : scene.lights)
        areas.push_back(double(l.size.x) * double(l.size.y));  // lights take no scale
    const std::vector<uint32_t> counts = vpl_counts_by_area(areas, scene_vpl_count(scene));
    std::vector<double> power;
    for (size_t li = 0; li < scene.lights.size(); ++li)
    {
        const uint32_t n = counts[li];
        const double p = double(pdfsim::pdfsim_luminance(scene.lights[li].radiance)) * areas[li] / double(n) * 3.14159265358979323846;
        for (uint32_t j = 0; j < n; ++j)
        {
            const glm::vec2 st = vpl_point(j, n);
            SceneVpl v;
            v.s = st.x;
            v.t = st.y;
            v.light = uint32_t(li);
            v.pmf = 0.0f;
            s.vpls.push_back(v);
            power.push_back(p);
        }
    }
    std::vector<float> pmf;
    build_alias_table(power, s.alias_table, pmf);
    for (size_t i = 0; i < s.vpls.size(); ++i) s.vpls[i].pmf = pmf[i];
    s.total_power = 0.0;
    for (double p : power) s.total_power += p;
    return s;
}

SceneFrameData build_frame_data(const Scene& scene, uint32_t frame)
{
    SceneFrameData d;
    d.frame = frame;
    d.time = scene_time(scene, frame);
    d.prev_time = frame > 0 ? scene_time(scene, frame - 1) : d.time;
    d.camera = camera_at(scene, d.time);
    d.prev_camera = camera_at(scene, d.prev_time);

    std::vector<glm::vec3> v0, v1, v2;
    for (const ObjectDesc& o : scene.objects)
    {
        const LocalMesh m = tessellate(o);
        const glm::mat4 cur = transform_matrix(transform_at(o.keys, d.time));
        const glm::mat4 prev = transform_matrix(transform_at(o.keys, d.prev_time));
        const glm::mat3 normal_m = glm::inverseTranspose(glm::mat3(cur));
        const uint32_t base = uint32_t(d.vertices.size());
        for (size_t i = 0; i < m.positions.size(); ++i)
        {
            SceneVertex v;
            const glm::vec3 p = glm::vec3(cur * glm::vec4(m.positions[i], 1.0f));
            const glm::vec3 pp = glm::vec3(prev * glm::vec4(m.positions[i], 1.0f));
            const glm::vec3 n = glm::normalize(normal_m * m.normals[i]);
            glm::vec3 t = glm::mat3(cur) * glm::vec3(m.tangents[i]);
            t = t - n * glm::dot(n, t);
            const float tl = glm::length(t);
            t = tl > 0.0f ? t / tl : glm::vec3(0.0f);
            v.position = glm::vec4(p, m.uvs[i].x);
            v.prev_position = glm::vec4(pp, m.uvs[i].y);
            v.normal = glm::vec4(n, 0.0f);
            v.tangent = glm::vec4(t, m.tangents[i].w);
            d.vertices.push_back(v);
        }
        for (const glm::uvec3& t : m.triangles)
        {
            v0.push_back(glm::vec3(d.vertices[base + t.x].position));
            v1.push_back(glm::vec3(d.vertices[base + t.y].position));
            v2.push_back(glm::vec3(d.vertices[base + t.z].position));
        }
    }
    build_bvh(v0, v1, v2, d.bvh_nodes, d.bvh_triangles);

    const std::vector<double> areas = [&] {
        std::vector<double> a;
        for (const RectLightDesc& l : scene.lights) a.push_back(double(l.size.x) * double(l.size.y));
        return a;
    }();
    const std::vector<uint32_t> counts = vpl_counts_by_area(areas, scene_vpl_count(scene));
    uint32_t first = 0;
    for (size_t li = 0; li < scene.lights.size(); ++li)
    {
        const RectLightDesc& l = scene.lights[li];
        glm::vec3 c, eu, ev, pc, peu, pev;
        light_pose(l, d.time, c, eu, ev);
        light_pose(l, d.prev_time, pc, peu, pev);
        SceneRectLight g;
        // The area of the rectangle as placed (lights take no scale, so this is size.x * size.y).
        g.corner = glm::vec4(c, glm::length(glm::cross(eu, ev)));
        g.edge_u = glm::vec4(eu, 0.0f);
        g.edge_v = glm::vec4(ev, 0.0f);
        g.prev_corner = glm::vec4(pc, 0.0f);
        g.prev_edge_u = glm::vec4(peu, 0.0f);
        g.prev_edge_v = glm::vec4(pev, 0.0f);
        g.radiance = glm::vec4(l.radiance, 0.0f);
        g.vpls = glm::uvec4(first, counts[li], 0u, 0u);
        first += counts[li];
        d.lights.push_back(g);
    }
    return d;
}

}  // namespace vgb
