#include "context_impl.hpp"

#include <vkisect/error.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

namespace vkisect {
namespace {

constexpr const char* validation_layer = "VK_LAYER_KHRONOS_validation";

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

std::optional<std::string> requested_device(const ContextOptions& options)
{
    if (options.device_name) {
        return options.device_name;
    }
    if (const char* env = std::getenv("VKISECT_DEVICE"); env != nullptr && *env != '\0') {
        return std::string(env);
    }
    return std::nullopt;
}

bool requested_validation(const ContextOptions& options)
{
    if (options.validation) {
        return *options.validation;
    }
    const char* env = std::getenv("VKISECT_VALIDATION");
    return env != nullptr && std::strcmp(env, "1") == 0;
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data, void* user)
{
    auto* impl = static_cast<Context::Impl*>(user);
    std::string text = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "validation error: " : "validation warning: ";
    text += data->pMessage != nullptr ? data->pMessage : "(no message)";
    if (impl->print_validation_messages) {
        std::fprintf(stderr, "vkisect: %s\n", text.c_str());
    }
    std::lock_guard lock(impl->message_mutex);
    impl->messages.push_back(std::move(text));
    return VK_FALSE;
}

struct Candidate {
    VkPhysicalDevice handle;
    DeviceInfo info;
    uint32_t queue_family;
};

std::vector<Candidate> enumerate(detail::VulkanFunctions& vk, VkInstance instance, const ContextOptions& options)
{
    uint32_t count = 0;
    VK_CHECK(vk.vkEnumeratePhysicalDevices(instance, &count, nullptr));
    std::vector<VkPhysicalDevice> handles(count);
    VK_CHECK(vk.vkEnumeratePhysicalDevices(instance, &count, handles.data()));
    handles.resize(count);

    std::vector<Candidate> candidates;
    for (VkPhysicalDevice handle : handles) {
        VkPhysicalDeviceProperties props{};
        vk.vkGetPhysicalDeviceProperties(handle, &props);
        uint32_t family_count = 0;
        vk.vkGetPhysicalDeviceQueueFamilyProperties(handle, &family_count, nullptr);
        std::vector<VkQueueFamilyProperties> families(family_count);
        vk.vkGetPhysicalDeviceQueueFamilyProperties(handle, &family_count, families.data());
        uint32_t compute_family = UINT32_MAX;
        for (uint32_t i = 0; i < family_count; ++i) {
            if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) != 0 && families[i].queueCount > 0) {
                compute_family = i;
                break;
            }
        }
        Candidate c{handle, {}, compute_family};
        c.info.name = props.deviceName;
        c.info.type = props.deviceType;
        c.info.api_version = props.apiVersion;
        c.info.driver_version = props.driverVersion;
        c.info.usable = compute_family != UINT32_MAX && props.apiVersion >= VK_API_VERSION_1_1;
        VkPhysicalDeviceFeatures features{};
        vk.vkGetPhysicalDeviceFeatures(handle, &features);
        c.info.shader_float64 = features.shaderFloat64 == VK_TRUE;
        candidates.push_back(std::move(c));
    }

    std::optional<std::string> wanted = requested_device(options);
    Candidate* best = nullptr;
    for (Candidate& c : candidates) {
        if (!c.info.usable) {
            continue;
        }
        if (wanted && lower(c.info.name).find(lower(*wanted)) == std::string::npos) {
            continue;
        }
        if (best == nullptr || device_type_preference(c.info.type) < device_type_preference(best->info.type)) {
            best = &c;
        }
    }
    if (best != nullptr) {
        best->info.chosen = true;
    }
    return candidates;
}

