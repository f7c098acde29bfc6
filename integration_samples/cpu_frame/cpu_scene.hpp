// cpu_scene.hpp - a small synthetic scene rendered with the pdfsim stages on the CPU, and a
// brute-force reference to measure them against. Header only (target pdfsim_cpu_scene).
//
// What it is for: end-to-end checks of the method (tests/end_to_end) and the demo
// (pdfsim_cpu_frame). It reads top to bottom:
//   1. the scene: a floor with a dark glossy rug (a material edge), a raised glossy step (depth
//      and normal edges), a sphere resting just above the floor (the occluder of the contact
//      shadow), three one-sided quad area lights;
//      an orthographic camera looking down at an angle, so the step's sides are visible;
//   2. the G-buffer (one primary hit per pixel centre) and the brute-force reference
//      (double precision, dense deterministic quadrature over every light, with visibility);
//   3. the engine bridge (shaders_include/pdfsim/bridge.h) implemented in this namespace;
//   4. the frame driver run_frames(): initial -> temporal -> spatial -> shading, per frame,
//      with the per-pixel state stored packed between passes, as a GPU would;
//   5. error metrics and image writers (PFM, PPM; no extra dependencies).
//
// Definitions used throughout (also in README.md beside this file):
//   - light sample y = (light_id, uv): light index and a position on its quad, uv in [0, 1]^2;
//   - source pdf: choose a light with probability proportional to its power (luminance of Le
//     times area), then a uniform point on it; area measure (1 / m^2);
//   - f(y) = BRDF * Le * G * V (RGB), G = cos_surface cos_light / d^2 (area measure);
//   - target p^(y) = luminance(BRDF * Le * G): f without visibility, area measure;
//   - "1 rpp" shading: L = f(y) W with V taken as 1 (visibility reuse is trusted);
//     "2 rpp" shading: one more shadow ray for the final sample (the second ray per pixel).
//     The reservoirs do not depend on the shading ray (no write-back), so one run produces both
//     images; the rays each stage really traced are counted (RunResult::stage_rays_per_pixel).
#ifndef PDFSIM_CPU_SCENE_HPP
#define PDFSIM_CPU_SCENE_HPP

#include <pdfsim/pdfsim.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pdfsim_cpu_scene {
using namespace pdfsim;

// ===========================================================================================
// 1. Scene
// ===========================================================================================
template <class T>
using Vec3 = glm::vec<3, T, glm::defaultp>;

// OBJECT_RUG is a region of the floor with another material: no geometric edge, only a material
// edge (what the material and Lin heuristics see and the geometric test does not).
enum ObjectId : int { OBJECT_NONE = -1, OBJECT_FLOOR = 0, OBJECT_STEP = 1, OBJECT_OCCLUDER = 2, OBJECT_RUG = 3 };
constexpr int kObjectCount = 4;

// Lambertian plus an optional normalized Blinn-Phong lobe:
// f = albedo / pi + specular (e + 8) / (8 pi) max(0, n.h)^e, zero below either horizon.
struct Material
{
    glm::dvec3 albedo;
    double roughness;   // linear roughness, reported to the heuristics
    double specular;    // weight of the glossy lobe (0 = diffuse)
    double exponent;    // Blinn-Phong exponent e = 2 / roughness^4 - 2
};

// A one-sided parallelogram light emitting Le on the side of cross(edge_u, edge_v).
template <class T>
struct QuadLightT
{
    Vec3<T> corner, edge_u, edge_v, normal, radiance;
    T area;
    T select_prob;  // probability of choosing this light (proportional to power)
};

template <class T>
struct GeometryT
{
    Vec3<T> step_min, step_max;  // axis-aligned box standing on the floor
    Vec3<T> sphere_center;
    T sphere_radius;
};

struct Scene
{
    int width = 0, height = 0;
    GeometryT<double> geo_d;
    GeometryT<float> geo_f;
    std::vector<QuadLightT<double>> lights_d;
    std::vector<QuadLightT<float>> lights_f;
    Material materials[kObjectCount];
    glm::dvec2 rug_min, rug_max;  // the rug's rectangle on the floor (x, y)
    // Orthographic camera: ray origin = plane_center + sx right + sy up, direction view_dir.
    glm::dvec3 view_dir, cam_right, cam_up, plane_center;
    double extent = 0.0;   // width and height of the view, scene units (orthographic camera)
    // 0: the orthographic camera above (the default). > 0: a pinhole camera at plane_center
    // looking along view_dir, with this tangent of half the horizontal field of view (for camera
    // motion tests: moving forward then changes the image, not only the depths).
    double tan_half_fov = 0.0;
    double contact_radius = 0.0;  // floor distance from the contact point counted as "near"
    glm::dvec3 contact_point;     // the floor point under the sphere
};

inline Material make_material(glm::dvec3 albedo, double roughness, double specular)
{
    Material m;
    m.albedo = albedo;
    m.roughness = roughness;
    m.specular = specular;
    m.exponent = specular > 0.0 ? 2.0 / std::pow(roughness, 4.0) - 2.0 : 0.0;
    return m;
}

