// vk_context.cpp - see vk_context.hpp. Reads top to bottom: errors, messenger, instance, device
// selection, device, memory helpers, submission, teardown.
#include "vk_context.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <sstream>
#include <type_traits>

namespace vgb {

namespace {
constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr uint64_t kFenceTimeoutNs = 120ull * 1000 * 1000 * 1000;  // a hung GPU throws, never blocks forever

bool is_number(const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}
std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}
}  // namespace

void vk_fail(const char* call, VkResult r) {
    std::ostringstream os;
    os << call << " failed with VkResult " << static_cast<int>(r);
    throw VulkanError(os.str());
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* user) {
    if (severity & (VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT)) {
        static_cast<Context*>(user)->messages_.fetch_add(1);
        std::fprintf(stderr, "[validation %s] %s\n",
                     (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "ERROR" : "WARNING",
                     data && data->pMessage ? data->pMessage : "");
    }
    return VK_FALSE;
}

Context::Context(const ContextOptions& options) {
    // ---- instance: Vulkan 1.3 (dynamic rendering is core there), no surface extensions ----------
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "pdfsim_vulkan_gbuffer";
    app.apiVersion = VK_API_VERSION_1_3;

    std::vector<const char*> layers, extensions;
    VkDebugUtilsMessengerCreateInfoEXT messenger{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger.pfnUserCallback = on_message;
    messenger.pUserData = this;
    // Synchronization validation finds missing barriers between the passes (the layer's own
    // feature switch; VkValidationFeaturesEXT comes with the layer's VK_EXT_validation_features).
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    features.pNext = &messenger;
    if (options.validate) {
        uint32_t n = 0;
        vkEnumerateInstanceLayerProperties(&n, nullptr);
        std::vector<VkLayerProperties> have(n);
        vkEnumerateInstanceLayerProperties(&n, have.data());
        if (std::none_of(have.begin(), have.end(), [](const VkLayerProperties& l) { return std::strcmp(l.layerName, kValidationLayer) == 0; }))
            throw VulkanError("--validate: VK_LAYER_KHRONOS_validation is not installed (Debian: apt-get install vulkan-validationlayers)");
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
    }
    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pNext = options.validate ? &features : nullptr;
    ici.pApplicationInfo = &app;
    ici.enabledLayerCount = static_cast<uint32_t>(layers.size());
    ici.ppEnabledLayerNames = layers.data();
    ici.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    ici.ppEnabledExtensionNames = extensions.data();
    VkResult r = vkCreateInstance(&ici, nullptr, &instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw VulkanError("no Vulkan 1.3 driver: install mesa-vulkan-drivers (lavapipe) or a GPU driver");
    if (r != VK_SUCCESS) vk_fail("vkCreateInstance", r);
    if (options.validate) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
        if (!create) throw VulkanError("vkCreateDebugUtilsMessengerEXT is missing");
        VGB_VK(create(instance, &messenger, nullptr, &messenger_));
    }

    // ---- physical device: --device N (index) or a name substring; else the first suitable -------
    uint32_t count = 0;
    VGB_VK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
    std::vector<VkPhysicalDevice> devices(count);
    VGB_VK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
    auto suitable = [](VkPhysicalDevice d, uint32_t* family) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(d, &p);
        if (p.apiVersion < VK_API_VERSION_1_3) return false;
        uint32_t n = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(d, &n, nullptr);
        std::vector<VkQueueFamilyProperties> q(n);
        vkGetPhysicalDeviceQueueFamilyProperties(d, &n, q.data());
        for (uint32_t i = 0; i < n; ++i)
            if ((q[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) && (q[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) {
                *family = i;
                return true;
            }
        return false;
    };
    std::string names;
    for (uint32_t i = 0; i < count && !physical; ++i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devices[i], &p);
        names += "\n  " + std::to_string(i) + ": " + p.deviceName;
        bool wanted = options.device.empty() ||
                      (is_number(options.device) ? std::stoul(options.device) == i
                                                 : lower(p.deviceName).find(lower(options.device)) != std::string::npos);
        uint32_t family = 0;
        if (wanted && suitable(devices[i], &family)) {
            physical = devices[i];
            queue_family = family;
        }
    }
    if (!physical) {
        for (uint32_t i = 0; i < count; ++i) {  // finish the list for the message
            VkPhysicalDeviceProperties p;
            vkGetPhysicalDeviceProperties(devices[i], &p);
            if (names.find("\n  " + std::to_string(i) + ":") == std::string::npos) names += "\n  " + std::to_string(i) + ": " + p.deviceName;
        }
        throw VulkanError("no Vulkan 1.3 device with a graphics+compute queue matches --device '" + options.device +
                          "'; devices:" + (names.empty() ? std::string(" none") : names));
    }
    vkGetPhysicalDeviceProperties(physical, &props);
    VkPhysicalDeviceDriverProperties drv{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    p2.pNext = &drv;
    vkGetPhysicalDeviceProperties2(physical, &p2);
    driver = std::string(drv.driverName) + " " + drv.driverInfo;
    uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> qf(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &nq, qf.data());
    timestamps = qf[queue_family].timestampValidBits > 0 && props.limits.timestampComputeAndGraphics;
    timestamp_period_ns = props.limits.timestampPeriod;

    // ---- device: dynamic rendering (1.3 core); ray queries where asked for and present -------
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 have{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    have.pNext = &f13;
    vkGetPhysicalDeviceFeatures2(physical, &have);
    if (!f13.dynamicRendering) throw VulkanError(std::string(props.deviceName) + " lacks dynamicRendering");
    VkPhysicalDeviceVulkan13Features want13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    want13.dynamicRendering = VK_TRUE;
    VkPhysicalDeviceFeatures2 want{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    want.pNext = &want13;
    // Ray queries (--shadow-rays): the extensions, then their features and bufferDeviceAddress
    // (acceleration structure builds read their inputs by device address).
    std::vector<const char*> device_extensions;
    VkPhysicalDeviceVulkan12Features want12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceAccelerationStructureFeaturesKHR want_as{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
    VkPhysicalDeviceRayQueryFeaturesKHR want_rq{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
    if (options.ray_query) {
        uint32_t n = 0;
        VGB_VK(vkEnumerateDeviceExtensionProperties(physical, nullptr, &n, nullptr));
        std::vector<VkExtensionProperties> exts(n);
        VGB_VK(vkEnumerateDeviceExtensionProperties(physical, nullptr, &n, exts.data()));
        const char* needed[] = {VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME, VK_KHR_RAY_QUERY_EXTENSION_NAME,
                                VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME};
        for (const char* e : needed)
            if (std::none_of(exts.begin(), exts.end(), [e](const VkExtensionProperties& x) { return std::strcmp(x.extensionName, e) == 0; }))
                ray_query_missing += std::string(ray_query_missing.empty() ? "" : ", ") + e;
        if (ray_query_missing.empty()) {
            VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
            VkPhysicalDeviceAccelerationStructureFeaturesKHR fas{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
            VkPhysicalDeviceRayQueryFeaturesKHR frq{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
            f12.pNext = &fas;
            fas.pNext = &frq;
            VkPhysicalDeviceFeatures2 have_rq{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
            have_rq.pNext = &f12;
            vkGetPhysicalDeviceFeatures2(physical, &have_rq);
            if (!f12.bufferDeviceAddress) ray_query_missing = "bufferDeviceAddress";
            if (!fas.accelerationStructure) ray_query_missing = "accelerationStructure";
            if (!frq.rayQuery) ray_query_missing = "rayQuery";
        }
        if (ray_query_missing.empty()) {
            ray_query = true;
            device_extensions.assign(std::begin(needed), std::end(needed));
            want12.bufferDeviceAddress = VK_TRUE;
            want_as.accelerationStructure = VK_TRUE;
            want_rq.rayQuery = VK_TRUE;
            want13.pNext = &want12;
            want12.pNext = &want_as;
            want_as.pNext = &want_rq;
            VkPhysicalDeviceAccelerationStructurePropertiesKHR asp{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR};
            VkPhysicalDeviceProperties2 ap{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
            ap.pNext = &asp;
            vkGetPhysicalDeviceProperties2(physical, &ap);
            as_scratch_alignment = std::max<uint32_t>(1, asp.minAccelerationStructureScratchOffsetAlignment);
        }
    }
    float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = queue_family;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &want;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = static_cast<uint32_t>(device_extensions.size());
    dci.ppEnabledExtensionNames = device_extensions.data();
    VGB_VK(vkCreateDevice(physical, &dci, nullptr, &device));
    vkGetDeviceQueue(device, queue_family, 0, &queue);
    if (ray_query) {
        auto load = [&](auto& fn, const char* name) {
            fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(vkGetDeviceProcAddr(device, name));
            if (!fn) throw VulkanError(std::string(name) + " is missing although " VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME " is enabled");
        };
        load(as.create, "vkCreateAccelerationStructureKHR");
        load(as.destroy, "vkDestroyAccelerationStructureKHR");
        load(as.build_sizes, "vkGetAccelerationStructureBuildSizesKHR");
        load(as.cmd_build, "vkCmdBuildAccelerationStructuresKHR");
        load(as.device_address, "vkGetAccelerationStructureDeviceAddressKHR");
    }
    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = queue_family;
    VGB_VK(vkCreateCommandPool(device, &pci, nullptr, &command_pool));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VGB_VK(vkCreateFence(device, &fci, nullptr, &fence_));
}

Context::~Context() {
    if (device) {
        vkDeviceWaitIdle(device);
        vkDestroyFence(device, fence_, nullptr);
        vkDestroyCommandPool(device, command_pool, nullptr);
        vkDestroyDevice(device, nullptr);
    }
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance, messenger_, nullptr);
    }
    if (instance) vkDestroyInstance(instance, nullptr);
}

uint32_t Context::memory_type(uint32_t bits, VkMemoryPropertyFlags flags) const {
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(physical, &mp);
    for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & flags) == flags) return i;
    throw VulkanError("no memory type with the needed properties");
}

Buffer Context::create_buffer(VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible) {
    Buffer b;
    b.size = std::max<VkDeviceSize>(size, 16);
    VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bci.size = b.size;
    bci.usage = usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VGB_VK(vkCreateBuffer(device, &bci, nullptr, &b.buffer));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, b.buffer, &req);
    VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
    flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
    if (usage & VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT) mai.pNext = &flags;
    mai.allocationSize = req.size;
    mai.memoryTypeIndex = memory_type(req.memoryTypeBits, host_visible ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                                                        : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VGB_VK(vkAllocateMemory(device, &mai, nullptr, &b.memory));
    VGB_VK(vkBindBufferMemory(device, b.buffer, b.memory, 0));
    if (host_visible) VGB_VK(vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
    return b;
}

VkDeviceAddress Context::device_address(const Buffer& b) const {
    VkBufferDeviceAddressInfo info{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
    info.buffer = b.buffer;
    return vkGetBufferDeviceAddress(device, &info);
}

void Context::destroy(Buffer& b) {
    if (b.buffer) vkDestroyBuffer(device, b.buffer, nullptr);
    if (b.memory) vkFreeMemory(device, b.memory, nullptr);
    b = Buffer{};
}

void Context::upload(Buffer& dst, const void* data, VkDeviceSize size) {
    if (size == 0) return;
    if (dst.mapped) {
        std::memcpy(dst.mapped, data, size);
        return;
    }
    Buffer staging = create_buffer(size, 0, true);
    std::memcpy(staging.mapped, data, size);
    VkCommandBuffer cmd = begin_commands();
    VkBufferCopy region{0, 0, size};
    vkCmdCopyBuffer(cmd, staging.buffer, dst.buffer, 1, &region);
    submit_and_wait(cmd);
    destroy(staging);
}

void Context::download(const Buffer& src, void* data, VkDeviceSize size) {
    if (size == 0) return;
    if (src.mapped) {
        std::memcpy(data, src.mapped, size);
        return;
    }
    Buffer staging = create_buffer(size, 0, true);
    VkCommandBuffer cmd = begin_commands();
    VkBufferCopy region{0, 0, size};
    vkCmdCopyBuffer(cmd, src.buffer, staging.buffer, 1, &region);
    submit_and_wait(cmd);
    std::memcpy(data, staging.mapped, size);
    destroy(staging);
}

Image Context::create_image(uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect) {
    Image im;
    im.format = format;
    VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ici.imageType = VK_IMAGE_TYPE_2D;
    ici.format = format;
    ici.extent = {width, height, 1};
    ici.mipLevels = 1;
    ici.arrayLayers = 1;
    ici.samples = VK_SAMPLE_COUNT_1_BIT;
    ici.tiling = VK_IMAGE_TILING_OPTIMAL;
    ici.usage = usage;
    ici.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VGB_VK(vkCreateImage(device, &ici, nullptr, &im.image));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device, im.image, &req);
    VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    mai.allocationSize = req.size;
    mai.memoryTypeIndex = memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VGB_VK(vkAllocateMemory(device, &mai, nullptr, &im.memory));
    VGB_VK(vkBindImageMemory(device, im.image, im.memory, 0));
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = im.image;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = format;
    vci.subresourceRange = {aspect, 0, 1, 0, 1};
    VGB_VK(vkCreateImageView(device, &vci, nullptr, &im.view));
    return im;
}

void Context::destroy(Image& im) {
    if (im.view) vkDestroyImageView(device, im.view, nullptr);
    if (im.image) vkDestroyImage(device, im.image, nullptr);
    if (im.memory) vkFreeMemory(device, im.memory, nullptr);
    im = Image{};
}

VkCommandBuffer Context::begin_commands() {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = command_pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    VGB_VK(vkAllocateCommandBuffers(device, &ai, &cmd));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VGB_VK(vkBeginCommandBuffer(cmd, &bi));
    return cmd;
}

void Context::submit_and_wait(VkCommandBuffer cmd) {
    VGB_VK(vkEndCommandBuffer(cmd));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    VGB_VK(vkQueueSubmit(queue, 1, &si, fence_));
    VkResult r = vkWaitForFences(device, 1, &fence_, VK_TRUE, kFenceTimeoutNs);
    if (r == VK_TIMEOUT) throw VulkanError("the GPU did not finish within 120 s");
    if (r != VK_SUCCESS) vk_fail("vkWaitForFences", r);
    VGB_VK(vkResetFences(device, 1, &fence_));
    vkFreeCommandBuffers(device, command_pool, 1, &cmd);
}

}  // namespace vgb