VkInstance create_instance(detail::VulkanFunctions& vk, bool validation, Context::Impl* messages_to,
                           VkDebugUtilsMessengerCreateInfoEXT* messenger_info)
{
    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    if (validation) {
        uint32_t count = 0;
        VK_CHECK(vk.vkEnumerateInstanceLayerProperties(&count, nullptr));
        std::vector<VkLayerProperties> available(count);
        VK_CHECK(vk.vkEnumerateInstanceLayerProperties(&count, available.data()));
        bool found = std::any_of(available.begin(), available.begin() + count,
                                 [](const VkLayerProperties& l) { return std::strcmp(l.layerName, validation_layer) == 0; });
        if (!found) {
            throw Error(ErrorCode::layer_missing,
                        std::string("validation was requested but ") + validation_layer +
                            " is not installed (Debian package: vulkan-validationlayers)");
        }
        layers.push_back(validation_layer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        *messenger_info = VkDebugUtilsMessengerCreateInfoEXT{};
        messenger_info->sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
        messenger_info->messageSeverity =
            VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        messenger_info->messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                      VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                      VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        messenger_info->pfnUserCallback = on_validation_message;
        messenger_info->pUserData = messages_to;
    }
    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.pApplicationName = "vkisect";
    app.pEngineName = "vkisect";
    app.apiVersion = VK_API_VERSION_1_1;
    VkInstanceCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    info.pNext = validation ? messenger_info : nullptr;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = static_cast<uint32_t>(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VkInstance instance = VK_NULL_HANDLE;
    VK_CHECK(vk.vkCreateInstance(&info, nullptr, &instance));
    return instance;
}

std::string device_list(const std::vector<Candidate>& candidates)
{
    std::string text;
    for (const Candidate& c : candidates) {
        text += (text.empty() ? "" : ", ") + ("'" + c.info.name + "'");
    }
    return text.empty() ? "none" : text;
}

// The objects vkisect creates on any device, lent or its own: command pool
// and buffer, fence. Each handle is stored once its call succeeded (the
// destructor destroys what is stored; a failed call's outputs are undefined).
// The data of a pipeline cache file whose header names this device, or
// nothing (VkPipelineCacheHeaderVersionOne: headerSize, headerVersion,
// vendorID, deviceID, pipelineCacheUUID).
std::vector<uint8_t> read_pipeline_cache_file(const std::string& path, const VkPhysicalDeviceProperties& device)
{
    std::vector<uint8_t> data;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return data;
    }
    data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    VkPipelineCacheHeaderVersionOne header{};
    if (in.bad() || data.size() < sizeof header) {
        return {};
    }
    std::memcpy(&header, data.data(), sizeof header);
    const bool ours = header.headerSize >= sizeof header && header.headerSize <= data.size() &&
                      header.headerVersion == VK_PIPELINE_CACHE_HEADER_VERSION_ONE &&
                      header.vendorID == device.vendorID && header.deviceID == device.deviceID &&
                      std::memcmp(header.pipelineCacheUUID, device.pipelineCacheUUID, VK_UUID_SIZE) == 0;
    return ours ? data : std::vector<uint8_t>{};
}

// The owned context's pipeline cache, from ContextOptions::pipeline_cache_file.
void create_pipeline_cache(Context::Impl& m, const std::string& path)
{
    if (path.empty()) {
        return;
    }
    const std::vector<uint8_t> data = read_pipeline_cache_file(path, m.properties);
    VkPipelineCacheCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO;
    info.initialDataSize = data.size();
    info.pInitialData = data.empty() ? nullptr : data.data();
    VkPipelineCache cache = VK_NULL_HANDLE;
    VkResult result = m.vk.vkCreatePipelineCache(m.device, &info, m.allocator, &cache);
    if (result != VK_SUCCESS && !data.empty()) {
        // A body the driver refuses behind a header that names this device
        // (a file cut short, say): start empty instead.
        cache = VK_NULL_HANDLE;
        info.initialDataSize = 0;
        info.pInitialData = nullptr;
        result = m.vk.vkCreatePipelineCache(m.device, &info, m.allocator, &cache);
    }
    detail::check(result, "vkCreatePipelineCache(device, &info, allocator, &cache)", __FILE__, __LINE__);
    m.pipeline_cache = cache;
    m.owns_pipeline_cache = true;
}

void create_own_objects(Context::Impl& m)
{
    VkCommandPoolCreateInfo pool_info{};
    pool_info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool_info.queueFamilyIndex = m.queue_family;
    VkCommandPool pool = VK_NULL_HANDLE;
    VK_CHECK(m.vk.vkCreateCommandPool(m.device, &pool_info, m.allocator, &pool));
    m.command_pool = pool;
    VkCommandBufferAllocateInfo cb_info{};
    cb_info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    cb_info.commandPool = m.command_pool;
    cb_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cb_info.commandBufferCount = 1;
    VkCommandBuffer cb = VK_NULL_HANDLE;
    VK_CHECK(m.vk.vkAllocateCommandBuffers(m.device, &cb_info, &cb));
    m.command_buffer = cb;
    VkFenceCreateInfo fence_info{};
    fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    VkFence fence = VK_NULL_HANDLE;
    VK_CHECK(m.vk.vkCreateFence(m.device, &fence_info, m.allocator, &fence));
    m.fence = fence;
}

// Fills the device description from the chosen physical device and queue
// family (an index past the families leaves timestamp_valid_bits 0; a lent
// one is checked afterwards).
void read_device_properties(Context::Impl& m)
{
    m.vk.vkGetPhysicalDeviceProperties(m.physical_device, &m.properties);
    m.vk.vkGetPhysicalDeviceMemoryProperties(m.physical_device, &m.memory_properties);
    if (m.properties.apiVersion >= VK_API_VERSION_1_1 && m.vk.vkGetPhysicalDeviceProperties2 != nullptr) {
        VkPhysicalDeviceSubgroupProperties subgroup{};
        subgroup.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES;
        VkPhysicalDeviceProperties2 properties2{};
        properties2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
        properties2.pNext = &subgroup;
        m.vk.vkGetPhysicalDeviceProperties2(m.physical_device, &properties2);
        m.subgroup_size = std::max(1u, subgroup.subgroupSize);
    }
    uint32_t family_count = 0;
    m.vk.vkGetPhysicalDeviceQueueFamilyProperties(m.physical_device, &family_count, nullptr);
    std::vector<VkQueueFamilyProperties> families(family_count);
    m.vk.vkGetPhysicalDeviceQueueFamilyProperties(m.physical_device, &family_count, families.data());
    m.timestamp_valid_bits = m.queue_family < family_count ? families[m.queue_family].timestampValidBits : 0;
}

// Device ticks from `begin` to `end` of a timestamp with `valid_bits`
// significant bits (the counter may wrap between them).
uint64_t timestamp_ticks(uint64_t begin, uint64_t end, uint32_t valid_bits)
{
    const uint64_t mask = valid_bits >= 64 ? ~uint64_t(0) : (uint64_t(1) << valid_bits) - 1;
    return ((end & mask) - (begin & mask)) & mask;
}

} // namespace