inline double luminance_d(glm::dvec3 c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// The scene, for an image of width x height pixels (the geometry does not depend on the size).
inline Scene make_scene(int width, int height)
{
    Scene s;
    s.width = width;
    s.height = height;
    s.geo_d.step_min = glm::dvec3(0.35, -1.55, 0.0);
    s.geo_d.step_max = glm::dvec3(1.45, -0.35, 0.9);
    s.geo_d.sphere_radius = 0.36;
    s.geo_d.sphere_center = glm::dvec3(-0.55, -0.3, 0.36 + 0.015);
    s.geo_f.step_min = glm::vec3(s.geo_d.step_min);
    s.geo_f.step_max = glm::vec3(s.geo_d.step_max);
    s.geo_f.sphere_center = glm::vec3(s.geo_d.sphere_center);
    s.geo_f.sphere_radius = float(s.geo_d.sphere_radius);
    s.contact_point = glm::dvec3(s.geo_d.sphere_center.x, s.geo_d.sphere_center.y, 0.0);
    s.contact_radius = 2.2 * s.geo_d.sphere_radius;

    s.materials[OBJECT_FLOOR] = make_material(glm::dvec3(0.62, 0.60, 0.56), 0.9, 0.0);
    s.materials[OBJECT_STEP] = make_material(glm::dvec3(0.30, 0.42, 0.62), 0.4, 0.3);  // glossy
    s.materials[OBJECT_OCCLUDER] = make_material(glm::dvec3(0.70, 0.32, 0.25), 0.9, 0.0);
    s.materials[OBJECT_RUG] = make_material(glm::dvec3(0.26, 0.12, 0.10), 0.18, 0.2);  // dark, glossy
    s.rug_min = glm::dvec2(-1.95, -0.9);
    s.rug_max = glm::dvec2(-1.25, 1.1);

    struct L
    {
        glm::dvec3 center;
        double size;
        glm::dvec3 radiance;
    };
    // Facing straight down; behind the sphere as seen from the camera, so the shadows fall
    // towards it.
    const L ls[3] = {
        {glm::dvec3(0.25, 1.25, 2.4), 0.40, glm::dvec3(60.0, 44.0, 28.0)},
        {glm::dvec3(0.95, 0.35, 2.0), 0.30, glm::dvec3(22.0, 32.0, 60.0)},
        {glm::dvec3(-1.45, 1.35, 2.6), 0.50, glm::dvec3(30.0, 30.0, 30.0)},
    };
    double power_sum = 0.0;
    for (const L& l : ls)
    {
        QuadLightT<double> q;
        // cross(edge_u, edge_v) = cross(+y, +x) = -z: the light faces down.
        q.edge_u = glm::dvec3(0.0, l.size, 0.0);
        q.edge_v = glm::dvec3(l.size, 0.0, 0.0);
        q.corner = l.center - 0.5 * q.edge_u - 0.5 * q.edge_v;
        q.normal = glm::normalize(glm::cross(q.edge_u, q.edge_v));
        q.area = l.size * l.size;
        q.radiance = l.radiance;
        q.select_prob = luminance_d(l.radiance) * q.area;
        power_sum += q.select_prob;
        s.lights_d.push_back(q);
    }
    for (QuadLightT<double>& q : s.lights_d)
    {
        q.select_prob /= power_sum;
        QuadLightT<float> f;
        f.corner = glm::vec3(q.corner);
        f.edge_u = glm::vec3(q.edge_u);
        f.edge_v = glm::vec3(q.edge_v);
        f.normal = glm::vec3(q.normal);
        f.radiance = glm::vec3(q.radiance);
        f.area = float(q.area);
        f.select_prob = float(q.select_prob);
        s.lights_f.push_back(f);
    }

    // The camera looks down and towards +x +y, about 34 degrees from the vertical.
    glm::dvec3 to_camera = glm::normalize(glm::dvec3(-0.3, -0.55, 1.0));
    s.view_dir = -to_camera;
    s.cam_right = glm::normalize(glm::cross(s.view_dir, glm::dvec3(0.0, 0.0, 1.0)));
    s.cam_up = glm::cross(s.cam_right, s.view_dir);
    s.plane_center = glm::dvec3(0.05, -0.25, 0.3) + 4.0 * to_camera;
    s.extent = 3.6;
    return s;
}

// ---- ray tests, templated on the scalar type (float per frame, double for the reference) ----

// Nearest t in (t_min, t_max) where o + t d hits the sphere; returns false when none.
template <class T>
bool intersect_sphere(Vec3<T> o, Vec3<T> d, Vec3<T> c, T r, T t_min, T t_max, T& t_hit)
{
    Vec3<T> oc = o - c;
    T a = glm::dot(d, d);
    T b = glm::dot(oc, d);
    T cc = glm::dot(oc, oc) - r * r;
    T disc = b * b - a * cc;
    if (!(disc >= T(0)) || !(a > T(0))) return false;
    T sq = std::sqrt(disc);
    T t0 = (-b - sq) / a;
    T t1 = (-b + sq) / a;
    if (t0 > t_min && t0 < t_max)
    {
        t_hit = t0;
        return true;
    }
    if (t1 > t_min && t1 < t_max)
    {
        t_hit = t1;
        return true;
    }
    return false;
}

// Slab test against an axis-aligned box; writes the entry t and the entry face's normal.
template <class T>
bool intersect_box(Vec3<T> o, Vec3<T> d, Vec3<T> lo, Vec3<T> hi, T t_min, T t_max, T& t_hit, Vec3<T>& normal)
{
    T t0 = t_min, t1 = t_max;
    int axis = -1;
    T sign = T(0);
    for (int i = 0; i < 3; ++i)
    {
        if (d[i] == T(0))
        {
            if (o[i] < lo[i] || o[i] > hi[i]) return false;
            continue;
        }
        T inv = T(1) / d[i];
        T ta = (lo[i] - o[i]) * inv;
        T tb = (hi[i] - o[i]) * inv;
        T s = T(-1);
        if (ta > tb)
        {
            std::swap(ta, tb);
            s = T(1);
        }
        if (ta > t0)
        {
            t0 = ta;
            axis = i;
            sign = s;
        }
        if (tb < t1) t1 = tb;
        if (t0 > t1) return false;
    }
    if (axis < 0) return false;  // started inside (or behind t_min): not an entry
    t_hit = t0;
    normal = Vec3<T>(T(0));
    normal[axis] = sign;
    return true;
}

// True when the open segment from p to q is blocked by the step or the sphere (the floor and the
// one-sided lights never block a segment between a surface and a light above it).
template <class T>
bool segment_occluded(const GeometryT<T>& g, Vec3<T> p, Vec3<T> q)
{
    Vec3<T> d = q - p;
    const T t_max = T(1) - T(1e-4);
    T t;
    Vec3<T> n;
    if (intersect_sphere(p, d, g.sphere_center, g.sphere_radius, T(0), t_max, t)) return true;
    if (intersect_box(p, d, g.step_min, g.step_max, T(0), t_max, t, n)) return true;
    return false;
}

template <class T>
Vec3<T> light_point(const QuadLightT<T>& l, T u, T v)
{
    return l.corner + l.edge_u * u + l.edge_v * v;
}

// BRDF times cos_surface for unit wi, wo, n; zero below either horizon.
template <class T>
Vec3<T> brdf_cos(const Vec3<T>& albedo, T specular, T exponent, Vec3<T> n, Vec3<T> wo, Vec3<T> wi)
{
    T cos_i = glm::dot(n, wi);
    T cos_o = glm::dot(n, wo);
    if (!(cos_i > T(0)) || !(cos_o > T(0))) return Vec3<T>(T(0));
    const T inv_pi = T(0.318309886183790671538);
    Vec3<T> f = albedo * inv_pi;
    if (specular > T(0))
    {
        Vec3<T> h = glm::normalize(wi + wo);
        T nh = std::max(glm::dot(n, h), T(0));
        f += Vec3<T>(specular * (exponent + T(8)) * (inv_pi / T(8)) * std::pow(nh, exponent));
    }
    return f * cos_i;
}

// BRDF * Le * cos_s * cos_l / d^2 (area measure) from a surface to point q on light l, no
// visibility. Zero behind the light.
template <class T>
Vec3<T> unshadowed_contribution(const Vec3<T>& albedo, T specular, T exponent, Vec3<T> p, Vec3<T> n, Vec3<T> wo,
                                const QuadLightT<T>& l, Vec3<T> q)
{
    Vec3<T> v = q - p;
    T d2 = glm::dot(v, v);
    if (!(d2 > T(0))) return Vec3<T>(T(0));
    T inv_d = T(1) / std::sqrt(d2);
    Vec3<T> wi = v * inv_d;
    T cos_l = -glm::dot(l.normal, wi);
    if (!(cos_l > T(0))) return Vec3<T>(T(0));
    return brdf_cos(albedo, specular, exponent, n, wo, wi) * l.radiance * (cos_l / d2);
}

// ===========================================================================================
// 2. G-buffer and brute-force reference
// ===========================================================================================

// The engine's surface record (what pdfsim_bridge_load_surface returns).
struct PdfsimBridgeSurface
{
    glm::vec3 position;
    glm::vec3 normal;      // unit
    glm::vec3 to_camera;   // unit, wo
    glm::vec3 albedo;
    float roughness;
    float specular;
    float exponent;
    float linear_depth;    // along the view direction from the camera plane
    int object;            // ObjectId
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1

struct GBuffer
{
    int width = 0, height = 0;
    std::vector<PdfsimBridgeSurface> surfaces;
    std::vector<std::uint8_t> valid;     // 1 where a primary ray hit something
    std::vector<glm::dvec3> position_d;  // double-precision hit points (reference)
    std::vector<glm::dvec3> normal_d;
    // pdfsim_bridge_motion_vector per pixel (bridge.h's convention): previous image position
    // minus this pixel's centre, in pixels, and previous linear depth minus this one. Zero when
    // built without a previous camera; NaN where the point was behind the previous camera.
    std::vector<glm::vec3> motion;
};

// Primary hit through pixel (x, y) centre; object OBJECT_NONE when the ray hits nothing.
// The camera ray through the continuous image position (px, py) (pixel units, pixel centres at
// +0.5): origin o and direction d with dot(d, view_dir) = 1, so the ray parameter t of a hit is
// its linear depth (distance from the camera plane along view_dir).
inline void camera_ray(const Scene& s, double px, double py, glm::dvec3& o, glm::dvec3& d)
{
    const double aspect = double(s.height) / double(s.width);
    if (s.tan_half_fov > 0.0)
    {
        double a = (2.0 * px / s.width - 1.0) * s.tan_half_fov;
        double b = (1.0 - 2.0 * py / s.height) * s.tan_half_fov * aspect;
        o = s.plane_center;
        d = s.view_dir + a * s.cam_right + b * s.cam_up;
        return;
    }
    double sx = (px / s.width - 0.5) * s.extent;
    double sy = (0.5 - py / s.height) * s.extent * aspect;
    o = s.plane_center + sx * s.cam_right + sy * s.cam_up;
    d = s.view_dir;
}

// Where the camera of `s` sees world point q: continuous image position (pixel centres at +0.5)
// and linear depth. False when q is not in front of the camera. The inverse of camera_ray.
inline bool project_to_image(const Scene& s, glm::dvec3 q, glm::dvec2& image_pos, double& depth)
{
    const double aspect = double(s.height) / double(s.width);
    glm::dvec3 rel = q - s.plane_center;
    depth = glm::dot(rel, s.view_dir);
    double sx = glm::dot(rel, s.cam_right), sy = glm::dot(rel, s.cam_up);
    if (s.tan_half_fov > 0.0)
    {
        if (!(depth > 0.0)) return false;
        image_pos.x = (sx / depth / s.tan_half_fov + 1.0) * 0.5 * s.width;
        image_pos.y = (1.0 - sy / depth / (s.tan_half_fov * aspect)) * 0.5 * s.height;
        return true;
    }
    image_pos.x = (sx / s.extent + 0.5) * s.width;
    image_pos.y = (0.5 - sy / (s.extent * aspect)) * s.height;
    return true;
}

// Nearest hit along the camera ray through the continuous image position (px, py).
inline bool primary_hit_at(const Scene& s, double px, double py, glm::dvec3& pos, glm::dvec3& normal, double& depth, int& object)
{
    glm::dvec3 o, d;
    camera_ray(s, px, py, o, d);
    double best = std::numeric_limits<double>::infinity();
    object = OBJECT_NONE;
    if (d.z < 0.0)
    {
        double t = -o.z / d.z;
        if (t > 0.0)
        {
            best = t;
            glm::dvec3 q = o + t * d;
            const bool rug = q.x >= s.rug_min.x && q.x <= s.rug_max.x && q.y >= s.rug_min.y && q.y <= s.rug_max.y;
            object = rug ? OBJECT_RUG : OBJECT_FLOOR;
            normal = glm::dvec3(0.0, 0.0, 1.0);
        }
    }
    double t;
    glm::dvec3 n;
    if (intersect_box(o, d, s.geo_d.step_min, s.geo_d.step_max, 0.0, best, t, n))
    {
        best = t;
        object = OBJECT_STEP;
        normal = n;
    }
    if (intersect_sphere(o, d, s.geo_d.sphere_center, s.geo_d.sphere_radius, 0.0, best, t))
    {
        best = t;
        object = OBJECT_OCCLUDER;
        normal = glm::normalize(o + t * d - s.geo_d.sphere_center);
    }
    if (object == OBJECT_NONE) return false;
    pos = o + best * d;
    depth = best;
    return true;
}
inline bool primary_hit(const Scene& s, int x, int y, glm::dvec3& pos, glm::dvec3& normal, double& depth, int& object)
{
    return primary_hit_at(s, x + 0.5, y + 0.5, pos, normal, depth, object);
}

// The scene seen from a camera moved by `offset` (world space, scene units): same geometry and
// lights, the camera's origin (orthographic: the image plane's centre) shifted.
inline Scene moved_camera(const Scene& s, glm::dvec3 offset)
{
    Scene m = s;
    m.plane_center += offset;
    return m;
}

// The G-buffer of `s`; with `previous` (the previous frame's camera over the same static
// geometry) also the motion vectors, by projecting each hit point into that camera.
inline GBuffer build_gbuffer(const Scene& s, const Scene* previous = nullptr)
{
    GBuffer g;
    g.width = s.width;
    g.height = s.height;
    const std::size_t n = std::size_t(s.width) * std::size_t(s.height);
    g.surfaces.resize(n);
    g.valid.assign(n, 0);
    g.position_d.assign(n, glm::dvec3(0.0));
    g.normal_d.assign(n, glm::dvec3(0.0, 0.0, 1.0));
    g.motion.assign(n, glm::vec3(0.0f));
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x)
        {
            std::size_t i = std::size_t(y) * std::size_t(s.width) + std::size_t(x);
            glm::dvec3 pos, nrm;
            double depth;
            int obj;
            if (!primary_hit(s, x, y, pos, nrm, depth, obj)) continue;
            const Material& m = s.materials[obj];
            PdfsimBridgeSurface& b = g.surfaces[i];
            b.position = glm::vec3(pos);
            b.normal = glm::vec3(nrm);
            glm::dvec3 ray_o, ray_d;
            camera_ray(s, x + 0.5, y + 0.5, ray_o, ray_d);
            b.to_camera = glm::vec3(-glm::normalize(ray_d));
            b.albedo = glm::vec3(m.albedo);
            b.roughness = float(m.roughness);
            b.specular = float(m.specular);
            b.exponent = float(m.exponent);
            b.linear_depth = float(depth);
            b.object = obj;
            g.valid[i] = 1;
            g.position_d[i] = pos;
            g.normal_d[i] = nrm;
            glm::dvec2 prev_pos;
            double prev_depth;
            if (previous && project_to_image(*previous, pos, prev_pos, prev_depth))
                g.motion[i] = glm::vec3(glm::dvec3(prev_pos.x - (x + 0.5), prev_pos.y - (y + 0.5), prev_depth - depth));
            else if (previous)
                g.motion[i] = glm::vec3(std::numeric_limits<float>::quiet_NaN());
        }
    return g;
}

// Offset of shadow-ray origins along the normal, scene units.
constexpr double kShadowOffset = 2e-4;

// Exact direct lighting per pixel by an n x n midpoint rule over every light (double).
struct Reference
{
    int width = 0, height = 0;
    int quadrature = 0;                  // points per light side
    std::vector<glm::dvec3> radiance;    // with visibility (the ground truth)
    std::vector<glm::dvec3> unshadowed;  // without visibility
    std::vector<std::uint8_t> all_mask;      // valid pixels
    std::vector<std::uint8_t> contact_mask;  // floor pixels in the sphere's shadow near the contact
    std::size_t all_count = 0, contact_count = 0;
    // Per pixel and light (index pixel * lights + light): luminance of that light's contribution
    // with and without visibility, so tests can tell which pixels each light reaches (the ratio is
    // the light's visible fraction there).
    std::size_t lights = 0;
    std::vector<double> light_lit, light_unshadowed;
};

// Contact-shadow mask: floor pixels within scene.contact_radius of the contact point whose
// reference radiance is below half of the unshadowed radiance (luminance).
inline Reference compute_reference(const Scene& s, const GBuffer& g, int quadrature = 48)
{
    Reference r;
    r.width = s.width;
    r.height = s.height;
    r.quadrature = quadrature;
    const std::size_t n = g.surfaces.size();
    r.radiance.assign(n, glm::dvec3(0.0));
    r.unshadowed.assign(n, glm::dvec3(0.0));
    r.all_mask.assign(n, 0);
    r.contact_mask.assign(n, 0);
    r.lights = s.lights_d.size();
    r.light_lit.assign(n * r.lights, 0.0);
    r.light_unshadowed.assign(n * r.lights, 0.0);
    for (std::size_t i = 0; i < n; ++i)
    {
        if (!g.valid[i]) continue;
        glm::dvec3 ray_o, ray_d;  // towards the camera: -view_dir (orthographic) or per pixel (pinhole)
        camera_ray(s, double(i % std::size_t(s.width)) + 0.5, double(i / std::size_t(s.width)) + 0.5, ray_o, ray_d);
        const glm::dvec3 wo = -glm::normalize(ray_d);
        r.all_mask[i] = 1;
        ++r.all_count;
        const int obj = g.surfaces[i].object;
        const Material& m = s.materials[obj];
        const glm::dvec3 p = g.position_d[i];
        const glm::dvec3 nrm = g.normal_d[i];
        const glm::dvec3 p_off = p + nrm * kShadowOffset;
        glm::dvec3 lit(0.0), unlit(0.0);
        for (std::size_t li = 0; li < s.lights_d.size(); ++li)
        {
            const QuadLightT<double>& l = s.lights_d[li];
            const double w = l.area / double(quadrature * quadrature);
            glm::dvec3 lit_l(0.0), unlit_l(0.0);
            for (int a = 0; a < quadrature; ++a)
                for (int b = 0; b < quadrature; ++b)
                {
                    glm::dvec3 q = light_point(l, (a + 0.5) / quadrature, (b + 0.5) / quadrature);
                    glm::dvec3 c = unshadowed_contribution(m.albedo, m.specular, m.exponent, p, nrm, wo, l, q) * w;
                    if (c.x == 0.0 && c.y == 0.0 && c.z == 0.0) continue;
                    unlit_l += c;
                    if (!segment_occluded(s.geo_d, p_off, q)) lit_l += c;
                }
            lit += lit_l;
            unlit += unlit_l;
            r.light_lit[i * r.lights + li] = luminance_d(lit_l);
            r.light_unshadowed[i * r.lights + li] = luminance_d(unlit_l);
        }
        r.radiance[i] = lit;
        r.unshadowed[i] = unlit;
        glm::dvec2 dxy(p.x - s.contact_point.x, p.y - s.contact_point.y);
        if (obj == OBJECT_FLOOR && glm::length(dxy) < s.contact_radius && luminance_d(lit) < 0.5 * luminance_d(unlit))
        {
            r.contact_mask[i] = 1;
            ++r.contact_count;
        }
    }
    return r;
}

// ===========================================================================================
// 3. The engine bridge (contracts in shaders_include/pdfsim/bridge.h)
// ===========================================================================================

// What the bridge reads: set by run_frames() around each pass. One per thread.
struct BridgeState
{
    const Scene* scene = nullptr;
    const GBuffer* gbuffer = nullptr;
    const std::vector<PdfsimPackedReservoir>* reservoirs = nullptr;  // spatial inputs (temporal outputs)
    const std::vector<PdfsimLobeState>* lobes = nullptr;  // as stored (store_lobe)
    std::uint64_t shadow_rays = 0;      // rays traced through pdfsim_bridge_visible
    std::uint64_t correction_rays = 0;  // rays traced through pdfsim_bridge_visible_conservative (bias correction)
    // The previous frame, read by the temporal pass: its G-buffer (null: the camera did not move,
    // the previous G-buffer is `gbuffer`), its final reservoirs and its lobe states (null: none).
    const GBuffer* previous_gbuffer = nullptr;
    const std::vector<PdfsimPackedReservoir>* history = nullptr;
    const std::vector<PdfsimLobeState>* history_lobes = nullptr;
    std::uint64_t previous_surface_loads = 0;  // pdfsim_bridge_load_surface(.., true, ..) calls
};
inline BridgeState& bridge_state()
{
    static thread_local BridgeState state;
    return state;
}

inline bool bridge_pixel_index(pdfsim_int2 pixel, std::size_t& index, bool previous_frame = false)
{
    const BridgeState& st = bridge_state();
    const GBuffer* g = previous_frame && st.previous_gbuffer ? st.previous_gbuffer : st.gbuffer;
    if (!g) return false;
    if (pixel.x < 0 || pixel.y < 0 || pixel.x >= g->width || pixel.y >= g->height) return false;
    index = std::size_t(pixel.y) * std::size_t(g->width) + std::size_t(pixel.x);
    return g->valid[index] != 0;
}

// The current or the previous frame's G-buffer (the same one while the camera stands still).
inline pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool previous_frame, PdfsimBridgeSurface& surface)
{
    BridgeState& st = bridge_state();
    if (previous_frame) ++st.previous_surface_loads;
    std::size_t i;
    if (!bridge_pixel_index(pixel, i, previous_frame)) return false;
    surface = (previous_frame && st.previous_gbuffer ? st.previous_gbuffer : st.gbuffer)->surfaces[i];
    return true;
}

