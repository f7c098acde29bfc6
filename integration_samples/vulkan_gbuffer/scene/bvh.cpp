// bvh.cpp - the shadow-ray BVH, built on the host every frame the geometry moves (scenes are a
// few thousand triangles). Layout and traversal: shaders/scene_bvh.h.
#include "geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace vgb {
namespace {

struct Box
{
    glm::vec3 lo{std::numeric_limits<float>::max()};
    glm::vec3 hi{-std::numeric_limits<float>::max()};
    void grow(const glm::vec3& p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    void grow(const Box& b) { lo = glm::min(lo, b.lo); hi = glm::max(hi, b.hi); }
    bool empty() const { return lo.x > hi.x; }
    float area() const
    {
        if (empty()) return 0.0f;
        const glm::vec3 e = hi - lo;
        return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
    }
};

constexpr uint32_t kLeafSize = 4;        // triangles per leaf the builder aims at (<= SCENE_BVH_MAX_LEAF)
constexpr uint32_t kSahLevels = 8;       // levels split by binned SAH, then object median
constexpr int kBins = 12;                // SAH bins (Wald 2007, "On fast Construction of SAH-based BVHs")

float as_float(uint32_t u)
{
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

struct Builder
{
    const std::vector<glm::vec3>& v0;
    const std::vector<glm::vec3>& v1;
    const std::vector<glm::vec3>& v2;
    std::vector<uint32_t> order;        // triangle indices, permuted into leaf order
    std::vector<glm::vec3> centroid;
    std::vector<Box> tri_box;
    std::vector<SceneBvhNode>& nodes;
    BvhBuildStats stats;

    void write_node(uint32_t index, const Box& b, uint32_t first, uint32_t count)
    {
        // Pad by a relative 1e-6 of the coordinates (and 1e-7 m absolute) so a triangle lying
        // in a box face is never lost to rounding in the slab test.
        const glm::vec3 pad = glm::max(glm::abs(b.lo), glm::abs(b.hi)) * 1e-6f + glm::vec3(1e-7f);
        SceneBvhNode& n = nodes[index];
        n.bounds_min = glm::vec4(b.lo - pad, as_float(first));
        n.bounds_max = glm::vec4(b.hi + pad, as_float(count));
    }

    // Splits order[begin, end) into two non-empty halves; returns the split point.
    uint32_t split(uint32_t begin, uint32_t end, uint32_t depth, const Box& cbox)
    {
        const glm::vec3 ext = cbox.hi - cbox.lo;
        int axis = (ext.y > ext.x) ? 1 : 0;
        if (ext.z > ext[axis]) axis = 2;
        const uint32_t count = end - begin;
        if (depth < kSahLevels && ext[axis] > 0.0f)
        {
            Box bin_box[kBins];
            uint32_t bin_count[kBins] = {};
            // In double and clamped before the conversion: a tiny extent makes `scale` huge (or
            // infinite), and converting an out-of-range float to int is undefined behaviour.
            const double scale = double(kBins) / double(ext[axis]);
            auto bin_of = [&](uint32_t t) {
                const double b = (double(centroid[t][axis]) - double(cbox.lo[axis])) * scale;
                if (!(b > 0.0)) return 0;
                return b >= double(kBins - 1) ? kBins - 1 : int(b);
            };
            for (uint32_t i = begin; i < end; ++i)
            {
                const int b = bin_of(order[i]);
                bin_box[b].grow(tri_box[order[i]]);
                ++bin_count[b];
            }
            // Cost of splitting after bin k: area(left) n_left + area(right) n_right.
            float right_area[kBins];
            uint32_t right_count[kBins];
            Box acc;
            uint32_t n = 0;
            for (int k = kBins - 1; k > 0; --k)
            {
                acc.grow(bin_box[k]);
                n += bin_count[k];
                right_area[k] = acc.area();
                right_count[k] = n;
            }
            Box left;
            uint32_t nl = 0;
            float best = std::numeric_limits<float>::max();
            int best_k = -1;
            for (int k = 1; k < kBins; ++k)
            {
                left.grow(bin_box[k - 1]);
                nl += bin_count[k - 1];
                if (nl == 0 || right_count[k] == 0) continue;
                const float c = left.area() * float(nl) + right_area[k] * float(right_count[k]);
                if (c < best) { best = c; best_k = k; }
            }
            if (best_k > 0)
            {
                auto mid = std::partition(order.begin() + begin, order.begin() + end,
                                          [&](uint32_t t) { return bin_of(t) < best_k; });
                const uint32_t m = uint32_t(mid - order.begin());
                if (m > begin && m < end) return m;
            }
        }
        // Object median along the widest centroid axis: halves the count, which bounds the depth.
        const uint32_t m = begin + count / 2;
        std::nth_element(order.begin() + begin, order.begin() + m, order.begin() + end,
                         [&](uint32_t a, uint32_t b) { return centroid[a][axis] < centroid[b][axis]; });
        return m;
    }

    void build(uint32_t index, uint32_t begin, uint32_t end, uint32_t depth)
    {
        Box b, cbox;
        for (uint32_t i = begin; i < end; ++i)
        {
            b.grow(tri_box[order[i]]);
            cbox.grow(centroid[order[i]]);
        }
        stats.depth = std::max(stats.depth, depth);
        const uint32_t count = end - begin;
        if (count <= kLeafSize)
        {
            write_node(index, b, begin, count);
            stats.max_leaf = std::max(stats.max_leaf, count);
            return;
        }
        const uint32_t m = split(begin, end, depth, cbox);
        const uint32_t left = uint32_t(nodes.size());
        nodes.resize(nodes.size() + 2);
        write_node(index, b, left, 0);
        build(left, begin, m, depth + 1);
        build(left + 1, m, end, depth + 1);
    }
};

}  // namespace

void build_bvh(const std::vector<glm::vec3>& v0, const std::vector<glm::vec3>& v1, const std::vector<glm::vec3>& v2,
               std::vector<SceneBvhNode>& nodes, std::vector<SceneBvhTriangle>& tris, BvhBuildStats* stats)
{
    nodes.clear();
    tris.clear();
    const uint32_t n = uint32_t(std::min({v0.size(), v1.size(), v2.size()}));
    Builder b{v0, v1, v2, {}, {}, {}, nodes, {}};
    nodes.resize(1);
    if (n == 0)
    {
        // Empty box: lo > hi, no ray touches it (scene_ray_box).
        nodes[0].bounds_min = glm::vec4(1.0f, 1.0f, 1.0f, as_float(0));
        nodes[0].bounds_max = glm::vec4(-1.0f, -1.0f, -1.0f, as_float(0));
        if (stats) *stats = BvhBuildStats{};
        return;
    }
    b.order.resize(n);
    b.centroid.resize(n);
    b.tri_box.resize(n);
    for (uint32_t i = 0; i < n; ++i)
    {
        b.order[i] = i;
        b.centroid[i] = (v0[i] + v1[i] + v2[i]) * (1.0f / 3.0f);
        b.tri_box[i].grow(v0[i]);
        b.tri_box[i].grow(v1[i]);
        b.tri_box[i].grow(v2[i]);
    }
    nodes.reserve(2 * size_t(n));
    b.build(0, 0, n, 0);
    tris.resize(n);
    for (uint32_t i = 0; i < n; ++i)
    {
        const uint32_t t = b.order[i];
        tris[i].v0 = glm::vec4(v0[t], as_float(t));
        tris[i].v1 = glm::vec4(v1[t], 0.0f);
        tris[i].v2 = glm::vec4(v2[t], 0.0f);
    }
    if (stats) *stats = b.stats;
}

}  // namespace vgb