int device_type_preference(VkPhysicalDeviceType type)
{
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 4;
    default: return 3;
    }
}

const char* to_string(VkPhysicalDeviceType type)
{
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
    }
}

std::vector<DeviceInfo> Context::list_devices(const ContextOptions& options)
{
    detail::VulkanFunctions vk;
    vk.load_global(options.get_instance_proc_addr);
    VkDebugUtilsMessengerCreateInfoEXT unused{};
    VkInstance instance = create_instance(vk, false, nullptr, &unused);
    vk.vkDestroyInstance =
        reinterpret_cast<PFN_vkDestroyInstance>(vk.vkGetInstanceProcAddr(instance, "vkDestroyInstance"));
    std::vector<DeviceInfo> result;
    try {
        vk.load_instance(instance);
        for (Candidate& c : enumerate(vk, instance, options)) {
            result.push_back(std::move(c.info));
        }
    } catch (...) {
        vk.vkDestroyInstance(instance, nullptr);
        throw;
    }
    vk.vkDestroyInstance(instance, nullptr);
    return result;
}

Context::Context(const ContextOptions& options) : impl_(std::make_unique<Impl>())
{
    Impl& m = *impl_;
    m.validation = requested_validation(options);
    m.print_validation_messages = options.print_validation_messages;
    m.vk.load_global(options.get_instance_proc_addr);
    VkDebugUtilsMessengerCreateInfoEXT messenger_info{};
    m.instance = create_instance(m.vk, m.validation, &m, &messenger_info);
    // Loaded first, so that the instance is destroyed should load_instance throw.
    m.vk.vkDestroyInstance =
        reinterpret_cast<PFN_vkDestroyInstance>(m.vk.vkGetInstanceProcAddr(m.instance, "vkDestroyInstance"));
    m.vk.load_instance(m.instance);
    if (m.validation) {
        if (m.vk.vkCreateDebugUtilsMessengerEXT == nullptr) {
            throw Error(ErrorCode::layer_missing, "validation layer loaded without VK_EXT_debug_utils");
        }
        // Each handle is stored once its call succeeded: a failed call's
        // outputs are undefined, and the destructor destroys what is stored.
        VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
        VK_CHECK(m.vk.vkCreateDebugUtilsMessengerEXT(m.instance, &messenger_info, nullptr, &messenger));
        m.messenger = messenger;
    }

    std::vector<Candidate> candidates = enumerate(m.vk, m.instance, options);
    auto chosen = std::find_if(candidates.begin(), candidates.end(), [](const Candidate& c) { return c.info.chosen; });
    if (chosen == candidates.end()) {
        if (std::optional<std::string> wanted = requested_device(options)) {
            throw Error(ErrorCode::device_not_found,
                        "no usable Vulkan device matches '" + *wanted + "' (devices: " + device_list(candidates) + ")");
        }
        throw Error(ErrorCode::no_suitable_device,
                    "no Vulkan 1.1 device with a compute queue (devices: " + device_list(candidates) +
                        "; on a machine without a GPU install Mesa lavapipe, Debian package mesa-vulkan-drivers)");
    }
    m.physical_device = chosen->handle;
    m.info = chosen->info;
    m.queue_family = chosen->queue_family;
    read_device_properties(m);

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{};
    queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    queue_info.queueFamilyIndex = m.queue_family;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    // shaderFloat64 where the device has it: the exact stage of 2D queries.
    VkPhysicalDeviceFeatures supported{};
    m.vk.vkGetPhysicalDeviceFeatures(m.physical_device, &supported);
    VkPhysicalDeviceFeatures enabled{};
    enabled.shaderFloat64 = supported.shaderFloat64;
    VkDeviceCreateInfo device_info{};
    device_info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.pEnabledFeatures = &enabled;
    VkDevice device = VK_NULL_HANDLE;
    VK_CHECK(m.vk.vkCreateDevice(m.physical_device, &device_info, nullptr, &device));
    m.device = device;
    m.float64 = enabled.shaderFloat64 == VK_TRUE;
    m.info.shader_float64 = m.float64;
    m.vk.load_device(m.device);
    m.vk.vkGetDeviceQueue(m.device, m.queue_family, 0, &m.queue);

    create_pipeline_cache(m, options.pipeline_cache_file);
    create_own_objects(m);
}