inline PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface surface)
{
    PdfsimSurfaceInfo info;
    info.normal = surface.normal;
    info.linear_depth = surface.linear_depth;
    info.roughness = surface.roughness;
    info.albedo_luminance = pdfsim_luminance(surface.albedo);
    return info;
}

// Power-proportional light choice with u.x, then a uniform point with (u.y, u.z).
inline pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface surface, pdfsim_float3 u, pdfsim_uint& light_id,
                                              pdfsim_float2& light_uv, pdfsim_float& source_pdf)
{
    (void)surface;
    const std::vector<QuadLightT<float>>& lights = bridge_state().scene->lights_f;
    if (lights.empty()) return false;
    std::size_t k = 0;
    float acc = 0.0f;
    for (; k + 1 < lights.size(); ++k)
    {
        acc += lights[k].select_prob;
        if (u.x < acc) break;
    }
    light_id = pdfsim_uint(k);
    light_uv = pdfsim_float2(u.y, u.z);
    source_pdf = lights[k].select_prob / lights[k].area;
    return true;
}

// f(y) without visibility, RGB (shared by the target and the shading).
inline glm::vec3 sample_contribution(const PdfsimBridgeSurface& s, pdfsim_uint light_id, pdfsim_float2 uv)
{
    const std::vector<QuadLightT<float>>& lights = bridge_state().scene->lights_f;
    if (light_id >= lights.size()) return glm::vec3(0.0f);
    const QuadLightT<float>& l = lights[light_id];
    glm::vec3 q = light_point(l, uv.x, uv.y);
    return unshadowed_contribution(s.albedo, s.specular, s.exponent, s.position, s.normal, s.to_camera, l, q);
}

