// acceleration_structure.hpp - the ray-query build's shadow-ray geometry (--shadow-rays
// ray-query): one bottom-level acceleration structure over the BVH's own triangle array
// (SceneFrameData::bvh_triangles, so primitive i is SceneBvhTriangle i and the shaders skip the
// origin's triangle by its index, as scene_bvh_any_hit does) and one top-level structure with one
// identity instance. The triangles are read in place: each SceneBvhTriangle is three float4
// (xyz + an unused w), i.e. non-indexed R32G32B32_SFLOAT vertices 16 bytes apart.
//
// Rebuilt only when the triangles change (an animated object): a static scene builds once.
// Build inputs live in host-visible memory (written before the submission, so no upload
// barrier); the build ends with a barrier that makes the structure visible to compute shaders.
#pragma once

#include "scene_gpu.hpp"  // SceneBvhTriangle (48 bytes: three float4)
#include "vk_context.hpp"

#include <vector>

namespace vgb {

class AccelerationStructure {
public:
    explicit AccelerationStructure(Context& ctx);
    ~AccelerationStructure();
    AccelerationStructure(const AccelerationStructure&) = delete;
    AccelerationStructure& operator=(const AccelerationStructure&) = delete;

    // Builds both levels over `triangles` unless they equal the last build's; true when it built.
    // A new top-level handle (the first build, or a larger triangle count) changes tlas().
    bool build(const std::vector<SceneBvhTriangle>& triangles);
    VkAccelerationStructureKHR tlas() const { return tlas_.handle; }
    uint32_t builds() const { return builds_; }
    double last_build_ms() const { return last_build_ms_; }  // host wall time of the last build (submit + wait)

private:
    struct Level {
        VkAccelerationStructureKHR handle = VK_NULL_HANDLE;
        Buffer storage;
        VkDeviceSize capacity = 0;  // bytes of `storage` the handle was created over
    };
    Context& ctx_;
    Level blas_, tlas_;
    Buffer vertices_, instance_, scratch_;
    std::vector<SceneBvhTriangle> last_;
    bool built_ = false;
    uint32_t builds_ = 0;
    double last_build_ms_ = 0.0;

    void ensure(Level& level, VkAccelerationStructureTypeKHR type, VkDeviceSize size);
    void ensure_buffer(Buffer& b, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible);
};

}  // namespace vgb
