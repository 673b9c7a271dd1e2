// vkisect: the Vulkan context that queries run on.
#pragma once

#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace vkisect {

struct ContextOptions {
    // Case-insensitive substring of the device name to use. Unset: the
    // VKISECT_DEVICE environment variable if set, else the first discrete GPU,
    // then integrated, virtual, other, and CPU devices (lavapipe) last.
    std::optional<std::string> device_name;
    // Enable VK_LAYER_KHRONOS_validation. Unset: on iff VKISECT_VALIDATION=1.
    // When on, the layer must be installed (ErrorCode::layer_missing otherwise),
    // and a query during which it reports a warning or error throws
    // ErrorCode::validation_message after the query completes.
    std::optional<bool> validation;
    // Print each validation message to stderr as it arrives.
    bool print_validation_messages = true;
    // Testing and interposition hook: the vkGetInstanceProcAddr through
    // which the Context loads every Vulkan function it calls (null: the
    // system loader's). The device functions come from the
    // vkGetDeviceProcAddr it returns for the instance. A wrapper that hands
    // out its own functions sees every call vkisect makes, and may change
    // their results: tests/test_faults.cpp fails the n-th allocation, submit
    // or fence wait this way. Not needed otherwise; engines that load Vulkan
    // themselves lend their objects instead (BorrowedVulkan).
    PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
    // A pipeline cache file (empty: none). Every pipeline the Context creates
    // goes through a VkPipelineCache made from this file's data when the file
    // exists and its header (VkPipelineCacheHeaderVersionOne) names this
    // device (vendorID, deviceID, pipelineCacheUUID); a missing, unreadable,
    // short or foreign file is ignored and the cache starts empty.
    // Context::save_pipeline_cache writes the cache back. A lent context
    // (BorrowedVulkan) uses the engine's pipeline_cache instead.
    std::string pipeline_cache_file;
};

struct DeviceInfo {
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    uint32_t api_version = 0;
    uint32_t driver_version = 0;
    bool usable = false;  // Vulkan 1.1 and a compute queue
    bool shader_float64 = false; // VkPhysicalDeviceFeatures::shaderFloat64 (exact 2D precision on the GPU backend)
    bool chosen = false;  // what a Context with the same options would pick
};

const char* to_string(VkPhysicalDeviceType type);

// How vkisect ranks device types when it chooses a device (lower is
// preferred): discrete 0, integrated 1, virtual 2, other 3, CPU 4. For
// engines and tools that pick their own device the same way.
int device_type_preference(VkPhysicalDeviceType type);

// Vulkan objects an engine already owns, lent to a Context. vkisect uses them
// and never destroys them; they must outlive the Context.
//
// Requirements: a Vulkan 1.1 (or later) instance and device; the queue
// family must support compute; the device needs no feature or extension
// beyond core 1.1 (storage buffers, push constants of 32 bytes, compute
// shaders) and a host-visible, host-coherent memory type. vkisect reads
// maxStorageBufferRange and maxComputeWorkGroupCount and tiles within them.
//
// The queue is shared: vkQueueSubmit needs external synchronization, so an
// engine that submits to the same queue from other threads must either pass
// `queue_mutex` (vkisect locks it around each of its submits) or not submit
// while a vkisect query runs. vkisect waits on its own fence after each
// submit; it never calls vkDeviceWaitIdle or vkQueueWaitIdle on lent objects.
struct BorrowedVulkan {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    uint32_t queue_family_index = 0;
    VkQueue queue = VK_NULL_HANDLE; // a queue of queue_family_index
    // How vkisect reaches Vulkan. Null: the system loader's
    // vkGetInstanceProcAddr, and vkGetDeviceProcAddr obtained through it.
    // Engines that load Vulkan themselves (volk, a custom loader) pass theirs.
    PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
    PFN_vkGetDeviceProcAddr get_device_proc_addr = nullptr;
    // Optional: every pipeline vkisect creates goes through it (on the first
    // query that needs each kernel). A cache is internally synchronized
    // unless created with VK_PIPELINE_CACHE_CREATE_EXTERNALLY_SYNCHRONIZED_BIT;
    // then the engine must not use it while a query runs.
    VkPipelineCache pipeline_cache = VK_NULL_HANDLE;
    // Optional: the allocation callbacks for every object vkisect creates.
    const VkAllocationCallbacks* allocator = nullptr;
    // Optional: locked around each vkQueueSubmit vkisect makes on `queue`.
    std::mutex* queue_mutex = nullptr;
    // Whether `device` was created with VkPhysicalDeviceFeatures::shaderFloat64
    // enabled: 2D queries in exact precision (the default, query_options.hpp)
    // need it, and are refused with ErrorCode::unsupported_feature without it.
    bool shader_float64_enabled = false;
};