inline pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                         pdfsim_bool previous_frame)
{
    (void)previous_frame;  // static lights
    return pdfsim_luminance(sample_contribution(surface, light_id, light_uv));
}

inline pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                                 pdfsim_bool previous_frame)
{
    (void)previous_frame;
    const std::vector<QuadLightT<float>>& lights = bridge_state().scene->lights_f;
    if (light_id >= lights.size()) return pdfsim_float3(0.0f);
    return light_point(lights[light_id], light_uv.x, light_uv.y) - surface.position;
}

// Shadow ray for a surface and a light sample, without the ray counter (shading uses it too).
inline bool trace_visible(const PdfsimBridgeSurface& surface, pdfsim_uint light_id, pdfsim_float2 uv)
{
    const Scene& s = *bridge_state().scene;
    if (light_id >= s.lights_f.size()) return false;
    glm::vec3 q = light_point(s.lights_f[light_id], uv.x, uv.y);
    glm::vec3 p = surface.position + surface.normal * float(kShadowOffset);
    return !segment_occluded(s.geo_f, p, q);
}

inline pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv)
{
    ++bridge_state().shadow_rays;
    return trace_visible(surface, light_id, light_uv);
}

// The conservative test of the bias correction: here the exact one (analytic, static scene: the
// previous frame's geometry is this frame's).
inline pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                                      pdfsim_bool previous_frame)
{
    (void)previous_frame;
    ++bridge_state().correction_rays;
    return trace_visible(surface, light_id, light_uv);
}

