// tessellate.cpp - spheres, boxes, rectangles and planes as triangles in their local space.
// uv is in metres along the surface of the unscaled shape, so procedural patterns (checker cells
// per metre, bumps per metre) have the same size on every object and move with it.
#include "geometry.hpp"

#include <cmath>

namespace vgb {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A quad a, b, c, d (counter-clockwise seen from the side n points to) as two triangles.
void add_quad(LocalMesh& m, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 n, glm::vec3 t,
              glm::vec2 uva, glm::vec2 uvb, glm::vec2 uvc, glm::vec2 uvd)
{
    const uint32_t base = uint32_t(m.positions.size());
    // uv: u along t; the bitangent sign makes sign * cross(n, t) point along +v.
    const glm::vec3 dv = (uvd.y != uva.y) ? (d - a) / (uvd.y - uva.y) : (b - a) / (uvb.y - uva.y);
    const float sign = glm::dot(glm::cross(n, t), dv) < 0.0f ? -1.0f : 1.0f;
    const glm::vec3 p[4] = {a, b, c, d};
    const glm::vec2 uv[4] = {uva, uvb, uvc, uvd};
    for (int i = 0; i < 4; ++i)
    {
        m.positions.push_back(p[i]);
        m.normals.push_back(n);
        m.tangents.push_back(glm::vec4(t, sign));
        m.uvs.push_back(uv[i]);
    }
    m.triangles.push_back(glm::uvec3(base, base + 1, base + 2));
    m.triangles.push_back(glm::uvec3(base, base + 2, base + 3));
}

// The rectangle [-sx/2, sx/2] x [-sz/2, sz/2] at y = 0, normal +y, u = x + sx/2, v = z + sz/2.
void add_rectangle(LocalMesh& m, float sx, float sz)
{
    const float hx = 0.5f * sx, hz = 0.5f * sz;
    // Counter-clockwise seen from +y: (-,-) (-,+) (+,+) (+,-).
    add_quad(m, {-hx, 0, -hz}, {-hx, 0, hz}, {hx, 0, hz}, {hx, 0, -hz}, {0, 1, 0}, {1, 0, 0},
             {0, 0}, {0, sz}, {sx, sz}, {sx, 0});
}

void add_box(LocalMesh& m, glm::vec3 size)
{
    const glm::vec3 h = 0.5f * size;
    // For each face: outward normal n, tangent t (u direction) and the second in-face axis s,
    // chosen so that cross(t, s) = n; corners counter-clockwise seen from outside.
    struct Face { glm::vec3 n, t, s; float su, sv; };
    const Face faces[6] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}, size.z, size.y},
        {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}, size.z, size.y},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}, size.x, size.z},
        {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}, size.x, size.z},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, size.x, size.y},
        {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}, size.x, size.y},
    };
    for (const Face& f : faces)
    {
        const glm::vec3 c = f.n * h;                    // face centre
        const glm::vec3 ht = f.t * (0.5f * f.su);       // half extents along t and s
        const glm::vec3 hs = f.s * (0.5f * f.sv);
        // cross(t, s) = n, so (c - ht - hs), (c + ht - hs), (c + ht + hs), (c - ht + hs) run
        // counter-clockwise seen from outside.
        add_quad(m, c - ht - hs, c + ht - hs, c + ht + hs, c - ht + hs, f.n, f.t,
                 {0, 0}, {f.su, 0}, {f.su, f.sv}, {0, f.sv});
    }
}

// UV sphere: `seg` longitude steps, seg / 2 latitude steps; u = r * phi, v = r * theta (theta from
// the +y pole). Smooth normals; the pole rows are single triangles (no degenerate ones).
void add_sphere(LocalMesh& m, float r, uint32_t seg)
{
    const uint32_t rings = seg / 2 < 2 ? 2 : seg / 2;
    const uint32_t base = uint32_t(m.positions.size());
    for (uint32_t i = 0; i <= rings; ++i)
    {
        const double theta = kPi * double(i) / double(rings);
        for (uint32_t j = 0; j <= seg; ++j)
        {
            const double phi = 2.0 * kPi * double(j) / double(seg);
            const glm::vec3 n(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                              float(-std::sin(theta) * std::sin(phi)));
            // d/dphi of the position, normalized (defined at the poles by continuity).
            const glm::vec3 t(float(-std::sin(phi)), 0.0f, float(-std::cos(phi)));
            m.positions.push_back(n * r);
            m.normals.push_back(n);
            // v grows with theta (towards -y); sign * cross(n, t) must point along d/dtheta.
            const glm::vec3 dtheta(float(std::cos(theta) * std::cos(phi)), float(-std::sin(theta)),
                                   float(-std::cos(theta) * std::sin(phi)));
            const float sign = glm::dot(glm::cross(n, t), dtheta) < 0.0f ? -1.0f : 1.0f;
            m.tangents.push_back(glm::vec4(t, sign));
            m.uvs.push_back(glm::vec2(float(r * phi), float(r * theta)));
        }
    }
    const uint32_t row = seg + 1;
    for (uint32_t i = 0; i < rings; ++i)
        for (uint32_t j = 0; j < seg; ++j)
        {
            const uint32_t a = base + i * row + j, b = a + row, c = b + 1, d = a + 1;
            // a (theta_i, phi_j), b (theta_i+1, phi_j), c (theta_i+1, phi_j+1), d (theta_i, phi_j+1):
            // phi grows clockwise seen from +y (z = -sin phi), so a, b, c runs counter-clockwise
            // seen from outside.
            // In the top row a and d are the north pole, in the bottom row b and c the south pole:
            // drop the degenerate one.
            if (i + 1 != rings)
                m.triangles.push_back(glm::uvec3(a, b, c));
            if (i != 0)
                m.triangles.push_back(glm::uvec3(a, c, d));
        }
}

}  // namespace

LocalMesh tessellate(const ObjectDesc& o)
{
    LocalMesh m;
    switch (o.shape)
    {
    case ShapeType::plane:
    case ShapeType::rectangle: add_rectangle(m, o.size.x, o.size.z); break;
    case ShapeType::box: add_box(m, o.size); break;
    case ShapeType::sphere: add_sphere(m, o.radius, o.segments); break;
    }
    return m;
}

uint64_t tessellated_triangle_count(const ObjectDesc& o)
{
    switch (o.shape)
    {
    case ShapeType::plane:
    case ShapeType::rectangle: return 2;
    case ShapeType::box: return 12;
    case ShapeType::sphere:
    {
        const uint64_t rings = o.segments / 2 < 2 ? 2 : o.segments / 2;
        return uint64_t(o.segments) * (2 * rings - 2);
    }
    }
    return 0;
}

}  // namespace vgb