// The Vulkan instance, device and compute queue that queries run on: either
// created by vkisect (headless: no window system, no surface extension) or
// lent by an engine (BorrowedVulkan).
//
// Thread safety: a Context and the backends and GPU scenes made from it may
// be used from several threads at once, each backend or scene by several
// threads too; queries on one Context are serialized internally (they share
// its command buffer, fence and descriptor sets), so two threads each get
// correct results and run one after the other on the device. For work that
// should overlap, use one Context per thread (tests/test_threads.cpp). The
// CPU backends and CPU scenes keep no state between queries and may be
// queried from several threads at once too. Refit is the exception: a GPU
// scene's refit waits for the queries running on its context, and a query
// issued while another thread refits sees the mesh before or after the
// refit (hits(), whose count and fill passes lock separately, possibly a mix
// of both); a CPU scene's refit must not overlap any query on that scene.
// Recorders: one per thread (vkisect/record.hpp).
//
// Faults: a Vulkan call that fails during a query throws Error naming the
// call and its VkResult, after waiting for any work the query had submitted;
// the query's buffers are freed. After VK_ERROR_OUT_OF_HOST_MEMORY or
// VK_ERROR_OUT_OF_DEVICE_MEMORY (ErrorCode::out_of_memory) the context stays
// usable: a later query that fits runs normally. After VK_ERROR_DEVICE_LOST
// (ErrorCode::device_lost) the context is lost: every later query, recorded
// query and scene build throws Error(device_lost) naming the call that
// reported the loss, without touching the device; destroying the context
// and its backends remains safe, and a new Context starts afresh. A failed
// fence wait that does not report a loss is retried once, so that no buffer
// is freed while the device may still use it; should that fail too, the
// context counts as lost. A Recorder that throws leaves the caller's command
// buffer partly recorded: reset or free it (and call Recorder::reset).
class Context {
public:
    explicit Context(const ContextOptions& options = {});
    // Uses the engine's objects; creates only its own command pool, fence,
    // descriptor pool, pipelines and buffers, and destroys only those.
    // Validation is the engine's: its layers and messenger see vkisect's
    // calls; validation_enabled() is false. Throws Error(invalid_input) when
    // a handle is null, the device is older than Vulkan 1.1, or the queue
    // family has no compute.
    explicit Context(const BorrowedVulkan& borrowed);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    // Every physical device, in enumeration order, and which would be chosen.
    static std::vector<DeviceInfo> list_devices(const ContextOptions& options = {});

    const DeviceInfo& device() const;
    // Whether vkisect created the instance and device (false for BorrowedVulkan).
    bool owns_device() const;
    bool validation_enabled() const;
    // Whether a Vulkan call on this context reported VK_ERROR_DEVICE_LOST (or
    // a fence wait failed twice); every query then throws Error(device_lost).
    bool device_lost() const;
    // Whether the device has shaderFloat64 enabled, which 2D queries in exact
    // precision need on the GPU backend (query_options.hpp).
    bool has_float64() const;
    // Every validation message (warnings and errors) reported so far.
    std::vector<std::string> validation_messages() const;

    // The pipeline cache's data as vkGetPipelineCacheData returns it: the
    // context's own cache (ContextOptions::pipeline_cache_file) or the
    // engine's; empty without a cache. Drivers that keep nothing in a
    // pipeline cache return the 32-byte header alone (lavapipe of Mesa 22.3,
    // which relies on Mesa's own disk shader cache; BENCHMARKS.md).
    std::vector<uint8_t> pipeline_cache_data() const;
    // Writes pipeline_cache_data() to `path` through a temporary file in the
    // same directory renamed over it, so that a reader never sees half a
    // file. Returns the bytes written (0 without a cache: nothing is
    // written). Throws Error(invalid_input) naming the path and the reason
    // when it cannot be written.
    size_t save_pipeline_cache(const std::string& path) const;

    struct Impl;
    Impl& impl() { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace vkisect