inline pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2 pixel, PdfsimReservoir& reservoir)
{
    std::size_t i;
    if (!bridge_pixel_index(pixel, i) || !bridge_state().reservoirs) return false;
    reservoir = pdfsim_reservoir_unpack((*bridge_state().reservoirs)[i]);
    return true;
}

inline pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2 pixel, PdfsimLobeState& lobe)
{
    std::size_t i;
    if (!bridge_pixel_index(pixel, i) || !bridge_state().lobes) return false;
    lobe = (*bridge_state().lobes)[i];
    return true;
}

// The G-buffer's motion vector (bridge.h: previous minus current image position in pixels, and
// previous minus current linear depth); zero for a static camera.
inline pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2 pixel, PdfsimBridgeSurface surface)
{
    (void)surface;
    const GBuffer* g = bridge_state().gbuffer;
    std::size_t i;
    if (!g || g->motion.empty() || !bridge_pixel_index(pixel, i)) return pdfsim_float3(0.0f);
    return g->motion[i];
}

// The previous frame's final reservoir and lobe state at a previous-frame pixel.
inline pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2 pixel, PdfsimReservoir& reservoir, PdfsimLobeState& lobe)
{
    const BridgeState& st = bridge_state();
    reservoir = pdfsim_reservoir_empty();
    lobe = pdfsim_lobe_state_reset();
    std::size_t i;
    if (!st.history || !st.history_lobes || !bridge_pixel_index(pixel, i, true)) return false;
    reservoir = pdfsim_reservoir_unpack((*st.history)[i]);
    lobe = (*st.history_lobes)[i];
    return true;
}

}  // namespace pdfsim_cpu_scene

// The stages, compiled inside this namespace against the bridge above.
namespace pdfsim_cpu_scene {
#include <pdfsim/stages.hpp>
}  // namespace pdfsim_cpu_scene

namespace pdfsim_cpu_scene {

// ===========================================================================================
// 4. Error metrics (used by the driver)
// ===========================================================================================
struct ErrorMetrics
{
    double mae = 0.0;    // mean absolute error over pixels and RGB channels
    double rel = 0.0;    // relative error: sum |e - r| / sum r (pixels and channels)
    double smape = 0.0;  // mean over pixels and channels of 2 |e - r| / (|e| + |r|) (0 when both 0)
    double bias = 0.0;   // (sum e - sum r) / sum r, luminance: the signed darkening / brightening
};

inline ErrorMetrics compute_errors(const std::vector<glm::vec3>& image, const Reference& ref,
                                   const std::vector<std::uint8_t>& mask)
{
    ErrorMetrics m;
    double abs_sum = 0.0, ref_sum = 0.0, smape_sum = 0.0, lum_e = 0.0, lum_r = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < image.size() && i < mask.size(); ++i)
    {
        if (!mask[i]) continue;
        ++count;
        for (int c = 0; c < 3; ++c)
        {
            double e = double(image[i][c]);
            double r = ref.radiance[i][c];
            double d = std::abs(e - r);
            abs_sum += d;
            ref_sum += std::abs(r);
            double den = std::abs(e) + std::abs(r);
            smape_sum += den > 0.0 ? 2.0 * d / den : 0.0;
        }
        lum_e += luminance_d(glm::dvec3(image[i]));
        lum_r += luminance_d(ref.radiance[i]);
    }
    if (count == 0) return m;
    m.mae = abs_sum / double(3 * count);
    m.rel = ref_sum > 0.0 ? abs_sum / ref_sum : 0.0;
    m.smape = smape_sum / double(3 * count);
    m.bias = lum_r > 0.0 ? (lum_e - lum_r) / lum_r : 0.0;
    return m;
}

inline void accumulate(ErrorMetrics& acc, const ErrorMetrics& m, double scale)
{
    acc.mae += m.mae * scale;
    acc.rel += m.rel * scale;
    acc.smape += m.smape * scale;
    acc.bias += m.bias * scale;
}