Context::Context(const BorrowedVulkan& b) : impl_(std::make_unique<Impl>())
{
    Impl& m = *impl_;
    if (b.instance == VK_NULL_HANDLE || b.physical_device == VK_NULL_HANDLE || b.device == VK_NULL_HANDLE ||
        b.queue == VK_NULL_HANDLE) {
        throw Error(ErrorCode::invalid_input, std::string("BorrowedVulkan: ") +
                                                  (b.instance == VK_NULL_HANDLE          ? "instance"
                                                   : b.physical_device == VK_NULL_HANDLE ? "physical_device"
                                                   : b.device == VK_NULL_HANDLE          ? "device"
                                                                                         : "queue") +
                                                  " is VK_NULL_HANDLE");
    }
    m.owns_device = false;
    m.validation = false;
    m.instance = b.instance;
    m.physical_device = b.physical_device;
    m.device = b.device;
    m.queue_family = b.queue_family_index;
    m.queue = b.queue;
    m.pipeline_cache = b.pipeline_cache;
    m.allocator = b.allocator;
    m.queue_mutex = b.queue_mutex;
    m.vk.load_global(b.get_instance_proc_addr);
    m.vk.load_instance(m.instance, b.get_device_proc_addr);
    read_device_properties(m);
    if (m.properties.apiVersion < VK_API_VERSION_1_1) {
        throw Error(ErrorCode::invalid_input, std::string("BorrowedVulkan: '") + m.properties.deviceName +
                                                  "' supports Vulkan " +
                                                  std::to_string(VK_API_VERSION_MAJOR(m.properties.apiVersion)) + "." +
                                                  std::to_string(VK_API_VERSION_MINOR(m.properties.apiVersion)) +
                                                  "; vkisect needs 1.1");
    }
    uint32_t family_count = 0;
    m.vk.vkGetPhysicalDeviceQueueFamilyProperties(m.physical_device, &family_count, nullptr);
    std::vector<VkQueueFamilyProperties> families(family_count);
    m.vk.vkGetPhysicalDeviceQueueFamilyProperties(m.physical_device, &family_count, families.data());
    if (m.queue_family >= family_count || (families[m.queue_family].queueFlags & VK_QUEUE_COMPUTE_BIT) == 0) {
        throw Error(ErrorCode::invalid_input, "BorrowedVulkan: queue family " + std::to_string(m.queue_family) +
                                                  (m.queue_family >= family_count
                                                       ? " does not exist (the device has " +
                                                             std::to_string(family_count) + ")"
                                                       : " has no compute"));
    }
    m.info.name = m.properties.deviceName;
    m.info.type = m.properties.deviceType;
    m.info.api_version = m.properties.apiVersion;
    m.info.driver_version = m.properties.driverVersion;
    m.info.usable = true;
    m.info.chosen = true;
    // The engine's word, where the device has the feature at all.
    VkPhysicalDeviceFeatures features{};
    m.vk.vkGetPhysicalDeviceFeatures(m.physical_device, &features);
    m.info.shader_float64 = features.shaderFloat64 == VK_TRUE;
    m.float64 = b.shader_float64_enabled && m.info.shader_float64;
    m.vk.load_device(m.device);
    create_own_objects(m);
}

