// The inside of vkisect::Context, shared by the backends.
#pragma once

#include "vulkan_functions.hpp"

#include <vkisect/context.hpp>
#include <vkisect/query_options.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <vector>

namespace vkisect {

// A compute pipeline with its layout: one descriptor set of storage buffers
// (bindings 0..binding_count-1) and a push-constant block.
struct ComputePipeline {
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
};

struct Context::Impl {
    detail::VulkanFunctions vk;
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    VkQueue queue = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memory_properties{};
    uint32_t subgroup_size = 1; // VkPhysicalDeviceSubgroupProperties (Vulkan 1.1): lanes that run in lockstep
    // shaderFloat64 enabled on the device (exact 2D precision needs it): vkisect enables it where the
    // device has it; a lent device says so in BorrowedVulkan::shader_float64_enabled.
    bool float64 = false;
    DeviceInfo info;
    bool owns_device = true; // false: instance, device and queue are lent (BorrowedVulkan)
    VkPipelineCache pipeline_cache = VK_NULL_HANDLE;
    bool owns_pipeline_cache = false; // made from ContextOptions::pipeline_cache_file
    const VkAllocationCallbacks* allocator = nullptr; // for every object vkisect creates
    std::mutex* queue_mutex = nullptr;                // locked around vkQueueSubmit when lent
    bool validation = false;
    bool print_validation_messages = true;

    VkCommandPool command_pool = VK_NULL_HANDLE;
    VkCommandBuffer command_buffer = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    uint32_t timestamp_valid_bits = 0;          // of queue_family; 0: no timestamps
    VkQueryPool timestamp_pool = VK_NULL_HANDLE; // 2 timestamps, created on the first timed submit
    std::vector<ComputePipeline> pipelines; // indexed by the backend's pipeline ids

    // Held for the whole of a query: queue, command buffer and descriptor
    // sets are single-threaded objects.
    std::mutex query_mutex;

    mutable std::mutex message_mutex;
    std::vector<std::string> messages;

    // Set once a call on the device reported VK_ERROR_DEVICE_LOST (or a
    // fence wait could not be completed); lost_where names that call.
    std::atomic<bool> lost{false};
    mutable std::mutex lost_mutex;
    std::string lost_where;

    ~Impl();

    // VK_CHECK for calls on this context's device: marks the context lost
    // on VK_ERROR_DEVICE_LOST, then throws as detail::check does.
    void check(VkResult result, const char* call, const char* file, int line);
    void mark_lost(std::string where);
    // Throws Error(device_lost) if the context is lost: called before any
    // buffer, pipeline or submit of a query.
    void throw_if_lost() const;

    // The pipeline for `spirv`, created on first use and kept for the
    // context's lifetime: storage buffer bindings, but uniform texel buffers
    // where `texel_bindings` has bit i set (PairKernel::texel_bindings).
    // Call with query_mutex held.
    ComputePipeline& pipeline(uint32_t id, std::span<const uint32_t> spirv, uint32_t binding_count,
                              uint32_t push_constant_bytes, uint32_t texel_bindings = 0);

    // Records with `record` into the context's command buffer, submits, and
    // waits for completion (all device writes are then visible to the host:
    // a compute-to-host barrier is appended). Throws Error if a call fails,
    // and returns only once the device no longer runs the submit (a failed
    // fence wait is retried once; failing again, the context is lost). With `stats`, counts the submit
    // and, where the queue has timestamps, adds the device time from the
    // command buffer's first command to its last to stats->device_seconds
    // (device_timed set). The caller counts its dispatches.
    void submit_and_wait(const std::function<void(VkCommandBuffer)>& record, QueryStats* stats = nullptr);

    size_t message_count() const;
    // Throws Error(validation_message) if messages arrived after index `since`.
    void throw_if_new_messages(size_t since) const;
};

} // namespace vkisect

// VK_CHECK for a call on the device of `impl` (a Context::Impl).
#define VK_CHECK_ON(impl, call) (impl).check((call), #call, __FILE__, __LINE__)