// ===========================================================================================
// 5. The frame driver
// ===========================================================================================
inline PdfsimParams scene_default_params(int width)
{
    PdfsimParams p = pdfsim_params_default();
    // The RTXDI radius (30 px) is for 1080p; this scene keeps the same proportion of the view
    // at any size: 1/8 of the width (8 px at 64 x 64).
    p.spatial_radius = std::max(2.0f, float(width) / 8.0f);
    return p;
}

struct RunConfig
{
    PdfsimParams params = pdfsim_params_default();  // heuristic, normalization, visibility_reuse, ...
                                                    // (viewport and frame_index are set per frame)
    std::uint32_t frames = 16;
    std::uint32_t seed = 0;          // frame_index = seed * 65536 + frame: independent runs per seed
    bool temporal = true;            // false: no history (independent frames; lobes restart each frame)
    bool spatial = true;             // false: skip the spatial pass (the temporal output is final)
    bool shade_1rpp = true;          // L = f(y) W, visibility trusted
    bool shade_2rpp = true;          // L = f(y) V(y) W, one more shadow ray
    std::uint32_t stats_from_frame = 0;  // frames >= this feed the mean images and mean metrics
    // Experiment: the spatial pass compares the lobes of the previous frame (before this frame's
    // estimator sample was added) instead of the updated ones, so the acceptance weights do not
    // depend on this frame's candidates. The stored lobes are updated as usual.
    bool spatial_uses_previous_lobes = false;
    // Bytes per pixel of the stored lobe state: 4 (PdfsimPackedLobeState, the default), 8
    // (PdfsimPackedLobeState8) or 0 (the float state itself, unpacked; the talk stored 16 bytes).
    int lobe_bytes = 4;
    // Camera motion: frame f sees the scene from the camera moved by f * camera_step (world space,
    // scene units per frame; moved_camera). Every frame then has its own G-buffer with motion
    // vectors, and the temporal pass reprojects through them. `ref` describes frame 0's camera
    // only, so with motion the metrics are not meaningful. 0 (default): the static camera.
    glm::dvec3 camera_step{0.0};
};

// A lobe state as the lobe buffer holds it: the state after a round trip through the layout of
// cfg.lobe_bytes (so the bridge and the next frame read exactly what that layout keeps).
inline PdfsimLobeState store_lobe(const PdfsimLobeState& s, const RunConfig& cfg)
{
    if (cfg.lobe_bytes == 8) return pdfsim_lobe_state_unpack8(pdfsim_lobe_state_pack8(s));
    if (cfg.lobe_bytes == 0) return pdfsim_lobe_state_sanitize(s);
    return pdfsim_lobe_state_unpack(pdfsim_lobe_state_pack(s, cfg.params.vmf_alpha), cfg.params.vmf_alpha);
}

struct ShadedOutput
{
    std::vector<glm::vec3> last;        // the last frame's image
    std::vector<glm::dvec3> mean;       // mean over frames >= stats_from_frame
    ErrorMetrics all, contact;          // per-frame metrics averaged over frames >= stats_from_frame
    std::vector<double> frame_lum_all;      // per frame: mean luminance over the all-pixels mask
    std::vector<double> frame_lum_contact;  // per frame: mean luminance over the contact mask
};

struct RunResult
{
    ShadedOutput rpp1, rpp2;
    std::uint64_t nonfinite = 0;        // non-finite values met in any stage output or shading (cleaned to 0)
    double stage_rays_per_pixel = 0.0;  // rays the stages traced (visibility reuse, estimator), per pixel per frame
    double final_rays_per_pixel = 0.0;  // the 2 rpp shading rays, per pixel per frame
    double correction_rays_per_pixel = 0.0;  // bias-correction rays (pdfsim_bridge_visible_conservative), per pixel per frame
    std::uint64_t correction_rays_reported = 0;  // the same rays as the stages count them (temporal + spatial shadow_rays)
    double neighbors_used = 0.0;        // mean spatial neighbours with nonzero confidence per pixel
    double acceptance_mean = 0.0;       // mean acceptance weight per neighbour slot (off-screen slots count 0)
    double mean_lobe_sharpness = 0.0;   // over valid pixels at the last frame (unsmoothed)
    double seconds = 0.0;
    // The temporal pass per frame and pixel: 1 where it found no history (PdfsimTemporalResult::
    // disoccluded) at a valid pixel, and which previous-frame pixel it used ((-1, -1): none).
    std::vector<std::vector<std::uint8_t>> disoccluded;
    std::vector<std::vector<pdfsim_int2>> previous_pixel;
    std::vector<GBuffer> frame_gbuffers;  // with camera motion: each frame's G-buffer (motion vectors included)
    double previous_surface_loads_per_pixel = 0.0;  // previous-frame surfaces the temporal pass loaded, per pixel per frame
    // The lobe states the last frame's temporal pass wrote (as stored), per pixel: what its spatial
    // pass compared unless cfg.spatial_uses_previous_lobes.
    std::vector<PdfsimLobeState> final_lobes;
};

inline bool reservoir_finite(const PdfsimReservoir& r)
{
    return std::isfinite(r.W) && std::isfinite(r.M) && std::isfinite(r.target) && std::isfinite(r.weight_sum) &&
           std::isfinite(r.light_uv.x) && std::isfinite(r.light_uv.y) && r.W >= 0.0f && r.M >= 0.0f;
}
inline bool lobe_finite(const PdfsimLobeState& l)
{
    return std::isfinite(l.mean.x) && std::isfinite(l.mean.y) && std::isfinite(l.mean.z) && std::isfinite(l.weight) &&
           std::isfinite(l.count);
}