Context::~Context() = default;

Context::Impl::~Impl()
{
    // Every submit is waited for before its query returns, so nothing of
    // vkisect's is pending here; a lent device is not waited on (its other
    // queues are the engine's).
    if (device != VK_NULL_HANDLE && vk.vkDestroyPipeline != nullptr) { // device functions loaded
        if (owns_device) {
            vk.vkDeviceWaitIdle(device);
        }
        for (ComputePipeline& p : pipelines) {
            if (p.pipeline != VK_NULL_HANDLE) {
                vk.vkDestroyPipeline(device, p.pipeline, allocator);
            }
            if (p.layout != VK_NULL_HANDLE) {
                vk.vkDestroyPipelineLayout(device, p.layout, allocator);
            }
            if (p.set_layout != VK_NULL_HANDLE) {
                vk.vkDestroyDescriptorSetLayout(device, p.set_layout, allocator);
            }
        }
        if (timestamp_pool != VK_NULL_HANDLE) {
            vk.vkDestroyQueryPool(device, timestamp_pool, allocator);
        }
        if (owns_pipeline_cache && pipeline_cache != VK_NULL_HANDLE) {
            vk.vkDestroyPipelineCache(device, pipeline_cache, allocator);
        }
        if (fence != VK_NULL_HANDLE) {
            vk.vkDestroyFence(device, fence, allocator);
        }
        if (command_pool != VK_NULL_HANDLE) {
            vk.vkDestroyCommandPool(device, command_pool, allocator);
        }
    }
    if (!owns_device) {
        return;
    }
    if (device != VK_NULL_HANDLE && vk.vkDestroyDevice != nullptr) {
        vk.vkDestroyDevice(device, nullptr);
    }
    if (messenger != VK_NULL_HANDLE) {
        vk.vkDestroyDebugUtilsMessengerEXT(instance, messenger, nullptr);
    }
    if (instance != VK_NULL_HANDLE) {
        vk.vkDestroyInstance(instance, nullptr);
    }
}

