// vk_compute.cpp - see vk_compute.hpp. Reads top to bottom: errors, messenger, instance, device,
// pipelines, one run, teardown.
#include "vk_compute.hpp"

#include <vulkan/vulkan.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unordered_map>

namespace pdfsim_test {
namespace {

constexpr uint64_t kFenceTimeoutNs = 120ull * 1000 * 1000 * 1000;  // 120 s
constexpr uint32_t kMaxPushSize = 128;
constexpr VkDeviceSize kBufferAlign = 16;
constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr const char* kNoDevice =
    "no Vulkan device found: install mesa-vulkan-drivers (lavapipe) or set VK_DRIVER_FILES";
constexpr const char* kNoLayer =
    "VK_LAYER_KHRONOS_validation not found: install vulkan-validationlayers";

std::atomic<size_t> g_process_messages{0};

// What the messengers count; their user data, so its address must not change.
struct Counters {
    std::atomic<size_t> messages{0};  // ERROR + WARNING
    std::atomic<size_t> errors{0};    // ERROR only: run() refuses to submit work after one
};

const char* result_name(VkResult r) {
    switch (r) {
#define PDFSIM_VK_CASE(x) \
    case x:               \
        return #x;
        PDFSIM_VK_CASE(VK_SUCCESS)
        PDFSIM_VK_CASE(VK_NOT_READY)
        PDFSIM_VK_CASE(VK_TIMEOUT)
        PDFSIM_VK_CASE(VK_INCOMPLETE)
        PDFSIM_VK_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        PDFSIM_VK_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        PDFSIM_VK_CASE(VK_ERROR_INITIALIZATION_FAILED)
        PDFSIM_VK_CASE(VK_ERROR_DEVICE_LOST)
        PDFSIM_VK_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        PDFSIM_VK_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        PDFSIM_VK_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        PDFSIM_VK_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        PDFSIM_VK_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        PDFSIM_VK_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        PDFSIM_VK_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        PDFSIM_VK_CASE(VK_ERROR_FRAGMENTED_POOL)
        PDFSIM_VK_CASE(VK_ERROR_UNKNOWN)
        PDFSIM_VK_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        PDFSIM_VK_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        PDFSIM_VK_CASE(VK_ERROR_FRAGMENTATION)
        PDFSIM_VK_CASE(VK_ERROR_INVALID_SHADER_NV)
        PDFSIM_VK_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef PDFSIM_VK_CASE
        default:
            return "VkResult(unknown)";
    }
}

[[noreturn]] void fail(const char* what, VkResult r) {
    std::ostringstream os;
    os << "VulkanCompute: " << what << " failed: " << result_name(r) << " (" << static_cast<int>(r)
       << ")";
    if (r == VK_ERROR_VALIDATION_FAILED_EXT)
        os << " - the validation layer refused the call; see its message on stderr";
    throw std::runtime_error(os.str());
}

#define PDFSIM_VK_CHECK(call)                                      \
    do {                                                           \
        VkResult pdfsim_vk_r_ = (call);                            \
        if (pdfsim_vk_r_ != VK_SUCCESS) fail(#call, pdfsim_vk_r_); \
    } while (0)

// ---- messenger ---------------------------------------------------------------------------------

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                          VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data,
                                          void* user) {
    const bool counted = (severity & (VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT |
                                      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT)) != 0;
    if (counted) {
        Counters* c = static_cast<Counters*>(user);
        c->messages.fetch_add(1);
        if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) c->errors.fetch_add(1);
        g_process_messages.fetch_add(1);
    }
    const char* sev = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT)     ? "ERROR"
                      : (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) ? "WARNING"
                                                                                     : "INFO";
    std::fprintf(stderr, "[vulkan %s] %s\n", sev,
                 data && data->pMessage ? data->pMessage : "(no message)");
    std::fflush(stderr);
    return VK_FALSE;  // never abort the call from here; the layer itself may refuse it
}