// Renders cfg.frames frames of the static scene (camera moving by cfg.camera_step per frame) and
// measures them against `ref` (may be null: no metrics). Per frame and pixel:
//   pass 1: pdfsim_initial_sampling -> pdfsim_temporal_resampling, which reprojects through the
//           bridge (motion vectors, the previous G-buffer, the last frame's final reservoirs and
//           lobe states); outputs stored packed;
//   pass 2: pdfsim_spatial_resampling (neighbours read pass 1's packed outputs through the
//           bridge) -> shading (1 rpp and/or 2 rpp); the final reservoir is stored packed as the
//           next frame's history.
inline RunResult run_frames(const Scene& scene, const GBuffer& static_gbuffer, const Reference* ref, const RunConfig& cfg)
{
    const int w = static_gbuffer.width, h = static_gbuffer.height;
    const std::size_t n = std::size_t(w) * std::size_t(h);
    const bool moving = cfg.camera_step != glm::dvec3(0.0);
    RunResult res;
    if (moving)
    {
        if (w != scene.width || h != scene.height)
            throw std::invalid_argument("run_frames: the G-buffer must match the scene's image size");
        res.frame_gbuffers.reserve(cfg.frames);
        for (std::uint32_t f = 0; f < cfg.frames; ++f)
        {
            const Scene now = moved_camera(scene, double(f) * cfg.camera_step);
            const Scene before = moved_camera(scene, double(f) * cfg.camera_step - cfg.camera_step);
            res.frame_gbuffers.push_back(build_gbuffer(now, f > 0 ? &before : nullptr));
        }
    }
    std::vector<PdfsimPackedReservoir> history(n), temporal_out(n), final_out(n);
    std::vector<PdfsimLobeState> lobe_history(n), lobe_out(n);  // as stored: store_lobe(state, cfg)
    const PdfsimReservoir empty = pdfsim_reservoir_empty();
    const PdfsimLobeState reset = pdfsim_lobe_state_reset();
    for (std::size_t i = 0; i < n; ++i)
    {
        history[i] = pdfsim_reservoir_pack(empty);
        lobe_history[i] = store_lobe(reset, cfg);
    }
    ShadedOutput* outs[2] = {&res.rpp1, &res.rpp2};
    const bool shade[2] = {cfg.shade_1rpp, cfg.shade_2rpp};
    for (int k = 0; k < 2; ++k)
    {
        if (!shade[k]) continue;
        outs[k]->last.assign(n, glm::vec3(0.0f));
        outs[k]->mean.assign(n, glm::dvec3(0.0));
    }
    BridgeState& st = bridge_state();
    const BridgeState saved = st;
    st.scene = &scene;
    st.gbuffer = &static_gbuffer;
    st.previous_surface_loads = 0;
    st.shadow_rays = 0;
    st.correction_rays = 0;
    std::uint64_t final_rays = 0, valid_pixel_frames = 0, visited = 0;
    double used_sum = 0.0, accept_sum = 0.0;
    std::uint32_t stats_frames = 0;
    std::vector<glm::vec3> frame_img[2];
    for (int k = 0; k < 2; ++k)
        if (shade[k]) frame_img[k].assign(n, glm::vec3(0.0f));

    const GBuffer* last_gbuffer = &static_gbuffer;
    for (std::uint32_t f = 0; f < cfg.frames; ++f)
    {
        const GBuffer& gbuffer = moving ? res.frame_gbuffers[f] : static_gbuffer;
        last_gbuffer = &gbuffer;
        st.gbuffer = &gbuffer;
        st.previous_gbuffer = moving && f > 0 ? &res.frame_gbuffers[f - 1] : nullptr;
        std::vector<std::uint8_t> dis_mask(n, 0);
        std::vector<pdfsim_int2> prev_px(n, pdfsim_int2(-1, -1));
        PdfsimParams p = cfg.params;
        p.frame_index = cfg.seed * 65536u + f;
        p.viewport_width = pdfsim_uint(w);
        p.viewport_height = pdfsim_uint(h);

        // ---- pass 1: initial sampling and temporal resampling
        st.reservoirs = nullptr;
        st.lobes = nullptr;
        st.history = &history;  // the last frame's final reservoirs and lobe states
        st.history_lobes = &lobe_history;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
            {
                const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
                if (!gbuffer.valid[i])
                {
                    temporal_out[i] = pdfsim_reservoir_pack(empty);
                    lobe_out[i] = store_lobe(reset, cfg);
                    continue;
                }
                ++valid_pixel_frames;
                const PdfsimBridgeSurface& surf = gbuffer.surfaces[i];
                const pdfsim_uint2 pixel{pdfsim_uint(x), pdfsim_uint(y)};
                PdfsimInitialResult ini = pdfsim_initial_sampling(surf, pixel, p);
                if (!reservoir_finite(ini.reservoir) || !std::isfinite(ini.estimator_weight)) ++res.nonfinite;
                PdfsimTemporalInput tin;
                tin.history_valid = cfg.temporal && f > 0;  // "no history" for the first frame
                tin.estimator_dir = ini.estimator_dir;
                tin.estimator_weight = ini.estimator_weight;
                PdfsimTemporalResult tr = pdfsim_temporal_resampling(ini.reservoir, surf, tin, pixel, p);
                dis_mask[i] = tr.disoccluded ? 1 : 0;
                prev_px[i] = tr.previous_pixel;
                if (!reservoir_finite(tr.reservoir) || !lobe_finite(tr.lobe)) ++res.nonfinite;
                res.correction_rays_reported += tr.shadow_rays;
                temporal_out[i] = pdfsim_reservoir_pack(tr.reservoir);
                lobe_out[i] = store_lobe(tr.lobe, cfg);
            }

        // ---- pass 2: spatial resampling and shading
        const std::vector<PdfsimLobeState>& spatial_lobes = cfg.spatial_uses_previous_lobes ? lobe_history : lobe_out;
        st.reservoirs = &temporal_out;
        st.lobes = &spatial_lobes;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
            {
                const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
                for (int k = 0; k < 2; ++k)
                    if (shade[k]) frame_img[k][i] = glm::vec3(0.0f);
                if (!gbuffer.valid[i])
                {
                    final_out[i] = pdfsim_reservoir_pack(empty);
                    continue;
                }
                const PdfsimBridgeSurface& surf = gbuffer.surfaces[i];
                const pdfsim_uint2 pixel{pdfsim_uint(x), pdfsim_uint(y)};
                PdfsimReservoir r = pdfsim_reservoir_unpack(temporal_out[i]);
                if (cfg.spatial)
                {
                    PdfsimLobeState lobe = spatial_lobes[i];
                    PdfsimSpatialResult sr = pdfsim_spatial_resampling(r, surf, lobe, pixel, p);
                    r = sr.reservoir;
                    used_sum += double(sr.neighbors_used);
                    accept_sum += double(sr.acceptance_sum);
                    res.correction_rays_reported += sr.shadow_rays;
                    visited += p.spatial_samples;
                }
                if (!reservoir_finite(r)) ++res.nonfinite;
                final_out[i] = pdfsim_reservoir_pack(r);
                if (!pdfsim_reservoir_has_sample(r)) continue;
                glm::vec3 c = sample_contribution(surf, r.light_id, r.light_uv) * r.W;
                if (!(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)))
                {
                    ++res.nonfinite;
                    continue;
                }
                if (shade[0]) frame_img[0][i] = c;
                if (shade[1])
                {
                    ++final_rays;
                    frame_img[1][i] = trace_visible(surf, r.light_id, r.light_uv) ? c : glm::vec3(0.0f);
                }
            }
        st.history = nullptr;
        st.history_lobes = nullptr;
        res.disoccluded.push_back(std::move(dis_mask));
        res.previous_pixel.push_back(std::move(prev_px));
        std::swap(history, final_out);
        std::swap(lobe_history, lobe_out);

        // ---- statistics
        const bool in_stats = f >= cfg.stats_from_frame;
        if (in_stats) ++stats_frames;
        for (int k = 0; k < 2; ++k)
        {
            if (!shade[k]) continue;
            ShadedOutput& o = *outs[k];
            if (ref)
            {
                double sa = 0.0, sc = 0.0;
                for (std::size_t i = 0; i < n; ++i)
                {
                    double l = luminance_d(glm::dvec3(frame_img[k][i]));
                    if (ref->all_mask[i]) sa += l;
                    if (ref->contact_mask[i]) sc += l;
                }
                o.frame_lum_all.push_back(ref->all_count ? sa / double(ref->all_count) : 0.0);
                o.frame_lum_contact.push_back(ref->contact_count ? sc / double(ref->contact_count) : 0.0);
            }
            if (!in_stats) continue;
            for (std::size_t i = 0; i < n; ++i) o.mean[i] += glm::dvec3(frame_img[k][i]);
            if (ref)
            {
                accumulate(o.all, compute_errors(frame_img[k], *ref, ref->all_mask), 1.0);
                accumulate(o.contact, compute_errors(frame_img[k], *ref, ref->contact_mask), 1.0);
            }
        }
    }
    for (int k = 0; k < 2; ++k)
    {
        if (!shade[k]) continue;
        ShadedOutput& o = *outs[k];
        o.last = frame_img[k];
        const double inv = stats_frames ? 1.0 / double(stats_frames) : 0.0;
        for (glm::dvec3& m : o.mean) m *= inv;
        ErrorMetrics a = o.all, c = o.contact;
        o.all = ErrorMetrics();
        o.contact = ErrorMetrics();
        accumulate(o.all, a, inv);
        accumulate(o.contact, c, inv);
    }
    double sharp = 0.0;
    std::size_t valid = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        if (!last_gbuffer->valid[i]) continue;
        ++valid;
        sharp += double(pdfsim_lobe_state_to_vmf(lobe_history[i]).sharpness);
    }
    res.mean_lobe_sharpness = valid ? sharp / double(valid) : 0.0;
    res.final_lobes = lobe_history;
    const double pf = valid_pixel_frames ? 1.0 / double(valid_pixel_frames) : 0.0;
    res.stage_rays_per_pixel = double(st.shadow_rays) * pf;
    res.final_rays_per_pixel = double(final_rays) * pf;
    res.previous_surface_loads_per_pixel = double(st.previous_surface_loads) * pf;
    res.correction_rays_per_pixel = double(st.correction_rays) * pf;
    res.neighbors_used = used_sum * pf;
    res.acceptance_mean = visited ? accept_sum / double(visited) : 0.0;
    st = saved;
    return res;
}

