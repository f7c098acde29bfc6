// acceleration_structure.cpp - see acceleration_structure.hpp. Reads top to bottom: buffers and
// handles, the two builds in one command buffer, teardown.
#include "acceleration_structure.hpp"

#include <chrono>
#include <cstring>

namespace vgb {

namespace {
constexpr VkBufferUsageFlags kInputUsage =
    VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
constexpr VkBufferUsageFlags kStorageUsage =
    VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
constexpr VkBufferUsageFlags kScratchUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
static_assert(sizeof(SceneBvhTriangle) == 3 * 16, "three float4 vertices, 16 bytes apart");
}  // namespace

AccelerationStructure::AccelerationStructure(Context& ctx) : ctx_(ctx) {
    if (!ctx_.ray_query) throw VulkanError("acceleration structures need a device with ray queries enabled");
}

AccelerationStructure::~AccelerationStructure() {
    vkDeviceWaitIdle(ctx_.device);
    for (Level* l : {&tlas_, &blas_}) {
        if (l->handle) ctx_.as.destroy(ctx_.device, l->handle, nullptr);
        ctx_.destroy(l->storage);
    }
    ctx_.destroy(vertices_);
    ctx_.destroy(instance_);
    ctx_.destroy(scratch_);
}

void AccelerationStructure::ensure_buffer(Buffer& b, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible) {
    if (b.buffer && b.size >= size) return;
    ctx_.destroy(b);
    b = ctx_.create_buffer(size, usage, host_visible);
}

// A structure of `type` over at least `size` bytes; a larger need replaces the handle (the
// previous frame has finished: every frame waits for its fence).
void AccelerationStructure::ensure(Level& level, VkAccelerationStructureTypeKHR type, VkDeviceSize size) {
    if (level.handle && level.capacity >= size) return;
    if (level.handle) ctx_.as.destroy(ctx_.device, level.handle, nullptr);
    ctx_.destroy(level.storage);
    level.storage = ctx_.create_buffer(size, kStorageUsage, false);
    level.capacity = size;
    VkAccelerationStructureCreateInfoKHR ci{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR};
    ci.buffer = level.storage.buffer;
    ci.size = size;
    ci.type = type;
    VGB_VK(ctx_.as.create(ctx_.device, &ci, nullptr, &level.handle));
}

bool AccelerationStructure::build(const std::vector<SceneBvhTriangle>& triangles) {
    if (built_ && triangles.size() == last_.size() &&
        (triangles.empty() || std::memcmp(triangles.data(), last_.data(), triangles.size() * sizeof(SceneBvhTriangle)) == 0))
        return false;
    const auto t0 = std::chrono::steady_clock::now();
    const uint32_t count = static_cast<uint32_t>(triangles.size());

    // ---- inputs: the triangles as vertices, and one identity instance ------------------------
    ensure_buffer(vertices_, std::max<VkDeviceSize>(16, triangles.size() * sizeof(SceneBvhTriangle)), kInputUsage, true);
    if (count) std::memcpy(vertices_.mapped, triangles.data(), triangles.size() * sizeof(SceneBvhTriangle));

    VkAccelerationStructureGeometryKHR tri_geometry{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
    tri_geometry.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
    tri_geometry.flags = 0;  // not opaque: the shader sees every candidate and skips the origin's triangle
    auto& tg = tri_geometry.geometry.triangles;
    tg = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR};
    tg.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
    tg.vertexData.deviceAddress = ctx_.device_address(vertices_);
    tg.vertexStride = 16;
    tg.maxVertex = count ? 3 * count - 1 : 0;
    tg.indexType = VK_INDEX_TYPE_NONE_KHR;

    VkAccelerationStructureBuildGeometryInfoKHR blas_info{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR};
    blas_info.type = VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR;
    blas_info.flags = VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR;
    blas_info.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
    blas_info.geometryCount = 1;
    blas_info.pGeometries = &tri_geometry;
    VkAccelerationStructureBuildSizesInfoKHR blas_size{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR};
    ctx_.as.build_sizes(ctx_.device, VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &blas_info, &count, &blas_size);
    ensure(blas_, VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, blas_size.accelerationStructureSize);

    VkAccelerationStructureDeviceAddressInfoKHR ai{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR};
    ai.accelerationStructure = blas_.handle;
    VkAccelerationStructureInstanceKHR instance{};
    instance.transform.matrix[0][0] = instance.transform.matrix[1][1] = instance.transform.matrix[2][2] = 1.0f;
    instance.mask = 0xff;
    instance.flags = VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR;  // two-sided, as scene_ray_triangle
    instance.accelerationStructureReference = ctx_.as.device_address(ctx_.device, &ai);
    ensure_buffer(instance_, sizeof(instance), kInputUsage, true);
    std::memcpy(instance_.mapped, &instance, sizeof(instance));

    VkAccelerationStructureGeometryKHR inst_geometry{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
    inst_geometry.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
    inst_geometry.geometry.instances = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR};
    inst_geometry.geometry.instances.data.deviceAddress = ctx_.device_address(instance_);
    VkAccelerationStructureBuildGeometryInfoKHR tlas_info = blas_info;
    tlas_info.type = VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR;
    tlas_info.pGeometries = &inst_geometry;
    const uint32_t one = 1;
    VkAccelerationStructureBuildSizesInfoKHR tlas_size{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR};
    ctx_.as.build_sizes(ctx_.device, VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &tlas_info, &one, &tlas_size);
    ensure(tlas_, VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, tlas_size.accelerationStructureSize);

    // ---- scratch: one buffer for both builds (one after the other), aligned as the device asks
    const VkDeviceSize align = ctx_.as_scratch_alignment;
    const VkDeviceSize scratch = std::max(blas_size.buildScratchSize, tlas_size.buildScratchSize) + align;
    ensure_buffer(scratch_, scratch, kScratchUsage, false);
    const VkDeviceAddress scratch_address = (ctx_.device_address(scratch_) + align - 1) / align * align;

    // ---- the builds: bottom, barrier, top, barrier to the compute passes' ray queries ----------
    VkCommandBuffer cmd = ctx_.begin_commands();
    blas_info.dstAccelerationStructure = blas_.handle;
    blas_info.scratchData.deviceAddress = scratch_address;
    VkAccelerationStructureBuildRangeInfoKHR blas_range{count, 0, 0, 0};
    const VkAccelerationStructureBuildRangeInfoKHR* blas_ranges = &blas_range;
    ctx_.as.cmd_build(cmd, 1, &blas_info, &blas_ranges);
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_ACCELERATION_STRUCTURE_WRITE_BIT_KHR;
    mb.dstAccessMask = VK_ACCESS_ACCELERATION_STRUCTURE_READ_BIT_KHR | VK_ACCESS_ACCELERATION_STRUCTURE_WRITE_BIT_KHR;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ACCELERATION_STRUCTURE_BUILD_BIT_KHR, VK_PIPELINE_STAGE_ACCELERATION_STRUCTURE_BUILD_BIT_KHR,
                         0, 1, &mb, 0, nullptr, 0, nullptr);
    tlas_info.dstAccelerationStructure = tlas_.handle;
    tlas_info.scratchData.deviceAddress = scratch_address;  // reused after the barrier above
    VkAccelerationStructureBuildRangeInfoKHR tlas_range{1, 0, 0, 0};
    const VkAccelerationStructureBuildRangeInfoKHR* tlas_ranges = &tlas_range;
    ctx_.as.cmd_build(cmd, 1, &tlas_info, &tlas_ranges);
    mb.dstAccessMask = VK_ACCESS_ACCELERATION_STRUCTURE_READ_BIT_KHR;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ACCELERATION_STRUCTURE_BUILD_BIT_KHR, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &mb, 0,
                         nullptr, 0, nullptr);
    ctx_.submit_and_wait(cmd);

    last_ = triangles;
    built_ = true;
    ++builds_;
    last_build_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return true;
}

}  // namespace vgb