const DeviceInfo& Context::device() const { return impl_->info; }
bool Context::owns_device() const { return impl_->owns_device; }
bool Context::validation_enabled() const { return impl_->validation; }
bool Context::device_lost() const { return impl_->lost.load(); }

bool Context::has_float64() const { return impl_->float64; }

void Context::Impl::check(VkResult result, const char* call, const char* file, int line)
{
    if (result >= 0) {
        return;
    }
    try {
        detail::check(result, call, file, line);
    } catch (const Error& e) {
        if (result == VK_ERROR_DEVICE_LOST) {
            mark_lost(e.where());
        }
        throw;
    }
}

void Context::Impl::mark_lost(std::string where)
{
    std::lock_guard lock(lost_mutex);
    if (!lost.load()) {
        lost_where = std::move(where);
        lost.store(true);
    }
}

void Context::Impl::throw_if_lost() const
{
    if (!lost.load()) {
        return;
    }
    std::lock_guard lock(lost_mutex);
    throw Error(ErrorCode::device_lost,
                "the context's Vulkan device was lost in an earlier call; the context refuses further queries "
                "(destroy it and create a new one)",
                VK_ERROR_DEVICE_LOST, lost_where);
}

std::vector<std::string> Context::validation_messages() const
{
    std::lock_guard lock(impl_->message_mutex);
    return impl_->messages;
}

std::vector<uint8_t> Context::pipeline_cache_data() const
{
    const Impl& m = *impl_;
    if (m.pipeline_cache == VK_NULL_HANDLE) {
        return {};
    }
    // No lock: a pipeline cache is internally synchronized (the context's
    // own always is; a lent one unless the engine made it externally
    // synchronized, BorrowedVulkan::pipeline_cache).
    std::vector<uint8_t> data;
    for (int attempt = 0; attempt < 4; ++attempt) { // the cache may grow between the two calls
        size_t size = 0;
        VK_CHECK(m.vk.vkGetPipelineCacheData(m.device, m.pipeline_cache, &size, nullptr));
        data.resize(size);
        const VkResult r = m.vk.vkGetPipelineCacheData(m.device, m.pipeline_cache, &size, data.data());
        if (r == VK_SUCCESS) {
            data.resize(size);
            return data;
        }
        if (r != VK_INCOMPLETE) {
            VK_CHECK(r);
        }
    }
    throw Error(ErrorCode::vulkan_call_failed, "vkGetPipelineCacheData kept returning VK_INCOMPLETE", VK_INCOMPLETE);
}

size_t Context::save_pipeline_cache(const std::string& path) const
{
    const std::vector<uint8_t> data = pipeline_cache_data();
    if (data.empty()) {
        return 0;
    }
    static std::atomic<unsigned> saves{0};
    const std::string temporary = path + ".tmp" + std::to_string(::getpid()) + "." + std::to_string(saves++);
    auto fail = [&](const char* what) {
        const std::string reason = std::strerror(errno);
        std::remove(temporary.c_str());
        throw Error(ErrorCode::invalid_input, "pipeline cache '" + path + "': " + what + ": " + reason);
    };
    std::FILE* f = std::fopen(temporary.c_str(), "wb");
    if (f == nullptr) {
        fail("cannot create its temporary file");
    }
    // Flushed to the disk before the rename, so that a crash leaves the old
    // file or the new one, never a cut one under the final name.
    const bool written = std::fwrite(data.data(), 1, data.size(), f) == data.size() && std::fflush(f) == 0 &&
                         ::fsync(::fileno(f)) == 0;
    if (std::fclose(f) != 0 || !written) {
        fail("cannot write it");
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        fail("cannot rename the temporary file over it");
    }
    return data.size();
}