// ===========================================================================================
// 6. Images
// ===========================================================================================

// Replaces non-finite or negative values by 0; returns how many were replaced.
inline std::size_t clean_image(std::vector<glm::vec3>& img)
{
    std::size_t bad = 0;
    for (glm::vec3& v : img)
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(v[c]) || v[c] < 0.0f)
            {
                v[c] = 0.0f;
                ++bad;
            }
    return bad;
}

template <class V>
std::vector<glm::vec3> to_float_image(const std::vector<V>& img)
{
    std::vector<glm::vec3> out(img.size());
    for (std::size_t i = 0; i < img.size(); ++i) out[i] = glm::vec3(img[i]);
    return out;
}

// Little-endian PFM (scale -1), rows bottom to top as the format requires. The image is cleaned
// first (never a NaN in a file); `*cleaned` receives the count. Returns false on I/O error.
inline bool write_pfm(const std::string& path, std::vector<glm::vec3> img, int w, int h, std::size_t* cleaned = nullptr)
{
    std::size_t bad = clean_image(img);
    if (cleaned) *cleaned = bad;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    std::fprintf(f, "PF\n%d %d\n-1.0\n", w, h);
    bool ok = true;
    for (int y = h - 1; y >= 0 && ok; --y)
        ok = std::fwrite(&img[std::size_t(y) * std::size_t(w)], sizeof(float) * 3, std::size_t(w), f) == std::size_t(w);
    return std::fclose(f) == 0 && ok;
}

// 8-bit binary PPM: x * exposure, clamped, sRGB-encoded.
inline bool write_ppm(const std::string& path, std::vector<glm::vec3> img, int w, int h, float exposure,
                      std::size_t* cleaned = nullptr)
{
    std::size_t bad = clean_image(img);
    if (cleaned) *cleaned = bad;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    std::fprintf(f, "P6\n%d %d\n255\n", w, h);
    std::vector<unsigned char> row(std::size_t(w) * 3);
    bool ok = true;
    for (int y = 0; y < h && ok; ++y)
    {
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
            {
                float v = std::min(std::max(img[std::size_t(y) * std::size_t(w) + std::size_t(x)][c] * exposure, 0.0f), 1.0f);
                v = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
                row[std::size_t(x) * 3 + std::size_t(c)] = static_cast<unsigned char>(std::lround(v * 255.0f));
            }
        ok = std::fwrite(row.data(), 1, row.size(), f) == row.size();
    }
    return std::fclose(f) == 0 && ok;
}

// Exposure that maps the 98th percentile of the reference luminance to 0.9.
inline float reference_exposure(const Reference& ref)
{
    std::vector<double> l;
    for (std::size_t i = 0; i < ref.radiance.size(); ++i)
        if (ref.all_mask[i]) l.push_back(luminance_d(ref.radiance[i]));
    if (l.empty()) return 1.0f;
    std::size_t k = std::min(l.size() - 1, std::size_t(0.98 * double(l.size())));
    std::nth_element(l.begin(), l.begin() + std::ptrdiff_t(k), l.end());
    return l[k] > 0.0 ? float(0.9 / l[k]) : 1.0f;
}

// ---- names
inline const char* heuristic_name(pdfsim_uint h)
{
    switch (h)
    {
    case PDFSIM_HEURISTIC_NONE: return "none";
    case PDFSIM_HEURISTIC_GEOMETRIC: return "geometric";
    case PDFSIM_HEURISTIC_MATERIAL: return "material";
    case PDFSIM_HEURISTIC_LIN: return "lin";
    case PDFSIM_HEURISTIC_SIMILARITY: return "similarity";
    case PDFSIM_HEURISTIC_HYBRID: return "hybrid";
    default: return "?";
    }
}
inline bool parse_heuristic(const std::string& s, pdfsim_uint& h)
{
    for (pdfsim_uint k = 0; k <= PDFSIM_HEURISTIC_HYBRID; ++k)
        if (s == heuristic_name(k))
        {
            h = k;
            return true;
        }
    return false;
}
inline const char* normalization_name(pdfsim_uint m)
{
    switch (m)
    {
    case PDFSIM_NORMALIZATION_INV_M: return "inv_m";
    case PDFSIM_NORMALIZATION_PAIRWISE: return "pairwise";
    case PDFSIM_NORMALIZATION_PAIRWISE_SOFT: return "pairwise_soft";
    default: return "?";
    }
}
inline bool parse_normalization(const std::string& s, pdfsim_uint& m)
{
    for (pdfsim_uint k = 0; k <= PDFSIM_NORMALIZATION_PAIRWISE_SOFT; ++k)
        if (s == normalization_name(k))
        {
            m = k;
            return true;
        }
    return false;
}

}  // namespace pdfsim_cpu_scene

#endif  // PDFSIM_CPU_SCENE_HPP