VkDebugUtilsMessengerCreateInfoEXT messenger_info(Counters* counter) {
    VkDebugUtilsMessengerCreateInfoEXT ci{};
    ci.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    ci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    ci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    ci.pfnUserCallback = on_message;
    ci.pUserData = counter;
    return ci;
}

bool has_extension(const std::vector<VkExtensionProperties>& list, const char* name) {
    return std::any_of(list.begin(), list.end(), [&](const VkExtensionProperties& e) {
        return std::strcmp(e.extensionName, name) == 0;
    });
}

std::vector<VkExtensionProperties> instance_extensions(const char* layer) {
    uint32_t n = 0;
    PDFSIM_VK_CHECK(vkEnumerateInstanceExtensionProperties(layer, &n, nullptr));
    std::vector<VkExtensionProperties> v(n);
    PDFSIM_VK_CHECK(vkEnumerateInstanceExtensionProperties(layer, &n, v.data()));
    v.resize(n);
    return v;
}

VkDeviceSize round_up(VkDeviceSize x, VkDeviceSize a) { return (x + a - 1) / a * a; }

}  // namespace

// ---- state -------------------------------------------------------------------------------------

struct VulkanCompute::Impl {
    struct Pipeline {
        VkShaderModule module = VK_NULL_HANDLE;
        VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
        VkPipelineLayout layout = VK_NULL_HANDLE;
        VkPipeline pipeline = VK_NULL_HANDLE;
        VkDescriptorPool pool = VK_NULL_HANDLE;
        VkDescriptorSet set = VK_NULL_HANDLE;  // reused by every run: runs never overlap
    };

    Counters counters;
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    PFN_vkDestroyDebugUtilsMessengerEXT destroy_messenger = nullptr;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties props{};
    VkPhysicalDeviceMemoryProperties memory{};
    uint32_t queue_family = 0;
    uint32_t timestamp_bits = 0;  // of queue_family; 0: no timestamps
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool command_pool = VK_NULL_HANDLE;
    VkQueryPool query_pool = VK_NULL_HANDLE;  // 2 timestamps, only when timestamp_bits > 0
    std::unordered_map<std::string, Pipeline> pipelines;
    bool hung = false;  // a run timed out: the device may still use our objects

    void create_instance();
    void pick_device();
    void create_device();
    Pipeline& pipeline_for(const std::vector<uint32_t>& spirv, const char* entry,
                           uint32_t bindings, uint32_t push_size);
    void destroy_pipeline(Pipeline& p);
    uint32_t host_memory_type(uint32_t type_bits) const;
    void destroy();
};

