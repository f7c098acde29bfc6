// vk_context.hpp - the Vulkan objects every pass shares: instance (optionally with the Khronos
// validation layer and synchronization validation), the physical device chosen by --device, one
// logical device with one graphics+compute queue, a command pool, and small helpers for buffers,
// images and one-shot submissions. Headless: no surface, no swapchain.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace vgb {

// A Vulkan call failed; the message names the call and the VkResult.
struct VulkanError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

[[noreturn]] void vk_fail(const char* call, VkResult r);
#define VGB_VK(call)                                         \
    do {                                                     \
        VkResult vgb_r_ = (call);                            \
        if (vgb_r_ != VK_SUCCESS) ::vgb::vk_fail(#call, vgb_r_); \
    } while (0)

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;  // host-visible buffers stay mapped
};

struct Image {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
};

struct ContextOptions {
    bool validate = false;   // VK_LAYER_KHRONOS_validation + synchronization validation
    std::string device;      // "" = first suitable; a number = index; else a name substring
    bool ray_query = false;  // enable VK_KHR_ray_query (+ acceleration structures) where the device has it
};

// The VK_KHR_acceleration_structure entry points (device functions: the loader does not export
// them), loaded when ray queries are enabled.
struct AccelerationStructureFunctions {
    PFN_vkCreateAccelerationStructureKHR create = nullptr;
    PFN_vkDestroyAccelerationStructureKHR destroy = nullptr;
    PFN_vkGetAccelerationStructureBuildSizesKHR build_sizes = nullptr;
    PFN_vkCmdBuildAccelerationStructuresKHR cmd_build = nullptr;
    PFN_vkGetAccelerationStructureDeviceAddressKHR device_address = nullptr;
};

class Context {
public:
    explicit Context(const ContextOptions& options);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties props{};
    std::string driver;  // VkPhysicalDeviceDriverProperties: name and info
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    VkCommandPool command_pool = VK_NULL_HANDLE;
    bool timestamps = false;  // the queue writes timestamps
    // Ray queries: asked for (ContextOptions::ray_query) and the device has VK_KHR_ray_query,
    // VK_KHR_acceleration_structure and bufferDeviceAddress; then `as` holds their functions.
    bool ray_query = false;
    std::string ray_query_missing;  // why not, when asked for and not enabled
    AccelerationStructureFunctions as;
    uint32_t as_scratch_alignment = 1;  // minAccelerationStructureScratchOffsetAlignment
    double timestamp_period_ns = 1.0;

    // ERROR + WARNING messages the validation layer reported so far (0 without --validate).
    size_t validation_messages() const { return messages_.load(); }

    // Device-local buffers are filled and read through staging buffers (upload/download). A
    // usage with VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT gets memory with a device address.
    Buffer create_buffer(VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible);
    VkDeviceAddress device_address(const Buffer& b) const;
    void destroy(Buffer& b);
    void upload(Buffer& dst, const void* data, VkDeviceSize size);
    void download(const Buffer& src, void* data, VkDeviceSize size);
    Image create_image(uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
                       VkImageAspectFlags aspect);
    void destroy(Image& i);

    VkCommandBuffer begin_commands();
    // Ends, submits and waits (bounded: 120 s, then throws instead of hanging).
    void submit_and_wait(VkCommandBuffer cmd);

private:
    uint32_t memory_type(uint32_t bits, VkMemoryPropertyFlags flags) const;
    std::atomic<size_t> messages_{0};
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
    static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT types,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                     void* user);
};

}  // namespace vgb
