// vk_compute.hpp - a small Vulkan compute harness for the tests (not part of the SDK).
//
// What it is for: run one SPIR-V compute shader over a few storage buffers, read the buffers back,
// and (optionally) time the dispatch on the GPU. The validation layer is always on, with
// synchronization validation, and every ERROR or WARNING it reports is printed to stderr and
// counted, so a test can assert `validation_messages() == 0`.
//
// What it needs at run time: a Vulkan 1.2 device (lavapipe from mesa-vulkan-drivers is enough; force
// it with VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json) and the Khronos validation
// layer (vulkan-validationlayers). Vulkan headers stay out of this header (pImpl).
//
// Not thread-safe: use one VulkanCompute from one thread at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace pdfsim_test {

// Host copy of one storage buffer. run() uploads `bytes` before the dispatch and overwrites them with
// the buffer's contents afterwards. The device buffer is `bytes.size()` rounded up to a multiple of
// 16 bytes (at least 16); the padding is zero-filled on upload and not read back, so `bytes.size()`
// never changes.
struct ComputeBuffer {
    std::vector<uint8_t> bytes;
};

class VulkanCompute {
public:
    // Creates the instance (apiVersion 1.2, VK_LAYER_KHRONOS_validation, a VK_EXT_debug_utils
    // messenger counting ERROR and WARNING messages, synchronization validation), picks the first
    // physical device that supports Vulkan 1.2 and has a compute queue, and creates the device (with
    // every core 1.0/1.1/1.2 feature the device supports except robustBufferAccess, so project shaders
    // may use float16, int64, 8/16-bit storage ...), its queue and a command pool.
    // Throws std::runtime_error with a message saying what to install when there is no Vulkan
    // driver/device or no validation layer.
    VulkanCompute();
    // Destroys everything it created. If an earlier run() timed out, the GPU may still be using the
    // objects: then nothing is destroyed (they are leaked on purpose, with a note on stderr).
    ~VulkanCompute();

    VulkanCompute(const VulkanCompute&) = delete;
    VulkanCompute& operator=(const VulkanCompute&) = delete;
    VulkanCompute(VulkanCompute&&) = delete;
    VulkanCompute& operator=(VulkanCompute&&) = delete;

    // VkPhysicalDeviceProperties::deviceName, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    std::string device_name() const;

    // Runs one compute dispatch of `spirv` (entry point `entry`) with (gx, gy, gz) workgroups.
    // - buffers[i] is bound as a read-write storage buffer at set 0, binding i (none may be null);
    //   every buffer is uploaded before and read back after the run.
    // - push_constants/push_size: push constant data visible to the compute stage at offset 0;
    //   push_size <= 128 (it is zero-padded to a multiple of 4); push_size == 0 means none.
    // - repeats >= 1: the dispatch is recorded `repeats` times in one command buffer, with a buffer
    //   memory barrier (shader read/write -> shader read/write) on every buffer between dispatches.
    // - gpu_ms_per_dispatch: if not null, receives the GPU time of the whole sequence (timestamps
    //   before the first and after the last dispatch) divided by `repeats`, in milliseconds. The first
    //   run of a new pipeline may include driver work: warm up before timing.
    // Pipelines are cached by (SPIR-V, entry, binding count, push size).
    // Throws std::invalid_argument on bad arguments, and std::runtime_error on Vulkan errors,
    // when the validation layer reports an ERROR while the pipeline is created or the dispatch is
    // recorded (nothing is submitted then, and such a pipeline is not cached), and when the GPU
    // does not finish within 120 s (after which this object refuses further runs). Validation
    // WARNINGs are only counted.
    void run(const std::vector<uint32_t>& spirv, std::vector<ComputeBuffer*> const& buffers,
             const void* push_constants, uint32_t push_size, uint32_t gx, uint32_t gy, uint32_t gz,
             double* gpu_ms_per_dispatch = nullptr, uint32_t repeats = 1, const char* entry = "main");

    // Number of validation ERROR + WARNING messages this object's instance has reported so far.
    size_t validation_messages() const;

    // The same count summed over every VulkanCompute of this process, including messages reported
    // while destroying one (leaked objects show up here after the destructor has run).
    static size_t process_validation_messages();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Reads a SPIR-V binary. Throws std::runtime_error naming the file when it cannot be read, is empty,
// its size is not a multiple of 4, or it does not start with the SPIR-V magic number.
std::vector<uint32_t> load_spirv(const std::string& path);

// Packs a typed array into a ComputeBuffer (bytes = the array's object representation).
template <class T>
ComputeBuffer make_buffer(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable<T>::value, "make_buffer needs a trivially copyable T");
    ComputeBuffer b;
    b.bytes.resize(v.size() * sizeof(T));
    if (!v.empty()) std::memcpy(b.bytes.data(), v.data(), b.bytes.size());
    return b;
}

// Unpacks a ComputeBuffer into a typed array. Throws std::invalid_argument when the buffer's size is
// not a multiple of sizeof(T).
template <class T>
std::vector<T> read_buffer(const ComputeBuffer& b) {
    static_assert(std::is_trivially_copyable<T>::value, "read_buffer needs a trivially copyable T");
    if (b.bytes.size() % sizeof(T) != 0)
        throw std::invalid_argument("read_buffer: buffer of " + std::to_string(b.bytes.size()) +
                                    " bytes is not a whole number of " + std::to_string(sizeof(T)) +
                                    "-byte elements");
    std::vector<T> v(b.bytes.size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), b.bytes.data(), b.bytes.size());
    return v;
}

}  // namespace pdfsim_test