void VulkanCompute::Impl::create_instance() {
    uint32_t loader_version = VK_API_VERSION_1_0;
    if (vkEnumerateInstanceVersion(&loader_version) != VK_SUCCESS ||
        loader_version < VK_API_VERSION_1_2)
        throw std::runtime_error(
            "VulkanCompute: the Vulkan loader supports only Vulkan " +
            std::to_string(VK_API_VERSION_MAJOR(loader_version)) + "." +
            std::to_string(VK_API_VERSION_MINOR(loader_version)) +
            "; 1.2 is needed (install libvulkan1 >= 1.2)");

    uint32_t n = 0;
    PDFSIM_VK_CHECK(vkEnumerateInstanceLayerProperties(&n, nullptr));
    std::vector<VkLayerProperties> layers(n);
    PDFSIM_VK_CHECK(vkEnumerateInstanceLayerProperties(&n, layers.data()));
    layers.resize(n);
    if (std::none_of(layers.begin(), layers.end(), [](const VkLayerProperties& l) {
            return std::strcmp(l.layerName, kValidationLayer) == 0;
        }))
        throw std::runtime_error(kNoLayer);

    // Both extensions come with the validation layer; debug_utils usually with the loader too.
    std::vector<VkExtensionProperties> exts = instance_extensions(nullptr);
    std::vector<VkExtensionProperties> layer_exts = instance_extensions(kValidationLayer);
    exts.insert(exts.end(), layer_exts.begin(), layer_exts.end());
    const char* needed[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME,
                            VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME};
    for (const char* e : needed)
        if (!has_extension(exts, e))
            throw std::runtime_error(std::string("VulkanCompute: instance extension ") + e +
                                     " not available (it comes with vulkan-validationlayers)");

    // Chain: instance <- validation features <- messenger (so vkCreateInstance/vkDestroyInstance
    // messages, such as leaked objects, are counted too).
    VkDebugUtilsMessengerCreateInfoEXT mci = messenger_info(&counters);
    VkValidationFeatureEnableEXT enables[] = {
        VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{};
    features.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT;
    features.pNext = &mci;
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;

    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.pApplicationName = "pdfsim tests";
    app.applicationVersion = 1;
    app.pEngineName = "pdfsim_vk_test_support";
    app.engineVersion = 1;
    app.apiVersion = VK_API_VERSION_1_2;

    const char* layer_names[] = {kValidationLayer};
    VkInstanceCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    ci.pNext = &features;
    ci.pApplicationInfo = &app;
    ci.enabledLayerCount = 1;
    ci.ppEnabledLayerNames = layer_names;
    ci.enabledExtensionCount = 2;
    ci.ppEnabledExtensionNames = needed;
    VkResult r = vkCreateInstance(&ci, nullptr, &instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw std::runtime_error(std::string(kNoDevice) +
                                 " (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER)");
    if (r == VK_ERROR_LAYER_NOT_PRESENT) throw std::runtime_error(kNoLayer);
    if (r != VK_SUCCESS) fail("vkCreateInstance", r);

    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    destroy_messenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (!create || !destroy_messenger)
        throw std::runtime_error("VulkanCompute: vkCreateDebugUtilsMessengerEXT not found");
    PDFSIM_VK_CHECK(create(instance, &mci, nullptr, &messenger));
}

void VulkanCompute::Impl::pick_device() {
    uint32_t n = 0;
    VkResult r = vkEnumeratePhysicalDevices(instance, &n, nullptr);
    if (r == VK_ERROR_INITIALIZATION_FAILED || (r == VK_SUCCESS && n == 0))
        throw std::runtime_error(kNoDevice);
    if (r != VK_SUCCESS) fail("vkEnumeratePhysicalDevices", r);
    std::vector<VkPhysicalDevice> devices(n);
    r = vkEnumeratePhysicalDevices(instance, &n, devices.data());
    if (r != VK_SUCCESS && r != VK_INCOMPLETE) fail("vkEnumeratePhysicalDevices", r);
    devices.resize(n);

    std::string skipped;
    for (VkPhysicalDevice d : devices) {
        VkPhysicalDeviceProperties p{};
        vkGetPhysicalDeviceProperties(d, &p);
        if (p.apiVersion < VK_API_VERSION_1_2) {
            skipped += std::string(" '") + p.deviceName + "' (Vulkan < 1.2)";
            continue;
        }
        uint32_t qn = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(d, &qn, nullptr);
        std::vector<VkQueueFamilyProperties> families(qn);
        vkGetPhysicalDeviceQueueFamilyProperties(d, &qn, families.data());
        for (uint32_t i = 0; i < qn; ++i) {
            if (families[i].queueCount > 0 && (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) {
                physical = d;
                props = p;
                queue_family = i;
                timestamp_bits = families[i].timestampValidBits;
                vkGetPhysicalDeviceMemoryProperties(d, &memory);
                return;
            }
        }
        skipped += std::string(" '") + p.deviceName + "' (no compute queue)";
    }
    throw std::runtime_error(std::string(kNoDevice) + "; devices skipped:" + skipped);
}

void VulkanCompute::Impl::create_device() {
    // Enable every supported core feature so project shaders may use what the device offers
    // (float16, int64, 8/16-bit storage, ...), except robustBufferAccess, which would hide
    // out-of-bounds accesses from the tests.
    VkPhysicalDeviceVulkan12Features f12{};
    f12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
    VkPhysicalDeviceVulkan11Features f11{};
    f11.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES;
    f11.pNext = &f12;
    VkPhysicalDeviceFeatures2 features{};
    features.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    features.pNext = &f11;
    vkGetPhysicalDeviceFeatures2(physical, &features);
    features.features.robustBufferAccess = VK_FALSE;

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{};
    qci.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    qci.queueFamilyIndex = queue_family;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;

    VkDeviceCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    ci.pNext = &features;
    ci.queueCreateInfoCount = 1;
    ci.pQueueCreateInfos = &qci;
    PDFSIM_VK_CHECK(vkCreateDevice(physical, &ci, nullptr, &device));
    vkGetDeviceQueue(device, queue_family, 0, &queue);

    VkCommandPoolCreateInfo pci{};
    pci.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pci.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pci.queueFamilyIndex = queue_family;
    PDFSIM_VK_CHECK(vkCreateCommandPool(device, &pci, nullptr, &command_pool));

    if (timestamp_bits > 0) {
        VkQueryPoolCreateInfo qpci{};
        qpci.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
        qpci.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qpci.queryCount = 2;
        PDFSIM_VK_CHECK(vkCreateQueryPool(device, &qpci, nullptr, &query_pool));
    }
}

// ---- pipelines ---------------------------------------------------------------------------------

void VulkanCompute::Impl::destroy_pipeline(Pipeline& p) {
    if (p.pipeline) vkDestroyPipeline(device, p.pipeline, nullptr);
    if (p.layout) vkDestroyPipelineLayout(device, p.layout, nullptr);
    if (p.pool) vkDestroyDescriptorPool(device, p.pool, nullptr);  // frees p.set
    if (p.set_layout) vkDestroyDescriptorSetLayout(device, p.set_layout, nullptr);
    if (p.module) vkDestroyShaderModule(device, p.module, nullptr);
    p = Pipeline{};
}

VulkanCompute::Impl::Pipeline& VulkanCompute::Impl::pipeline_for(
    const std::vector<uint32_t>& spirv, const char* entry, uint32_t bindings, uint32_t push_size) {
    // Key: everything the pipeline depends on; the map hashes it, equality rules out collisions.
    std::string key(entry);
    key.push_back('\0');
    key.append(reinterpret_cast<const char*>(&bindings), sizeof bindings);
    key.append(reinterpret_cast<const char*>(&push_size), sizeof push_size);
    key.append(reinterpret_cast<const char*>(spirv.data()), spirv.size() * sizeof(uint32_t));
    auto found = pipelines.find(key);
    if (found != pipelines.end()) return found->second;

    Pipeline p;
    const size_t errors_before = counters.errors.load();
    try {
        VkShaderModuleCreateInfo smci{};
        smci.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
        smci.codeSize = spirv.size() * sizeof(uint32_t);
        smci.pCode = spirv.data();
        PDFSIM_VK_CHECK(vkCreateShaderModule(device, &smci, nullptr, &p.module));

        std::vector<VkDescriptorSetLayoutBinding> b(bindings);
        for (uint32_t i = 0; i < bindings; ++i) {
            b[i].binding = i;
            b[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            b[i].descriptorCount = 1;
            b[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
        }
        VkDescriptorSetLayoutCreateInfo slci{};
        slci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
        slci.bindingCount = bindings;
        slci.pBindings = b.data();
        PDFSIM_VK_CHECK(vkCreateDescriptorSetLayout(device, &slci, nullptr, &p.set_layout));

        VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_size};
        VkPipelineLayoutCreateInfo plci{};
        plci.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
        plci.setLayoutCount = bindings > 0 ? 1 : 0;
        plci.pSetLayouts = &p.set_layout;
        plci.pushConstantRangeCount = push_size > 0 ? 1 : 0;
        plci.pPushConstantRanges = &range;
        PDFSIM_VK_CHECK(vkCreatePipelineLayout(device, &plci, nullptr, &p.layout));

        VkComputePipelineCreateInfo cpci{};
        cpci.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
        cpci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        cpci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        cpci.stage.module = p.module;
        cpci.stage.pName = entry;
        cpci.layout = p.layout;
        cpci.basePipelineIndex = -1;
        PDFSIM_VK_CHECK(
            vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &cpci, nullptr, &p.pipeline));

        if (bindings > 0) {
            VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, bindings};
            VkDescriptorPoolCreateInfo dpci{};
            dpci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
            dpci.maxSets = 1;
            dpci.poolSizeCount = 1;
            dpci.pPoolSizes = &size;
            PDFSIM_VK_CHECK(vkCreateDescriptorPool(device, &dpci, nullptr, &p.pool));
            VkDescriptorSetAllocateInfo dsai{};
            dsai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
            dsai.descriptorPool = p.pool;
            dsai.descriptorSetCount = 1;
            dsai.pSetLayouts = &p.set_layout;
            PDFSIM_VK_CHECK(vkAllocateDescriptorSets(device, &dsai, &p.set));
        }
        // The layer reports some errors (a shader/layout mismatch, for one) without refusing the
        // call; running such a pipeline is undefined behaviour, so it is neither cached nor run.
        if (counters.errors.load() != errors_before)
            throw std::runtime_error(
                "VulkanCompute::run: the validation layer reported an error while creating the "
                "pipeline (see stderr); it is not run");
    } catch (...) {
        destroy_pipeline(p);
        throw;
    }
    return pipelines.emplace(std::move(key), p).first->second;
}

uint32_t VulkanCompute::Impl::host_memory_type(uint32_t type_bits) const {
    const VkMemoryPropertyFlags want =
        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    for (uint32_t i = 0; i < memory.memoryTypeCount; ++i)
        if ((type_bits & (1u << i)) && (memory.memoryTypes[i].propertyFlags & want) == want)
            return i;
    throw std::runtime_error("VulkanCompute: no host-visible coherent memory type for a buffer");
}

// ---- teardown ----------------------------------------------------------------------------------

void VulkanCompute::Impl::destroy() {
    if (hung) {
        std::fprintf(stderr,
                     "VulkanCompute: a run timed out; leaking the Vulkan device and instance "
                     "instead of destroying objects the GPU may still use\n");
        return;
    }
    if (device) {
        vkDeviceWaitIdle(device);  // returns at once (VK_ERROR_DEVICE_LOST) on a lost device
        for (auto& kv : pipelines) destroy_pipeline(kv.second);
        pipelines.clear();
        if (query_pool) vkDestroyQueryPool(device, query_pool, nullptr);
        if (command_pool) vkDestroyCommandPool(device, command_pool, nullptr);
        vkDestroyDevice(device, nullptr);
        device = VK_NULL_HANDLE;
    }
    if (messenger) destroy_messenger(instance, messenger, nullptr);
    messenger = VK_NULL_HANDLE;
    if (instance) vkDestroyInstance(instance, nullptr);
    instance = VK_NULL_HANDLE;
}

// ---- public ------------------------------------------------------------------------------------

VulkanCompute::VulkanCompute() : impl_(new Impl) {
    try {
        impl_->create_instance();
        impl_->pick_device();
        impl_->create_device();
    } catch (...) {
        impl_->destroy();
        throw;
    }
}

VulkanCompute::~VulkanCompute() { impl_->destroy(); }

std::string VulkanCompute::device_name() const { return impl_->props.deviceName; }

size_t VulkanCompute::validation_messages() const { return impl_->counters.messages.load(); }

size_t VulkanCompute::process_validation_messages() { return g_process_messages.load(); }

void VulkanCompute::run(const std::vector<uint32_t>& spirv,
                        std::vector<ComputeBuffer*> const& buffers, const void* push_constants,
                        uint32_t push_size, uint32_t gx, uint32_t gy, uint32_t gz,
                        double* gpu_ms_per_dispatch, uint32_t repeats, const char* entry) {
    Impl& m = *impl_;
    const VkPhysicalDeviceLimits& lim = m.props.limits;

    // ---- arguments
    if (m.hung)
        throw std::runtime_error("VulkanCompute: an earlier run timed out; create a new object");
    if (spirv.empty() || spirv[0] != 0x07230203u)
        throw std::invalid_argument("VulkanCompute::run: not SPIR-V (empty or bad magic number)");
    if (!entry || !*entry) throw std::invalid_argument("VulkanCompute::run: empty entry point name");
    if (repeats == 0) throw std::invalid_argument("VulkanCompute::run: repeats must be >= 1");
    if (push_size > kMaxPushSize || push_size > lim.maxPushConstantsSize)
        throw std::invalid_argument("VulkanCompute::run: push_size " + std::to_string(push_size) +
                                    " exceeds 128 bytes or the device limit (" +
                                    std::to_string(lim.maxPushConstantsSize) + ")");
    if (push_size > 0 && !push_constants)
        throw std::invalid_argument("VulkanCompute::run: push_size > 0 but push_constants is null");
    if (gx > lim.maxComputeWorkGroupCount[0] || gy > lim.maxComputeWorkGroupCount[1] ||
        gz > lim.maxComputeWorkGroupCount[2])
        throw std::invalid_argument("VulkanCompute::run: dispatch size exceeds "
                                    "maxComputeWorkGroupCount");
    if (buffers.size() > lim.maxPerStageDescriptorStorageBuffers)
        throw std::invalid_argument("VulkanCompute::run: " + std::to_string(buffers.size()) +
                                    " buffers exceed maxPerStageDescriptorStorageBuffers (" +
                                    std::to_string(lim.maxPerStageDescriptorStorageBuffers) + ")");
    for (size_t i = 0; i < buffers.size(); ++i) {
        if (!buffers[i])
            throw std::invalid_argument("VulkanCompute::run: buffers[" + std::to_string(i) +
                                        "] is null");
        if (buffers[i]->bytes.size() > lim.maxStorageBufferRange)
            throw std::invalid_argument(
                "VulkanCompute::run: buffers[" + std::to_string(i) + "] has " +
                std::to_string(buffers[i]->bytes.size()) +
                " bytes, more than maxStorageBufferRange (" +
                std::to_string(lim.maxStorageBufferRange) + ")");
    }
    if (gpu_ms_per_dispatch && (m.timestamp_bits == 0 || !m.query_pool))
        throw std::runtime_error(
            std::string("VulkanCompute::run: timing asked for, but '") + m.props.deviceName +
            "' has no timestamps on its compute queue (timestampComputeAndGraphics = " +
            (lim.timestampComputeAndGraphics ? "true" : "false") + ", timestampValidBits = 0)");

    uint8_t push[kMaxPushSize] = {};
    const uint32_t push_padded = static_cast<uint32_t>(round_up(push_size, 4));
    if (push_size > 0) std::memcpy(push, push_constants, push_size);

    const uint32_t nbind = static_cast<uint32_t>(buffers.size());
    const size_t errors_before = m.counters.errors.load();
    Impl::Pipeline& p = m.pipeline_for(spirv, entry, nbind, push_padded);

    // ---- per-run objects, destroyed on every exit path unless the GPU may still use them
    struct RunObjects {
        Impl& m;
        std::vector<VkBuffer> bufs;
        std::vector<VkDeviceMemory> mems;
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        explicit RunObjects(Impl& impl) : m(impl) {}
        RunObjects(const RunObjects&) = delete;
        RunObjects& operator=(const RunObjects&) = delete;
        ~RunObjects() {
            if (m.hung) return;
            if (fence) vkDestroyFence(m.device, fence, nullptr);
            if (cmd) vkFreeCommandBuffers(m.device, m.command_pool, 1, &cmd);
            for (VkBuffer b : bufs) vkDestroyBuffer(m.device, b, nullptr);
            for (VkDeviceMemory mem : mems) vkFreeMemory(m.device, mem, nullptr);  // unmaps
        }
    } run(m);

    std::vector<uint8_t*> mapped(nbind, nullptr);
    std::vector<VkDeviceSize> sizes(nbind);
    for (uint32_t i = 0; i < nbind; ++i) {
        const std::vector<uint8_t>& bytes = buffers[i]->bytes;
        sizes[i] = std::max<VkDeviceSize>(kBufferAlign, round_up(bytes.size(), kBufferAlign));
        VkBufferCreateInfo bci{};
        bci.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
        bci.size = sizes[i];
        bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
        bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        VkBuffer buf = VK_NULL_HANDLE;
        PDFSIM_VK_CHECK(vkCreateBuffer(m.device, &bci, nullptr, &buf));
        run.bufs.push_back(buf);

        VkMemoryRequirements req{};
        vkGetBufferMemoryRequirements(m.device, buf, &req);
        VkMemoryAllocateInfo mai{};
        mai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        mai.allocationSize = req.size;
        mai.memoryTypeIndex = m.host_memory_type(req.memoryTypeBits);
        VkDeviceMemory mem = VK_NULL_HANDLE;
        PDFSIM_VK_CHECK(vkAllocateMemory(m.device, &mai, nullptr, &mem));
        run.mems.push_back(mem);
        PDFSIM_VK_CHECK(vkBindBufferMemory(m.device, buf, mem, 0));

        void* ptr = nullptr;
        PDFSIM_VK_CHECK(vkMapMemory(m.device, mem, 0, sizes[i], 0, &ptr));
        mapped[i] = static_cast<uint8_t*>(ptr);
        std::memset(mapped[i], 0, static_cast<size_t>(sizes[i]));
        if (!bytes.empty()) std::memcpy(mapped[i], bytes.data(), bytes.size());
    }

    if (nbind > 0) {
        std::vector<VkDescriptorBufferInfo> infos(nbind);
        std::vector<VkWriteDescriptorSet> writes(nbind);
        for (uint32_t i = 0; i < nbind; ++i) {
            infos[i] = VkDescriptorBufferInfo{run.bufs[i], 0, sizes[i]};
            writes[i] = VkWriteDescriptorSet{};
            writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            writes[i].dstSet = p.set;
            writes[i].dstBinding = i;
            writes[i].descriptorCount = 1;
            writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            writes[i].pBufferInfo = &infos[i];
        }
        vkUpdateDescriptorSets(m.device, nbind, writes.data(), 0, nullptr);
    }

    // ---- record
    VkCommandBufferAllocateInfo cbai{};
    cbai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    cbai.commandPool = m.command_pool;
    cbai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cbai.commandBufferCount = 1;
    PDFSIM_VK_CHECK(vkAllocateCommandBuffers(m.device, &cbai, &run.cmd));
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    PDFSIM_VK_CHECK(vkBeginCommandBuffer(run.cmd, &begin));

    const bool timed = gpu_ms_per_dispatch != nullptr;
    if (timed) {
        vkCmdResetQueryPool(run.cmd, m.query_pool, 0, 2);
        vkCmdWriteTimestamp(run.cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, m.query_pool, 0);
    }
    vkCmdBindPipeline(run.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    if (nbind > 0)
        vkCmdBindDescriptorSets(run.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &p.set, 0,
                                nullptr);
    if (push_padded > 0)
        vkCmdPushConstants(run.cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_padded, push);

    std::vector<VkBufferMemoryBarrier> between(nbind);
    for (uint32_t i = 0; i < nbind; ++i) {
        between[i] = VkBufferMemoryBarrier{};
        between[i].sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER;
        between[i].srcAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
        between[i].dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
        between[i].srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        between[i].dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        between[i].buffer = run.bufs[i];
        between[i].offset = 0;
        between[i].size = VK_WHOLE_SIZE;
    }
    for (uint32_t r = 0; r < repeats; ++r) {
        if (r > 0 && nbind > 0)
            vkCmdPipelineBarrier(run.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 0, nullptr, nbind,
                                 between.data(), 0, nullptr);
        vkCmdDispatch(run.cmd, gx, gy, gz);
    }
    if (timed)
        vkCmdWriteTimestamp(run.cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, m.query_pool, 1);

    // A fence wait alone does not make device writes visible to the host: add the host-read barrier.
    if (nbind > 0) {
        std::vector<VkBufferMemoryBarrier> to_host = between;
        for (VkBufferMemoryBarrier& b : to_host) {
            b.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
            b.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        }
        vkCmdPipelineBarrier(run.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                             VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, nbind, to_host.data(), 0,
                             nullptr);
    }
    PDFSIM_VK_CHECK(vkEndCommandBuffer(run.cmd));
    if (m.counters.errors.load() != errors_before)
        throw std::runtime_error(
            "VulkanCompute::run: the validation layer reported an error while recording the "
            "dispatch (see stderr); it is not submitted");

    // ---- submit and wait (bounded)
    VkFenceCreateInfo fci{};
    fci.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    PDFSIM_VK_CHECK(vkCreateFence(m.device, &fci, nullptr, &run.fence));
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &run.cmd;
    PDFSIM_VK_CHECK(vkQueueSubmit(m.queue, 1, &si, run.fence));
    VkResult w = vkWaitForFences(m.device, 1, &run.fence, VK_TRUE, kFenceTimeoutNs);
    if (w == VK_TIMEOUT) {
        m.hung = true;  // keeps RunObjects and the destructor from destroying objects in use
        throw std::runtime_error(
            "VulkanCompute::run: the GPU did not finish within 120 s (shader hang?); this "
            "VulkanCompute is now unusable and leaks its Vulkan objects");
    }
    if (w != VK_SUCCESS) fail("vkWaitForFences", w);

    // ---- results
    if (timed) {
        uint64_t ts[2] = {0, 0};
        PDFSIM_VK_CHECK(vkGetQueryPoolResults(m.device, m.query_pool, 0, 2, sizeof ts, ts,
                                              sizeof(uint64_t),
                                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        const uint64_t mask =
            m.timestamp_bits >= 64 ? ~0ull : ((1ull << m.timestamp_bits) - 1);
        const uint64_t ticks = (ts[1] - ts[0]) & mask;  // the mask also handles a wrap-around
        *gpu_ms_per_dispatch = static_cast<double>(ticks) * static_cast<double>(lim.timestampPeriod) *
                               1e-6 / static_cast<double>(repeats);
    }
    for (uint32_t i = 0; i < nbind; ++i) {
        std::vector<uint8_t>& bytes = buffers[i]->bytes;
        if (!bytes.empty()) std::memcpy(bytes.data(), mapped[i], bytes.size());
    }
}

std::vector<uint32_t> load_spirv(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error("load_spirv: cannot open '" + path + "'");
    std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (f.bad()) throw std::runtime_error("load_spirv: error reading '" + path + "'");
    if (bytes.empty()) throw std::runtime_error("load_spirv: '" + path + "' is empty");
    if (bytes.size() % 4 != 0)
        throw std::runtime_error("load_spirv: '" + path + "' has " + std::to_string(bytes.size()) +
                                 " bytes, not a multiple of 4");
    std::vector<uint32_t> words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    if (words[0] != 0x07230203u)
        throw std::runtime_error("load_spirv: '" + path + "' is not SPIR-V (bad magic number)");
    return words;
}

}  // namespace pdfsim_test
