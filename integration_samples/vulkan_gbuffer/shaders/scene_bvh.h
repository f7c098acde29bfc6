// scene_bvh.h - shadow rays in shader code: any-hit visibility between two points through the
// host-built BVH (scene/bvh.cpp), bounded in stack and steps. One text for GLSL, HLSL and C++.
//
// Binding: the including file defines the bodies of the two load functions declared below (before
// or after including this file), reading its own buffers:
//   SceneBvhNode scene_load_bvh_node(pdfsim_uint i);
//   SceneBvhTriangle scene_load_bvh_triangle(pdfsim_uint i);
// Include pdfsim's entry and scene_layout.h first.
//
// The epsilon scheme (no acne, no leaks at contact points):
//   1. the origin is moved off its surface along the geometric normal on the side the segment
//      leaves to, by a few hundred ULPs of its coordinates (Waechter and Binder, "A Fast and Robust
//      Method for Avoiding Self-Intersection", Ray Tracing Gems, 2019, ch. 6; constants below).
//      The offset scales with the coordinates' own float spacing, so it is ~1e-4 m at 4 m from the
//      origin: far smaller than any object's thickness in the scenes (>= 1 cm), so a point beside
//      a contact never jumps into the touching object, and larger than the G-buffer's position
//      error (fp32 interpolation: a few ULPs);
//   2. the origin's own triangle is skipped (a flat triangle cannot shadow its own points);
//   3. triangles are hit two-sided with inclusive edges (a relative tolerance of
//      SCENE_BVH_EDGE_EPS in the barycentrics), so a segment through a shared edge or a box's
//      corner is not let through between two triangles;
//   4. the segment ends at (1 - SCENE_BVH_END_EPS) of its length, so geometry that touches the
//      light's point does not shadow it.
// Bounds: the host builds at most SCENE_BVH_MAX_DEPTH levels (stack never overflows) and leaves of
// at most SCENE_BVH_MAX_LEAF triangles; the loop also stops after SCENE_BVH_MAX_STEPS nodes and then
// reports the segment occluded (never reached for the host's BVHs, which have fewer nodes).
#ifndef SCENE_BVH_H
#define SCENE_BVH_H

#ifndef SCENE_LAYOUT_H
#error "scene_bvh.h: include scene_layout.h first"
#endif

PDFSIM_CONST pdfsim_uint SCENE_BVH_STACK_SIZE = 32u;   // entries; the host's depth limit fits it
PDFSIM_CONST pdfsim_uint SCENE_BVH_STACK_MASK = 31u;   // SCENE_BVH_STACK_SIZE - 1 (the size is a power of two)
PDFSIM_CONST pdfsim_uint SCENE_BVH_MAX_DEPTH = 31u;    // levels below the root the host builds at most
PDFSIM_CONST pdfsim_uint SCENE_BVH_MAX_LEAF = 8u;      // triangles per leaf at most
PDFSIM_CONST pdfsim_uint SCENE_BVH_MAX_STEPS = 262144u;  // nodes visited per ray at most (2^18)
PDFSIM_CONST pdfsim_uint SCENE_BVH_NO_TRIANGLE = 0xffffffffu;  // "skip nothing"
// Ray Tracing Gems ch. 6 constants: origin offset in integer ULPs per unit normal component,
// and the absolute offset used within SCENE_RAY_ORIGIN_NEAR of 0 where ULPs are tiny.
PDFSIM_CONST pdfsim_float SCENE_RAY_INT_SCALE = 256.0f;
PDFSIM_CONST pdfsim_float SCENE_RAY_FLOAT_SCALE = 1.0f / 65536.0f;
PDFSIM_CONST pdfsim_float SCENE_RAY_ORIGIN_NEAR = 1.0f / 32.0f;
PDFSIM_CONST pdfsim_float SCENE_BVH_EDGE_EPS = 1e-5f;  // barycentric tolerance (relative to the edge)
PDFSIM_CONST pdfsim_float SCENE_BVH_END_EPS = 1e-4f;   // fraction of the segment left out at its end

SceneBvhNode scene_load_bvh_node(pdfsim_uint i);
SceneBvhTriangle scene_load_bvh_triangle(pdfsim_uint i);