size_t Context::Impl::message_count() const
{
    std::lock_guard lock(message_mutex);
    return messages.size();
}

void Context::Impl::throw_if_new_messages(size_t since) const
{
    std::lock_guard lock(message_mutex);
    if (messages.size() > since) {
        throw Error(ErrorCode::validation_message,
                    std::to_string(messages.size() - since) + " validation message(s) during the query; first: " +
                        messages[since]);
    }
}

ComputePipeline& Context::Impl::pipeline(uint32_t id, std::span<const uint32_t> spirv, uint32_t binding_count,
                                         uint32_t push_constant_bytes, uint32_t texel_bindings)
{
    throw_if_lost();
    if (pipelines.size() <= id) {
        pipelines.resize(id + 1);
    }
    ComputePipeline& p = pipelines[id];
    if (p.pipeline != VK_NULL_HANDLE) {
        return p;
    }
    // Made in `made` and kept only whole: should a call fail, what was made
    // is destroyed, and the next query tries again from the start.
    ComputePipeline made;
    VkShaderModule module = VK_NULL_HANDLE;
    try {
        std::vector<VkDescriptorSetLayoutBinding> bindings(binding_count);
        for (uint32_t i = 0; i < binding_count; ++i) {
            const VkDescriptorType type = (texel_bindings & (1u << i)) != 0 ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
                                                                            : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            bindings[i] = VkDescriptorSetLayoutBinding{i, type, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
        }
        VkDescriptorSetLayoutCreateInfo set_info{};
        set_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
        set_info.bindingCount = binding_count;
        set_info.pBindings = bindings.data();
        VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
        VK_CHECK_ON(*this, vk.vkCreateDescriptorSetLayout(device, &set_info, allocator, &set_layout));
        made.set_layout = set_layout;

        VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
        VkPipelineLayoutCreateInfo layout_info{};
        layout_info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
        layout_info.setLayoutCount = 1;
        layout_info.pSetLayouts = &made.set_layout;
        layout_info.pushConstantRangeCount = 1;
        layout_info.pPushConstantRanges = &push;
        VkPipelineLayout layout = VK_NULL_HANDLE;
        VK_CHECK_ON(*this, vk.vkCreatePipelineLayout(device, &layout_info, allocator, &layout));
        made.layout = layout;

        VkShaderModuleCreateInfo module_info{};
        module_info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
        module_info.codeSize = spirv.size_bytes();
        module_info.pCode = spirv.data();
        VkShaderModule created_module = VK_NULL_HANDLE;
        VK_CHECK_ON(*this, vk.vkCreateShaderModule(device, &module_info, allocator, &created_module));
        module = created_module;
        VkComputePipelineCreateInfo pipeline_info{};
        pipeline_info.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
        pipeline_info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        pipeline_info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        pipeline_info.stage.module = module;
        pipeline_info.stage.pName = "main";
        pipeline_info.layout = made.layout;
        VkPipeline pipeline = VK_NULL_HANDLE;
        const int create_line = __LINE__ + 1;
        VkResult result = vk.vkCreateComputePipelines(device, pipeline_cache, 1, &pipeline_info, allocator, &pipeline);
        vk.vkDestroyShaderModule(device, module, allocator);
        module = VK_NULL_HANDLE;
        check(result, "vk.vkCreateComputePipelines(device, pipeline_cache, 1, &pipeline_info, allocator, &pipeline)",
              __FILE__, create_line);
        made.pipeline = pipeline;
    } catch (...) {
        if (module != VK_NULL_HANDLE) {
            vk.vkDestroyShaderModule(device, module, allocator);
        }
        if (made.layout != VK_NULL_HANDLE) {
            vk.vkDestroyPipelineLayout(device, made.layout, allocator);
        }
        if (made.set_layout != VK_NULL_HANDLE) {
            vk.vkDestroyDescriptorSetLayout(device, made.set_layout, allocator);
        }
        throw;
    }
    p = made;
    return p;
}

void Context::Impl::submit_and_wait(const std::function<void(VkCommandBuffer)>& record, QueryStats* stats)
{
    throw_if_lost();
    const bool timed = stats != nullptr && timestamp_valid_bits != 0;
    if (timed && timestamp_pool == VK_NULL_HANDLE) {
        VkQueryPoolCreateInfo pool_info{};
        pool_info.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
        pool_info.queryType = VK_QUERY_TYPE_TIMESTAMP;
        pool_info.queryCount = 2;
        VkQueryPool pool = VK_NULL_HANDLE;
        VK_CHECK_ON(*this, vk.vkCreateQueryPool(device, &pool_info, allocator, &pool));
        timestamp_pool = pool;
    }
    // The command buffer is never pending here (every submit below is
    // waited for), so it may be reset whatever state a failure left it in.
    VK_CHECK_ON(*this, vk.vkResetCommandBuffer(command_buffer, 0));
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK_ON(*this, vk.vkBeginCommandBuffer(command_buffer, &begin));
    if (timed) {
        vk.vkCmdResetQueryPool(command_buffer, timestamp_pool, 0, 2);
        vk.vkCmdWriteTimestamp(command_buffer, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, timestamp_pool, 0);
    }
    record(command_buffer);
    // Shader writes become visible to host reads of the mapped memory.
    VkMemoryBarrier to_host{};
    to_host.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    to_host.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vk.vkCmdPipelineBarrier(command_buffer, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                            &to_host, 0, nullptr, 0, nullptr);
    if (timed) {
        vk.vkCmdWriteTimestamp(command_buffer, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, timestamp_pool, 1);
    }
    VK_CHECK_ON(*this, vk.vkEndCommandBuffer(command_buffer));
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &command_buffer;
    VK_CHECK_ON(*this, vk.vkResetFences(device, 1, &fence));
    {
        // A failed submit leaves the fence and the command buffer as they
        // were (Vulkan guarantees it): nothing runs, nothing to wait for.
        std::unique_lock<std::mutex> lock;
        if (queue_mutex != nullptr) {
            lock = std::unique_lock(*queue_mutex);
        }
        VK_CHECK_ON(*this, vk.vkQueueSubmit(queue, 1, &submit, fence));
    }
    const int wait_line = __LINE__ + 1;
    VkResult waited = vk.vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX);
    if (waited < 0 && waited != VK_ERROR_DEVICE_LOST) {
        // The submit may still run, and the caller frees its buffers as the
        // error unwinds: wait once more before reporting the failure. Should
        // that fail too, the device's state is unknown: the context is lost.
        VkResult again = vk.vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX);
        if (again < 0) {
            mark_lost(std::string("vkWaitForFences (") + std::string(to_string(waited)) + ", then " +
                      std::string(to_string(again)) + " when waited for again) in Context::Impl::submit_and_wait");
        }
    }
    check(waited, "vk.vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX)", __FILE__, wait_line);
    if (stats == nullptr) {
        return;
    }
    ++stats->submits;
    if (timed) {
        uint64_t ticks[2] = {};
        VK_CHECK_ON(*this, vk.vkGetQueryPoolResults(device, timestamp_pool, 0, 2, sizeof ticks, ticks, sizeof(uint64_t),
                                                    VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        stats->device_timed = true;
        stats->device_seconds +=
            double(timestamp_ticks(ticks[0], ticks[1], timestamp_valid_bits)) * properties.limits.timestampPeriod * 1e-9;
    }
}

} // namespace vkisect
