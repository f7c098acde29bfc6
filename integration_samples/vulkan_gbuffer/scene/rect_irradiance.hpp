// rect_irradiance.hpp - the closed-form irradiance of a one-sided rectangle light at a point,
// for the renderer's --reference test (host only, double precision).
//
// Lambert's polygon formula (J. H. Lambert, Photometria, 1760; e.g. Arvo 1995, "Applications of
// Irradiance Tensors to the Simulation of Non-Lambertian Phenomena", eq. 3): for a polygon of
// constant radiance L entirely above the tangent plane of a point p with unit normal n,
//   E = -L/2 * sum_i angle_i * (n . normalize(v_i x v_{i+1})),
//   v_i = normalize(c_i - p), angle_i = acos(v_i . v_{i+1}),
// with the corners c_i running counter-clockwise seen from p (the lit side); the minus sign comes
// from that orientation (v_i x v_{i+1} then points away from the polygon's side of n). The
// polygon is first clipped to n's hemisphere (Sutherland-Hodgman), so any placement works.
// One-sided: E = 0 when p is not on the side cross(edge_u, edge_v) points to.
#ifndef VGB_RECT_IRRADIANCE_HPP
#define VGB_RECT_IRRADIANCE_HPP

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vgb {

// Irradiance (W m^-2) at p (unit normal n) from the rectangle corner + [0,1] edge_u + [0,1] edge_v
// with radiance L (W m^-2 sr^-1), emitting towards cross(edge_u, edge_v). No occlusion.
inline double rect_light_irradiance(const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& corner,
                                    const glm::dvec3& edge_u, const glm::dvec3& edge_v, double radiance)
{
    const glm::dvec3 ln = glm::cross(edge_u, edge_v);
    if (!(glm::dot(ln, p - corner) > 0.0)) return 0.0;  // behind the one-sided light (or in its plane)
    // Corners counter-clockwise seen from the lit side (ln points at the viewer), relative to p.
    std::vector<glm::dvec3> poly = {corner - p, corner + edge_u - p, corner + edge_u + edge_v - p, corner + edge_v - p};
    // Clip to dot(n, x) >= 0.
    std::vector<glm::dvec3> clipped;
    for (size_t i = 0; i < poly.size(); ++i)
    {
        const glm::dvec3 a = poly[i], b = poly[(i + 1) % poly.size()];
        const double da = glm::dot(n, a), db = glm::dot(n, b);
        if (da >= 0.0) clipped.push_back(a);
        if ((da >= 0.0) != (db >= 0.0)) clipped.push_back(a + (b - a) * (da / (da - db)));
    }
    if (clipped.size() < 3) return 0.0;
    double sum = 0.0;
    for (size_t i = 0; i < clipped.size(); ++i)
    {
        const double la = glm::length(clipped[i]), lb = glm::length(clipped[(i + 1) % clipped.size()]);
        if (!(la > 0.0) || !(lb > 0.0)) continue;  // p on a corner: that edge subtends nothing
        const glm::dvec3 a = clipped[i] / la, b = clipped[(i + 1) % clipped.size()] / lb;
        const glm::dvec3 c = glm::cross(a, b);
        const double cl = glm::length(c);
        if (!(cl > 0.0)) continue;
        const double angle = std::atan2(cl, glm::dot(a, b));  // acos without its loss near 0 and pi
        sum += angle * glm::dot(n, c / cl);
    }
    return std::max(0.0, -0.5 * radiance * sum);
}

}  // namespace vgb

#endif  // VGB_RECT_IRRADIANCE_HPP