// One coordinate moved by `offset` ULPs away from zero-crossing in the direction of sign(offset)
// (Ray Tracing Gems ch. 6): integer arithmetic on the bit pattern, in uint (wraps, no UB).
PDFSIM_FUNC pdfsim_float scene_offset_coordinate(pdfsim_float p, pdfsim_float n)
{
    pdfsim_int of_i = pdfsim_int(SCENE_RAY_INT_SCALE * n);
    if (p < 0.0f) of_i = -of_i;
    pdfsim_float p_i = pdfsim_asfloat(pdfsim_asuint(p) + pdfsim_uint(of_i));
    return abs(p) < SCENE_RAY_ORIGIN_NEAR ? p + SCENE_RAY_FLOAT_SCALE * n : p_i;
}

// p moved off its surface along the unit geometric normal n (which must point to the side the ray
// leaves to).
PDFSIM_FUNC pdfsim_float3 scene_offset_ray_origin(pdfsim_float3 p, pdfsim_float3 n)
{
    return pdfsim_float3(scene_offset_coordinate(p.x, n.x), scene_offset_coordinate(p.y, n.y),
                         scene_offset_coordinate(p.z, n.z));
}

// The unit geometric normal of a triangle (counter-clockwise front), or (0, 1, 0) if degenerate.
PDFSIM_FUNC pdfsim_float3 scene_triangle_normal(pdfsim_float3 a, pdfsim_float3 b, pdfsim_float3 c)
{
    return pdfsim_safe_normalize(cross(b - a, c - a), pdfsim_float3(0.0f, 1.0f, 0.0f));
}

// 1 / x with |x| raised to at least 1e-30 (keeping its sign; +0 for 0): finite, so the slab test
// below never forms 0 * Inf = NaN.
PDFSIM_FUNC pdfsim_float scene_safe_reciprocal(pdfsim_float x)
{
    if (abs(x) < 1e-30f) return x < 0.0f ? -1e30f : 1e30f;
    return 1.0f / x;
}

// Slab test: does the segment o + t d, t in [0, tmax], touch the box [lo, hi]? inv_d from
// scene_safe_reciprocal (products are finite or +-Inf, never NaN, for finite o, lo, hi). An empty
// box (lo > hi on an axis: the host's root of a scene without triangles) is never touched.
PDFSIM_FUNC pdfsim_bool scene_ray_box(pdfsim_float3 o, pdfsim_float3 inv_d, pdfsim_float tmax, pdfsim_float3 lo, pdfsim_float3 hi)
{
    if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) return false;
    pdfsim_float3 t0 = (lo - o) * inv_d;
    pdfsim_float3 t1 = (hi - o) * inv_d;
    pdfsim_float tn = max(max(min(t0.x, t1.x), min(t0.y, t1.y)), max(min(t0.z, t1.z), 0.0f));
    pdfsim_float tf = min(min(max(t0.x, t1.x), max(t0.y, t1.y)), min(max(t0.z, t1.z), tmax));
    return tn <= tf;
}

// Two-sided Moeller-Trumbore: does the ray o + t d hit the triangle for t in (0, tmax)? Edges are
// inclusive within SCENE_BVH_EDGE_EPS.
PDFSIM_FUNC pdfsim_bool scene_ray_triangle(pdfsim_float3 o, pdfsim_float3 d, pdfsim_float tmax, SceneBvhTriangle tri)
{
    pdfsim_float3 v0 = pdfsim_float3(tri.v0.x, tri.v0.y, tri.v0.z);
    pdfsim_float3 e1 = pdfsim_float3(tri.v1.x, tri.v1.y, tri.v1.z) - v0;
    pdfsim_float3 e2 = pdfsim_float3(tri.v2.x, tri.v2.y, tri.v2.z) - v0;
    pdfsim_float3 pv = cross(d, e2);
    pdfsim_float det = dot(e1, pv);
    if (det == 0.0f || !pdfsim_is_finite(det)) return false;  // parallel or degenerate
    pdfsim_float inv_det = 1.0f / det;
    pdfsim_float3 tv = o - v0;
    pdfsim_float u = dot(tv, pv) * inv_det;
    if (u < -SCENE_BVH_EDGE_EPS || u > 1.0f + SCENE_BVH_EDGE_EPS) return false;
    pdfsim_float3 qv = cross(tv, e1);
    pdfsim_float v = dot(d, qv) * inv_det;
    if (v < -SCENE_BVH_EDGE_EPS || u + v > 1.0f + SCENE_BVH_EDGE_EPS) return false;
    pdfsim_float t = dot(e2, qv) * inv_det;
    return t > 0.0f && t < tmax;
}

