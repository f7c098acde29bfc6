// The shadow-ray BVH: host build (scene/bvh.cpp) and the portable traversal (shaders/scene_bvh.h,
// compiled as C++ here): any-hit against brute force over every triangle and against a double-
// precision reference; no acne on convex surfaces; no leaks at contact points (grazing rays beside
// boxes, thin legs and a resting sphere); shared edges and corners are not holes; bad input and
// malformed BVHs terminate with a defined answer.
#include "sample_scene_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <functional>

using namespace vgb;
using vgb_test::Rng;

namespace {

struct Soup
{
    std::vector<glm::vec3> v0, v1, v2;
    void add(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c)
    {
        v0.push_back(a);
        v1.push_back(b);
        v2.push_back(c);
    }
    size_t size() const { return v0.size(); }
};

// The triangles of a scene at a frame, in SceneTriangle order.
Soup scene_soup(const Scene& scene, uint32_t frame)
{
    const SceneStaticData s = build_static_data(scene);
    const SceneFrameData d = build_frame_data(scene, frame);
    Soup soup;
    for (const SceneTriangle& t : s.triangles)
        soup.add(glm::vec3(d.vertices[t.data.x].position), glm::vec3(d.vertices[t.data.y].position),
                 glm::vec3(d.vertices[t.data.z].position));
    return soup;
}

// An object placed in the world, as the loader would give it.
void add_object(Soup& soup, ShapeType shape, glm::vec3 size, float radius, uint32_t segments, glm::vec3 position,
                glm::vec3 rotation_deg = glm::vec3(0.0f))
{
    ObjectDesc o;
    o.shape = shape;
    o.size = size;
    o.radius = radius;
    o.segments = segments;
    Transform t;
    t.position = position;
    t.rotation_deg = rotation_deg;
    o.keys.push_back(TransformKey{0.0f, t});
    const LocalMesh m = tessellate(o);
    const glm::mat4 w = transform_matrix(t);
    auto P = [&](uint32_t i) { return glm::vec3(w * glm::vec4(m.positions[i], 1.0f)); };
    for (const glm::uvec3& tri : m.triangles)
        soup.add(P(tri.x), P(tri.y), P(tri.z));
}

bool brute_force_any_hit(const Soup& s, glm::vec3 o, glm::vec3 d, float tmax, uint32_t skip)
{
    for (size_t i = 0; i < s.size(); ++i)
    {
        if (uint32_t(i) == skip) continue;
        SceneBvhTriangle t{glm::vec4(s.v0[i], 0.0f), glm::vec4(s.v1[i], 0.0f), glm::vec4(s.v2[i], 0.0f)};
        if (scene_ray_triangle(o, d, tmax, t)) return true;
    }
    return false;
}

// Reference visibility of the exact segment p -> q (double precision): 1 occluded, 0 free,
// -1 undecided (some triangle is within edge_tol of the crossing point, or coplanar).
int reference_occluded(const Soup& s, glm::vec3 p, glm::vec3 q, uint32_t skip, double edge_tol)
{
    bool undecided = false;
    for (size_t i = 0; i < s.size(); ++i)
    {
        if (uint32_t(i) == skip) continue;
        const int h = vgb_test::segment_hits_triangle_ref(p, q, s.v0[i], s.v1[i], s.v2[i], edge_tol);
        if (h == 1) return 1;
        if (h == -1) undecided = true;
    }
    return undecided ? -1 : 0;
}

// The reference, counted as decided only when it does not change if the origin moves along n by
// up to 4x the offset scheme's absolute offset near 0 (SCENE_RAY_FLOAT_SCALE): rays that pass
// closer to geometry than the epsilon scheme's own tolerance are not judged.
int reference_occluded_robust(const Soup& s, glm::vec3 p, glm::vec3 n, glm::vec3 q, uint32_t skip)
{
    const int a = reference_occluded(s, p, q, skip, 1e-7);
    const int b = reference_occluded(s, p + n * (4.0f * SCENE_RAY_FLOAT_SCALE), q, skip, 1e-7);
    return a == b ? a : -1;
}

float as_float(uint32_t u)
{
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

uint32_t as_uint(float f)
{
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

}  // namespace

TEST_CASE("BVH build: depth, leaf size, every triangle once, boxes contain their content", "[bvh]")
{
    Rng rng(7);
    for (int trial = 0; trial < 3; ++trial)
    {
        Soup soup;
        const int n = trial == 0 ? 1 : (trial == 1 ? 37 : 5000);
        for (int i = 0; i < n; ++i)
        {
            const glm::vec3 c(rng.uniformf() * 10 - 5, rng.uniformf() * 10 - 5, rng.uniformf() * 10 - 5);
            auto j = [&] { return glm::vec3(rng.uniformf() - 0.5f, rng.uniformf() - 0.5f, rng.uniformf() - 0.5f) * 0.6f; };
            soup.add(c + j(), c + j(), c + j());
        }
        BvhBuildStats st;
        vgb_test::bind_bvh(soup.v0, soup.v1, soup.v2, &st);
        const auto& nodes = vgb_test::g_nodes;
        const auto& tris = vgb_test::g_tris;
        CHECK(st.depth <= SCENE_BVH_MAX_DEPTH);
        CHECK(st.max_leaf <= SCENE_BVH_MAX_LEAF);
        REQUIRE(tris.size() == soup.size());
        std::vector<int> seen(soup.size(), 0);
        for (const SceneBvhTriangle& t : tris) ++seen[as_uint(t.v0.w)];
        CHECK(std::count(seen.begin(), seen.end(), 1) == long(soup.size()));
        // Walk the tree: children inside parents, triangles inside leaves, leaves cover [0, n).
        std::vector<int> covered(tris.size(), 0);
        std::function<void(uint32_t, uint32_t)> walk = [&](uint32_t i, uint32_t depth) {
            REQUIRE(i < nodes.size());
            REQUIRE(depth <= SCENE_BVH_MAX_DEPTH);
            const SceneBvhNode& nd = nodes[i];
            const uint32_t first = as_uint(nd.bounds_min.w), count = as_uint(nd.bounds_max.w);
            const glm::vec3 lo(nd.bounds_min), hi(nd.bounds_max);
            if (count == 0)
            {
                for (uint32_t c = first; c < first + 2; ++c)
                {
                    REQUIRE(c < nodes.size());
                    CHECK(glm::all(glm::lessThanEqual(lo, glm::vec3(nodes[c].bounds_min))));
                    CHECK(glm::all(glm::greaterThanEqual(hi, glm::vec3(nodes[c].bounds_max))));
                    walk(c, depth + 1);
                }
                return;
            }
            REQUIRE(count <= SCENE_BVH_MAX_LEAF);
            for (uint32_t k = first; k < first + count; ++k)
            {
                REQUIRE(k < tris.size());
                ++covered[k];
                for (const glm::vec4& v : {tris[k].v0, tris[k].v1, tris[k].v2})
                {
                    CHECK(glm::all(glm::lessThan(lo, glm::vec3(v))));  // strictly: the padding
                    CHECK(glm::all(glm::greaterThan(hi, glm::vec3(v))));
                }
            }
        };
        walk(0, 0);
        CHECK(std::count(covered.begin(), covered.end(), 1) == long(tris.size()));
    }
}

TEST_CASE("BVH build of degenerate input: identical and denormal-close triangles", "[bvh][adversarial]")
{
    Soup soup;
    for (int i = 0; i < 300; ++i)
    {
        // 100 identical triangles, 100 whose centroids differ by denormals, 100 degenerate (points).
        const float d = i < 100 ? 0.0f : (i < 200 ? float(i) * 1e-44f : 0.0f);
        const glm::vec3 a(d, 0.0f, 0.0f);
        if (i < 200) soup.add(a, a + glm::vec3(1, 0, 0), a + glm::vec3(0, 1, 0));
        else soup.add(glm::vec3(2.0f), glm::vec3(2.0f), glm::vec3(2.0f));
    }
    BvhBuildStats st;
    vgb_test::bind_bvh(soup.v0, soup.v1, soup.v2, &st);
    CHECK(st.depth <= SCENE_BVH_MAX_DEPTH);
    CHECK(st.max_leaf <= SCENE_BVH_MAX_LEAF);
    CHECK(vgb_test::g_tris.size() == 300);
    // Still correct: a ray through the shared triangle hits, one beside it does not.
    CHECK(scene_bvh_any_hit(glm::vec3(0.2f, 0.2f, -1.0f), glm::vec3(0, 0, 2), 1.0f, SCENE_BVH_NO_TRIANGLE));
    CHECK_FALSE(scene_bvh_any_hit(glm::vec3(0.8f, 0.8f, -1.0f), glm::vec3(0, 0, 2), 1.0f, SCENE_BVH_NO_TRIANGLE));
}

// Segments per soup in the brute-force comparison: 20000, a quarter under ASan/UBSan or in
// unoptimized builds, where the brute force over every triangle runs about 16x slower (126 s
// against 8 s with the full count in the asan preset); the thresholds below scale with it.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_UNDEFINED__) || !defined(NDEBUG)
constexpr int kBruteForceSegments = 5000;
#else
constexpr int kBruteForceSegments = 20000;
#endif

TEST_CASE("BVH any-hit equals brute force over every triangle, and the double-precision reference", "[bvh]")
{
    std::vector<Soup> soups;
    for (const char* name : {"contact", "materials"})
    {
        Scene scene;
        std::string error;
        REQUIRE(load_scene(resolve_scene_path(name), scene, error));
        soups.push_back(scene_soup(scene, 0));
    }
    {
        Soup soup;  // a random soup with long thin triangles and overlapping boxes
        Rng rng(11);
        for (int i = 0; i < 3000; ++i)
        {
            const glm::vec3 c(rng.uniformf() * 4 - 2, rng.uniformf() * 2, rng.uniformf() * 4 - 2);
            auto j = [&] { return glm::vec3(rng.uniformf() - 0.5f, rng.uniformf() - 0.5f, rng.uniformf() - 0.5f) * 0.5f; };
            soup.add(c + j(), c + j() * 3.0f, c + j() * 0.1f);
        }
        soups.push_back(soup);
    }
    Rng rng(3);
    int decided = 0, occluded = 0;
    for (const Soup& soup : soups)
    {
        vgb_test::bind_bvh(soup.v0, soup.v1, soup.v2);
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (size_t i = 0; i < soup.size(); ++i)
        {
            lo = glm::min(lo, glm::min(soup.v0[i], glm::min(soup.v1[i], soup.v2[i])));
            hi = glm::max(hi, glm::max(soup.v0[i], glm::max(soup.v1[i], soup.v2[i])));
        }
        // Keep the segments near the objects (the floors are 20 m wide).
        lo = glm::max(lo, glm::vec3(-2.5f, -0.5f, -2.5f));
        hi = glm::min(hi, glm::vec3(2.5f, 3.0f, 2.5f));
        for (int i = 0; i < kBruteForceSegments; ++i)
        {
            auto point = [&] {
                return lo + (hi - lo) * glm::vec3(rng.uniformf(), rng.uniformf(), rng.uniformf());
            };
            const glm::vec3 o = point(), q = point();
            const glm::vec3 d = q - o;
            const bool bvh = scene_bvh_any_hit(o, d, 1.0f, SCENE_BVH_NO_TRIANGLE);
            const bool brute = brute_force_any_hit(soup, o, d, 1.0f, SCENE_BVH_NO_TRIANGLE);
            REQUIRE(bvh == brute);
            const int ref = reference_occluded(soup, o, q, SCENE_BVH_NO_TRIANGLE, 1e-5);
            if (ref >= 0)
            {
                ++decided;
                occluded += ref;
                REQUIRE(bvh == (ref == 1));
            }
        }
    }
    // The comparison means something only if both answers occur often (of 3 x 20000 segments:
    // more than 50000 decided by the reference, more than 5000 of each answer).
    CHECK(decided > 3 * kBruteForceSegments * 5 / 6);
    CHECK(occluded > 3 * kBruteForceSegments / 12);
    CHECK(decided - occluded > 3 * kBruteForceSegments / 12);
}

TEST_CASE("No acne: points on convex objects see every direction of their outer hemisphere", "[bvh][contact]")
{
    Rng rng(5);
    int blocked_skip = 0, blocked_noskip = 0, total = 0;
    // One convex object at a time (a ray leaving a convex polyhedron's face outwards meets it no
    // more), far from the origin and near it (where the offset is absolute), thin and tiny.
    for (int object = 0; object < 4; ++object)
    {
        Soup soup;
        if (object == 0) add_object(soup, ShapeType::sphere, glm::vec3(0.0f), 0.3f, 64, glm::vec3(1.5f, 2.0f, -0.7f));
        if (object == 1) add_object(soup, ShapeType::box, glm::vec3(0.4f, 0.02f, 0.7f), 0.0f, 0, glm::vec3(-3.2f, 0.5f, 2.1f), glm::vec3(10, 35, 0));
        if (object == 2) add_object(soup, ShapeType::sphere, glm::vec3(0.0f), 0.01f, 16, glm::vec3(0.2f, 0.01f, 0.3f));
        if (object == 3) add_object(soup, ShapeType::box, glm::vec3(0.05f), 0.0f, 0, glm::vec3(60.0f, 0.0f, -45.0f), glm::vec3(0, 45, 30));
        vgb_test::bind_bvh(soup.v0, soup.v1, soup.v2);
        for (size_t t = 0; t < soup.size(); ++t)
        {
            const glm::vec3 a = soup.v0[t], b = soup.v1[t], c = soup.v2[t];
            const glm::vec3 n = scene_triangle_normal(a, b, c);
            for (int k = 0; k < (object == 0 ? 4 : 300); ++k)
            {
                float u = rng.uniformf(), v = rng.uniformf();
                if (u + v > 1.0f) { u = 1.0f - u; v = 1.0f - v; }
                const glm::vec3 p = a + (b - a) * u + (c - a) * v;
                // A direction in the outer hemisphere, down to grazing (cos 1e-3).
                glm::vec3 dir;
                do
                {
                    dir = glm::vec3(rng.uniformf() * 2 - 1, rng.uniformf() * 2 - 1, rng.uniformf() * 2 - 1);
                } while (glm::dot(dir, dir) > 1.0f || glm::dot(dir, dir) < 1e-6f);
                dir = glm::normalize(dir);
                if (glm::dot(dir, n) < 0.0f) dir = -dir;
                if (glm::dot(dir, n) < 1e-3f) continue;
                const glm::vec3 q = p + dir * 5.0f;
                ++total;
                blocked_skip += scene_visible(p, n, uint32_t(t), q) ? 0 : 1;
                blocked_noskip += scene_visible(p, n, SCENE_BVH_NO_TRIANGLE, q) ? 0 : 1;
            }
        }
    }
    INFO("rays: " << total);
    CHECK(total > 40000);
    CHECK(blocked_skip == 0);
    CHECK(blocked_noskip == 0);  // the origin offset alone prevents self-hits
}

TEST_CASE("No leaks at contact points: grazing rays beside boxes, thin legs and a resting sphere are blocked", "[bvh][contact]")
{
    Soup soup;
    add_object(soup, ShapeType::plane, glm::vec3(20.0f, 0.0f, 20.0f), 0.0f, 0, glm::vec3(0.0f));
    const uint32_t floor_tris = uint32_t(soup.size());
    add_object(soup, ShapeType::box, glm::vec3(0.2f), 0.0f, 0, glm::vec3(0.1f, 0.1f, 0.0f));           // x in [0, 0.2]
    add_object(soup, ShapeType::box, glm::vec3(0.02f, 0.6f, 0.02f), 0.0f, 0, glm::vec3(-1.0f, 0.3f, 0.0f));  // thin leg, x in [-1.01, -0.99]
    add_object(soup, ShapeType::sphere, glm::vec3(0.0f), 0.25f, 48, glm::vec3(2.0f, 0.25f, 0.0f));   // touches the floor at (2, 0, 0)
    vgb_test::bind_bvh(soup.v0, soup.v1, soup.v2);
    auto floor_triangle = [&](glm::vec3 p) {
        // The floor triangle under p (for the skip index): the first whose footprint holds p.
        for (uint32_t t = 0; t < floor_tris; ++t)
        {
            if (vgb_test::segment_hits_triangle_ref(glm::dvec3(p) + glm::dvec3(0, 1, 0), glm::dvec3(p) - glm::dvec3(0, 1, 0),
                                                    soup.v0[t], soup.v1[t], soup.v2[t], 0.0) == 1)
                return t;
        }
        return SCENE_BVH_NO_TRIANGLE;
    };
    const glm::vec3 up(0.0f, 1.0f, 0.0f);
    int cases = 0;
    // 1. Floor points at distance delta in front of the box's -x face, light behind the box at a
    //    grazing elevation: the segment crosses the box's -x face at height <= 0.2 elevation.
    for (float delta : {1e-2f, 1e-3f, 1e-4f, 2e-5f})
        for (float elev : {1e-3f, 1e-2f, 0.1f, 0.5f})
            for (float z : {-0.09f, -0.03f, 0.0f, 0.05f})
            {
                const glm::vec3 p(-delta, 0.0f, z);
                const glm::vec3 q(1.0f, elev, z * 0.5f);
                INFO("box: delta " << delta << " elevation " << elev << " z " << z);
                REQUIRE(reference_occluded(soup, p, q, floor_triangle(p), 1e-7) == 1);
                CHECK_FALSE(scene_visible(p, up, floor_triangle(p), q));
                CHECK_FALSE(scene_visible(p, up, SCENE_BVH_NO_TRIANGLE, q));
                ++cases;
            }
    // 2. The thin leg: floor points right beside it, light on the other side, low.
    for (float delta : {1e-3f, 1e-4f})
        for (float elev : {1e-3f, 0.05f, 0.3f})
        {
            const glm::vec3 p(-1.01f - delta, 0.0f, 0.001f);
            const glm::vec3 q(-0.5f, elev, 0.0f);
            INFO("leg: delta " << delta << " elevation " << elev);
            REQUIRE(reference_occluded(soup, p, q, floor_triangle(p), 1e-7) == 1);
            CHECK_FALSE(scene_visible(p, up, floor_triangle(p), q));
            ++cases;
        }
    // 3. The resting sphere: floor points near the contact point, lights beyond the sphere. A ray
    //    low enough passes through the wedge between floor and sphere (really free), so here the
    //    answer must equal the double-precision reference on the same triangles wherever that is
    //    decided; most of these rays are blocked.
    int sphere_blocked = 0, sphere_decided = 0;
    for (float delta : {0.02f, 5e-3f, 1e-3f, 2e-4f})
        for (float elev : {1e-3f, 0.01f, 0.05f, 0.2f, 0.5f})
            for (float z : {0.0005f, 0.003f, -0.002f})
            {
                const glm::vec3 p(2.0f - delta, 0.0f, z);
                const glm::vec3 q(3.0f, elev, 0.0f);
                const int ref = reference_occluded_robust(soup, p, up, q, floor_triangle(p));
                if (ref < 0) continue;
                ++sphere_decided;
                sphere_blocked += ref;
                INFO("sphere: delta " << delta << " elevation " << elev << " z " << z << " reference " << ref);
                CHECK(scene_visible(p, up, floor_triangle(p), q) == (ref == 0));
            }
    CHECK(sphere_decided >= 45);
    CHECK(sphere_blocked >= 30);
    // 4. And no acne beside the contact: the same floor points see lights above and behind them.
    for (float delta : {1e-3f, 1e-4f, 2e-5f})
    {
        const glm::vec3 p(-delta, 0.0f, 0.0f);
        for (const glm::vec3& q : {glm::vec3(-1.0f, 0.01f, 0.3f), glm::vec3(-0.5f, 2.0f, 0.0f), glm::vec3(-0.05f, 3.0f, 0.0f)})
        {
            INFO("beside box: delta " << delta << " light " << q.x << " " << q.y << " " << q.z);
            REQUIRE(reference_occluded(soup, p, q, floor_triangle(p), 1e-7) == 0);
            CHECK(scene_visible(p, up, floor_triangle(p), q));
        }
        // A point on the box's -x face just above the floor sees a light in front of it, upwards.
        const glm::vec3 s(0.0f, delta, 0.01f);
        CHECK(scene_visible(s, glm::vec3(-1.0f, 0.0f, 0.0f), SCENE_BVH_NO_TRIANGLE, glm::vec3(-0.5f, 0.5f, 0.0f)));
        // ... and not one below the floor level (the floor is in the way).
        CHECK_FALSE(scene_visible(s, glm::vec3(-1.0f, 0.0f, 0.0f), SCENE_BVH_NO_TRIANGLE, glm::vec3(-0.5f, -0.5f, 0.0f)));
    }
    CHECK(cases == 64 + 6);

    // 5. A thin slab (1 cm) away from the origin, where the offset is in ULPs: points on its
    //    underside never see a light above it (the offset never pushes the origin through it), and
    //    points on its top see the light (no acne).
    Soup slab;
    add_object(slab, ShapeType::box, glm::vec3(0.5f, 0.01f, 0.5f), 0.0f, 0, glm::vec3(3.0f, 1.5f, -2.0f));
    vgb_test::bind_bvh(slab.v0, slab.v1, slab.v2);
    Rng rng(31);
    int leaks = 0, acne = 0;
    for (int i = 0; i < 2000; ++i)
    {
        const float x = 3.0f + (rng.uniformf() - 0.5f) * 0.49f, z = -2.0f + (rng.uniformf() - 0.5f) * 0.49f;
        const glm::vec3 q(3.0f + (rng.uniformf() - 0.5f) * 0.3f, 3.0f, -2.0f + (rng.uniformf() - 0.5f) * 0.3f);
        leaks += scene_visible(glm::vec3(x, 1.495f, z), glm::vec3(0, -1, 0), SCENE_BVH_NO_TRIANGLE, q) ? 1 : 0;
        acne += scene_visible(glm::vec3(x, 1.505f, z), glm::vec3(0, 1, 0), SCENE_BVH_NO_TRIANGLE, q) ? 0 : 1;
    }
    CHECK(leaks == 0);
    CHECK(acne == 0);
}

TEST_CASE("Shared edges, diagonals and corners of a box are no holes", "[bvh]")
{
    Soup soup;
    add_object(soup, ShapeType::box, glm::vec3(1.0f), 0.0f, 0, glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 0.0f));
    vgb_test::bind_bvh(soup.v0, soup.v1, soup.v2);
    int misses = 0, total = 0;
    for (int i = 0; i <= 64; ++i)
    {
        const float t = -0.5f + float(i) / 64.0f;
        // Both face diagonals, the face's border and the box's edges, for rays along z.
        for (const glm::vec2& xy : {glm::vec2(t, t), glm::vec2(t, -t), glm::vec2(t, 0.5f), glm::vec2(-0.5f, t), glm::vec2(0.5f, 0.5f)})
        {
            ++total;
            const bool miss = scene_visible(glm::vec3(xy, 3.0f), glm::vec3(0, 0, 1), SCENE_BVH_NO_TRIANGLE, glm::vec3(xy, -3.0f));
            if (miss) FAIL_CHECK("ray along z through " << xy.x << " " << xy.y << " missed");
            misses += miss ? 1 : 0;
        }
        // Diagonal rays through the box's vertical edges (not at t = 0.5: a ray in the plane of the
        // top face is lifted off it by the origin offset, which is right).
        if (i == 64) continue;
        ++total;
        const bool miss = scene_visible(glm::vec3(-3.0f, t, -3.0f), glm::vec3(0, 1, 0), SCENE_BVH_NO_TRIANGLE, glm::vec3(3.0f, t, 3.0f));
        if (miss) FAIL_CHECK("diagonal ray at height " << t << " missed");
        misses += miss ? 1 : 0;
    }
    CHECK(total == 65 * 5 + 64);
    CHECK(misses == 0);
}

TEST_CASE("Bad input and malformed BVHs end with a defined answer", "[bvh][adversarial]")
{
    // Empty scene: everything visible.
    vgb_test::bind_bvh({}, {}, {});
    REQUIRE(vgb_test::g_nodes.size() == 1);
    CHECK(scene_visible(glm::vec3(0.0f), glm::vec3(0, 1, 0), SCENE_BVH_NO_TRIANGLE, glm::vec3(1.0f)));
    // Non-finite points: not visible (the light sample is dropped), and no hang.
    const float nan = std::nanf("");
    const float inf = INFINITY;
    Soup soup;
    add_object(soup, ShapeType::box, glm::vec3(1.0f), 0.0f, 0, glm::vec3(0.0f));
    vgb_test::bind_bvh(soup.v0, soup.v1, soup.v2);
    CHECK_FALSE(scene_visible(glm::vec3(nan, 0, 0), glm::vec3(0, 1, 0), 0u, glm::vec3(1.0f)));
    CHECK_FALSE(scene_visible(glm::vec3(0, 2, 0), glm::vec3(0, 1, 0), 0u, glm::vec3(inf, 0, 0)));
    // A NaN normal still gives a finite origin-free answer (no hang either way).
    (void)scene_visible(glm::vec3(0, 2, 0), glm::vec3(nan), 0u, glm::vec3(0, 3, 0));
    // Zero-length segment: nothing in between.
    CHECK(scene_visible(glm::vec3(0, 2, 0), glm::vec3(0, 1, 0), SCENE_BVH_NO_TRIANGLE, glm::vec3(0, 2, 0)));

    // A node that is its own child (a cycle): the step bound ends the walk, answer "occluded".
    SceneBvhNode loop;
    loop.bounds_min = glm::vec4(-10.0f, -10.0f, -10.0f, as_float(0u));
    loop.bounds_max = glm::vec4(10.0f, 10.0f, 10.0f, as_float(0u));
    vgb_test::g_nodes.assign(2, loop);
    vgb_test::g_tris.clear();
    CHECK_FALSE(scene_visible(glm::vec3(0.0f), glm::vec3(0, 1, 0), SCENE_BVH_NO_TRIANGLE, glm::vec3(1.0f)));
    // A leaf claiming more triangles than SCENE_BVH_MAX_LEAF reads at most that many, in range or not.
    SceneBvhNode leaf = loop;
    leaf.bounds_max.w = as_float(1000000u);
    vgb_test::g_nodes.assign(1, leaf);
    CHECK(scene_visible(glm::vec3(0.0f), glm::vec3(0, 1, 0), SCENE_BVH_NO_TRIANGLE, glm::vec3(1.0f)));
}