// Any hit along o + t d, t in (0, tmax), skipping the triangle whose SceneTriangle index is `skip`
// (SCENE_BVH_NO_TRIANGLE: none). d need not be unit length. True when something is hit, and when
// the step bound is reached (conservative).
PDFSIM_FUNC pdfsim_bool scene_bvh_any_hit(pdfsim_float3 o, pdfsim_float3 d, pdfsim_float tmax, pdfsim_uint skip)
{
    pdfsim_float3 inv_d = pdfsim_float3(scene_safe_reciprocal(d.x), scene_safe_reciprocal(d.y), scene_safe_reciprocal(d.z));
    // Every stack index is masked with SCENE_BVH_STACK_MASK (a no-op: top stays below the size),
    // so the compiler sees it in bounds. Without the mask lavapipe (Mesa 22.3.6) lost the store
    // to stack[0] and every ray cycled to the step bound and came back occluded (found by the
    // Vulkan sample; tests/sample_vulkan checks shadows there).
    pdfsim_uint stack[SCENE_BVH_STACK_SIZE];
    pdfsim_uint top = 0u;
    stack[top & SCENE_BVH_STACK_MASK] = 0u;
    top = top + 1u;
    for (pdfsim_uint visit = 0u; visit < SCENE_BVH_MAX_STEPS; ++visit)
    {
        if (top == 0u) return false;
        top = top - 1u;
        SceneBvhNode node = scene_load_bvh_node(stack[top & SCENE_BVH_STACK_MASK]);
        pdfsim_float3 lo = pdfsim_float3(node.bounds_min.x, node.bounds_min.y, node.bounds_min.z);
        pdfsim_float3 hi = pdfsim_float3(node.bounds_max.x, node.bounds_max.y, node.bounds_max.z);
        if (!scene_ray_box(o, inv_d, tmax, lo, hi)) continue;
        pdfsim_uint first = pdfsim_asuint(node.bounds_min.w);
        pdfsim_uint count = pdfsim_asuint(node.bounds_max.w);
        if (count == 0u)
        {
            // Interior: push both children; a full stack (only for a BVH deeper than the host
            // builds) reports a hit rather than skip geometry.
            if (top + 2u > SCENE_BVH_STACK_SIZE) return true;
            stack[top & SCENE_BVH_STACK_MASK] = first + 1u;
            stack[(top + 1u) & SCENE_BVH_STACK_MASK] = first;
            top = top + 2u;
            continue;
        }
        for (pdfsim_uint k = 0u; k < SCENE_BVH_MAX_LEAF; ++k)
        {
            if (k >= count) break;
            SceneBvhTriangle tri = scene_load_bvh_triangle(first + k);
            if (pdfsim_asuint(tri.v0.w) == skip) continue;
            if (scene_ray_triangle(o, d, tmax, tri)) return true;
        }
    }
    return true;
}

// The any-hit query scene_visible() traces: this BVH, unless the including file has a hardware
// acceleration structure over the same triangles and defines SCENE_ANY_HIT, before including this
// file, as a function with scene_bvh_any_hit's signature and meaning (the sample's ray-query build:
// vgb_ray_query_any_hit in bridge.glsl / bridge.hlsl). The epsilon scheme below is the same for both.
#ifndef SCENE_ANY_HIT
#define SCENE_ANY_HIT scene_bvh_any_hit
#endif

// Visibility between a surface point p (unit geometric normal n_geom, either orientation, and its
// SceneTriangle index or SCENE_BVH_NO_TRIANGLE) and a point q (e.g. a VPL): true when unoccluded.
// Applies the whole epsilon scheme above.
PDFSIM_FUNC pdfsim_bool scene_visible(pdfsim_float3 p, pdfsim_float3 n_geom, pdfsim_uint origin_triangle, pdfsim_float3 q)
{
    if (!pdfsim_is_finite3(p) || !pdfsim_is_finite3(q)) return false;
    // A unit normal whatever the input (a zero or NaN normal offsets along the segment instead),
    // so the float-to-int conversion in scene_offset_coordinate always sees |n| <= 1.
    pdfsim_float3 n = pdfsim_safe_normalize(n_geom, pdfsim_safe_normalize(q - p, pdfsim_float3(0.0f, 1.0f, 0.0f)));
    if (dot(n, q - p) < 0.0f) n = -n;  // offset to the side the segment leaves to
    pdfsim_float3 o = scene_offset_ray_origin(p, n);
    pdfsim_float3 d = q - o;
    if (!pdfsim_is_finite3(d)) return false;
    return !SCENE_ANY_HIT(o, d, 1.0f - SCENE_BVH_END_EPS, origin_triangle);
}

#endif  // SCENE_BVH_H
