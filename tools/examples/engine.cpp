// An example engine that embeds vkisect the way an engine would:
//
// - it creates its own Vulkan instance (with the validation layer and its own
//   messenger when VKISECT_VALIDATION=1), device, queue, buffers and command
//   buffer, and lends the first three to vkisect (vkisect::BorrowedVulkan);
// - in one command buffer it records a pass of its own (uploading a height
//   field mesh and rays from staging memory, and writing how many rays are in
//   use, which vkisect reads on the device), then vkisect's closest-hit and
//   all-hits queries (vkisect::Recorder), then a second pass of its own
//   (copying the results and the hit counter back to the host);
// - it submits once, waits, and checks every result against vkisect's C++
//   reference. Exit status 0 only if everything agrees and the validation
//   layer (when on) said nothing.
//
// Run as a test (ctest: engine_example) on lavapipe with validation on.
#include <vkisect/vkisect.hpp>

#include <vulkan/vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

void check(VkResult result, const char* what)
{
    if (result != VK_SUCCESS) {
        throw std::runtime_error(std::string(what) + " failed: VkResult " + std::to_string(result));
    }
}

std::vector<std::string> validation_messages;

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*)
{
    validation_messages.emplace_back(data->pMessage != nullptr ? data->pMessage : "?");
    std::fprintf(stderr, "engine: validation: %s\n", validation_messages.back().c_str());
    return VK_FALSE;
}

// A buffer with its own memory of the wanted properties.
struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;
};

class Engine {
public:
    Engine()
    {
        const char* env = std::getenv("VKISECT_VALIDATION");
        validation_ = env != nullptr && std::strcmp(env, "1") == 0;
        VkApplicationInfo app{};
        app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
        app.pApplicationName = "vkisect example engine";
        app.apiVersion = VK_API_VERSION_1_1;
        const char* layer = "VK_LAYER_KHRONOS_validation";
        const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
        VkDebugUtilsMessengerCreateInfoEXT messenger_info{};
        messenger_info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
        messenger_info.messageSeverity =
            VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        messenger_info.messageType =
            VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
        messenger_info.pfnUserCallback = on_message;
        VkInstanceCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
        info.pNext = validation_ ? &messenger_info : nullptr;
        info.pApplicationInfo = &app;
        info.enabledLayerCount = validation_ ? 1 : 0;
        info.ppEnabledLayerNames = &layer;
        info.enabledExtensionCount = validation_ ? 1 : 0;
        info.ppEnabledExtensionNames = &extension;
        check(vkCreateInstance(&info, nullptr, &instance_), "vkCreateInstance");
        if (validation_) {
            auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
            check(create(instance_, &messenger_info, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
        }

        uint32_t count = 0;
        check(vkEnumeratePhysicalDevices(instance_, &count, nullptr), "vkEnumeratePhysicalDevices");
        std::vector<VkPhysicalDevice> devices(count);
        check(vkEnumeratePhysicalDevices(instance_, &count, devices.data()), "vkEnumeratePhysicalDevices");
        for (VkPhysicalDevice d : devices) {
            uint32_t n = 0;
            vkGetPhysicalDeviceQueueFamilyProperties(d, &n, nullptr);
            std::vector<VkQueueFamilyProperties> families(n);
            vkGetPhysicalDeviceQueueFamilyProperties(d, &n, families.data());
            for (uint32_t f = 0; f < n && physical_ == VK_NULL_HANDLE; ++f) {
                if ((families[f].queueFlags & VK_QUEUE_COMPUTE_BIT) != 0) {
                    physical_ = d;
                    family_ = f;
                }
            }
        }
        if (physical_ == VK_NULL_HANDLE) {
            throw std::runtime_error("no Vulkan device with a compute queue");
        }
        vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
        float priority = 1.0f;
        VkDeviceQueueCreateInfo queue_info{};
        queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
        queue_info.queueFamilyIndex = family_;
        queue_info.queueCount = 1;
        queue_info.pQueuePriorities = &priority;
        VkDeviceCreateInfo device_info{};
        device_info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
        device_info.queueCreateInfoCount = 1;
        device_info.pQueueCreateInfos = &queue_info;
        check(vkCreateDevice(physical_, &device_info, nullptr, &device_), "vkCreateDevice");
        vkGetDeviceQueue(device_, family_, 0, &queue_);
        VkCommandPoolCreateInfo pool_info{};
        pool_info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
        pool_info.queueFamilyIndex = family_;
        check(vkCreateCommandPool(device_, &pool_info, nullptr, &pool_), "vkCreateCommandPool");
    }

    ~Engine()
    {
        for (Buffer& b : buffers_) {
            vkDestroyBuffer(device_, b.buffer, nullptr);
            vkFreeMemory(device_, b.memory, nullptr);
        }
        vkDestroyCommandPool(device_, pool_, nullptr);
        vkDestroyDevice(device_, nullptr); // the layer reports any object vkisect left behind
        if (messenger_ != VK_NULL_HANDLE) {
            auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
            destroy(instance_, messenger_, nullptr);
        }
        vkDestroyInstance(instance_, nullptr);
    }

    vkisect::BorrowedVulkan lend() const
    {
        vkisect::BorrowedVulkan b;
        b.instance = instance_;
        b.physical_device = physical_;
        b.device = device_;
        b.queue_family_index = family_;
        b.queue = queue_;
        return b;
    }

    // A buffer in device-local memory (host-visible: staging and readback).
    Buffer& buffer(VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible)
    {
        Buffer b;
        b.size = size;
        VkBufferCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
        info.size = size;
        info.usage = usage;
        info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        check(vkCreateBuffer(device_, &info, nullptr, &b.buffer), "vkCreateBuffer");
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(device_, b.buffer, &req);
        VkMemoryPropertyFlags wanted = host_visible
                                           ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                           : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
        uint32_t type = UINT32_MAX;
        for (uint32_t i = 0; i < memory_.memoryTypeCount && type == UINT32_MAX; ++i) {
            if ((req.memoryTypeBits & (1u << i)) != 0 && (memory_.memoryTypes[i].propertyFlags & wanted) == wanted) {
                type = i;
            }
        }
        if (type == UINT32_MAX) {
            throw std::runtime_error("no memory type for a buffer");
        }
        VkMemoryAllocateInfo alloc{};
        alloc.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        alloc.allocationSize = req.size;
        alloc.memoryTypeIndex = type;
        check(vkAllocateMemory(device_, &alloc, nullptr, &b.memory), "vkAllocateMemory");
        check(vkBindBufferMemory(device_, b.buffer, b.memory, 0), "vkBindBufferMemory");
        if (host_visible) {
            check(vkMapMemory(device_, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
        }
        buffers_.push_back(b);
        return buffers_.back();
    }

    VkCommandBuffer begin()
    {
        VkCommandBufferAllocateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
        info.commandPool = pool_;
        info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        info.commandBufferCount = 1;
        VkCommandBuffer cb = VK_NULL_HANDLE;
        check(vkAllocateCommandBuffers(device_, &info, &cb), "vkAllocateCommandBuffers");
        VkCommandBufferBeginInfo begin{};
        begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        check(vkBeginCommandBuffer(cb, &begin), "vkBeginCommandBuffer");
        return cb;
    }

    void submit_and_wait(VkCommandBuffer cb)
    {
        check(vkEndCommandBuffer(cb), "vkEndCommandBuffer");
        VkFenceCreateInfo fence_info{};
        fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        VkFence fence = VK_NULL_HANDLE;
        check(vkCreateFence(device_, &fence_info, nullptr, &fence), "vkCreateFence");
        VkSubmitInfo submit{};
        submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &cb;
        check(vkQueueSubmit(queue_, 1, &submit, fence), "vkQueueSubmit");
        check(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
        vkDestroyFence(device_, fence, nullptr);
        vkFreeCommandBuffers(device_, pool_, 1, &cb);
    }

    static void barrier(VkCommandBuffer cb, VkPipelineStageFlags src_stage, VkAccessFlags src_access,
                        VkPipelineStageFlags dst_stage, VkAccessFlags dst_access)
    {
        VkMemoryBarrier b{};
        b.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
        b.srcAccessMask = src_access;
        b.dstAccessMask = dst_access;
        vkCmdPipelineBarrier(cb, src_stage, dst_stage, 0, 1, &b, 0, nullptr, 0, nullptr);
    }

private:
    bool validation_ = false;
    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkPhysicalDeviceMemoryProperties memory_{};
    uint32_t family_ = 0;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    std::deque<Buffer> buffers_; // stable references
};

// Two layers of a 24 x 24 height field over [0, 24]^2 (two triangles a cell,
// shared edges), the second 5 above the first: a ray down hits both.
std::vector<vkisect::Triangle3D> height_field()
{
    const int n = 24;
    auto h = [](int x, int y) { return std::floor(3.0f * std::sin(0.4f * float(x)) * std::cos(0.3f * float(y))); };
    std::vector<vkisect::Triangle3D> out;
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            float x0 = float(x), y0 = float(y), x1 = float(x + 1), y1 = float(y + 1);
            for (float lift : {0.0f, 5.0f}) {
                out.push_back({x0, y0, h(x, y) + lift, x1, y0, h(x + 1, y) + lift, x1, y1, h(x + 1, y + 1) + lift});
                out.push_back({x0, y0, h(x, y) + lift, x1, y1, h(x + 1, y + 1) + lift, x0, y1, h(x, y + 1) + lift});
            }
        }
    }
    return out;
}

bool same_hit(const vkisect::SegTriHit& g, const vkisect::SegTriHit& w)
{
    auto close = [](float a, float b) { return std::fabs(a - b) <= 1e-5f * std::max(1.0f, std::fabs(b)); };
    return g.seg == w.seg && g.tri == w.tri && g.kind == w.kind && g.feature == w.feature && close(g.r, w.r) &&
           close(g.x, w.x) && close(g.y, w.y) && close(g.z, w.z);
}

int run()
{
    // The scene: rays from above the height field, pointing down and a little sideways.
    std::vector<vkisect::Triangle3D> mesh = height_field();
    const uint32_t max_rays = 4096; // what the commands are recorded for
    const uint32_t rays_used = 3000; // what the engine's pass says is in use
    std::vector<vkisect::Segment3D> rays(max_rays);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> pos(0.0f, 24.0f), tilt(-0.3f, 0.3f);
    for (vkisect::Segment3D& r : rays) {
        float x = pos(rng), y = pos(rng);
        r = {x, y, 10.0f, x + tilt(rng), y + tilt(rng), 9.0f};
    }
    const uint32_t capacity = 8192;

    Engine engine;
    vkisect::Context context(engine.lend());
    vkisect::Recorder recorder(context);

    const VkBufferUsageFlags storage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    const VkDeviceSize ray_bytes = rays.size() * sizeof(vkisect::Segment3D);
    const VkDeviceSize mesh_bytes = mesh.size() * sizeof(vkisect::Triangle3D);
    const VkDeviceSize closest_bytes = max_rays * sizeof(vkisect::SegTriHit);
    const VkDeviceSize hits_bytes = capacity * sizeof(vkisect::SegTriHit);
    Buffer& staging = engine.buffer(ray_bytes + mesh_bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
    std::memcpy(staging.mapped, rays.data(), ray_bytes);
    std::memcpy(static_cast<char*>(staging.mapped) + ray_bytes, mesh.data(), mesh_bytes);
    Buffer& ray_buffer = engine.buffer(ray_bytes, storage, false);
    Buffer& mesh_buffer = engine.buffer(mesh_bytes, storage, false);
    Buffer& ray_count = engine.buffer(sizeof(uint32_t), storage, false);
    Buffer& closest = engine.buffer(closest_bytes, storage, false);
    Buffer& hits = engine.buffer(hits_bytes, storage, false);
    Buffer& counter = engine.buffer(sizeof(vkisect::HitCounter), storage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, false);
    Buffer& readback = engine.buffer(closest_bytes + hits_bytes + sizeof(vkisect::HitCounter),
                                     VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);

    VkCommandBuffer cb = engine.begin();
    // The engine's first pass: upload, and the number of rays in use.
    VkBufferCopy ray_copy{0, 0, ray_bytes};
    VkBufferCopy mesh_copy{ray_bytes, 0, mesh_bytes};
    vkCmdCopyBuffer(cb, staging.buffer, ray_buffer.buffer, 1, &ray_copy);
    vkCmdCopyBuffer(cb, staging.buffer, mesh_buffer.buffer, 1, &mesh_copy);
    vkCmdUpdateBuffer(cb, ray_count.buffer, 0, sizeof(uint32_t), &rays_used);
    // Before vkisect: the inputs visible to compute shader reads.
    Engine::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);

    vkisect::SegTriBuffers in;
    in.segments = {ray_buffer.buffer, 0, ray_bytes};
    in.segment_count = {max_rays, vkisect::BufferSpan{ray_count.buffer, 0, sizeof(uint32_t)}};
    in.triangles = {mesh_buffer.buffer, 0, mesh_bytes};
    in.triangle_count = {static_cast<uint32_t>(mesh.size()), std::nullopt};
    in.rays = true;
    recorder.segtri_closest(cb, in, {closest.buffer, 0, closest_bytes});
    recorder.segtri_hits(cb, in, {hits.buffer, 0, hits_bytes}, capacity, {counter.buffer, 0, sizeof(vkisect::HitCounter)});

    // After vkisect: its shader writes visible to the engine's second pass.
    Engine::barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                    VK_ACCESS_TRANSFER_READ_BIT);
    VkBufferCopy back[] = {{0, 0, closest_bytes}, {0, closest_bytes, hits_bytes},
                           {0, closest_bytes + hits_bytes, sizeof(vkisect::HitCounter)}};
    vkCmdCopyBuffer(cb, closest.buffer, readback.buffer, 1, &back[0]);
    vkCmdCopyBuffer(cb, hits.buffer, readback.buffer, 1, &back[1]);
    vkCmdCopyBuffer(cb, counter.buffer, readback.buffer, 1, &back[2]);
    Engine::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                    VK_ACCESS_HOST_READ_BIT);
    engine.submit_and_wait(cb);
    recorder.reset();

    // Check against the C++ reference on the rays in use.
    const auto* gpu_closest = static_cast<const vkisect::SegTriHit*>(readback.mapped);
    const auto* gpu_hits = reinterpret_cast<const vkisect::SegTriHit*>(static_cast<const char*>(readback.mapped) + closest_bytes);
    vkisect::HitCounter gpu_counter;
    std::memcpy(&gpu_counter, static_cast<const char*>(readback.mapped) + closest_bytes + hits_bytes, sizeof gpu_counter);
    auto cpu = vkisect::make_cpu_segtri();
    vkisect::SegTriQuery q{std::span(rays).first(rays_used), mesh, true};
    std::vector<vkisect::SegTriHit> want_closest = cpu->closest(q);
    std::vector<vkisect::SegTriHit> want_hits = cpu->hits(q);

    int wrong = 0;
    size_t k = 0;
    for (uint32_t i = 0; i < rays_used; ++i) {
        bool has = k < want_closest.size() && want_closest[k].seg == i;
        bool gpu_has = vkisect::is_hit(gpu_closest[i].kind);
        if (has != gpu_has || (has && !same_hit(gpu_closest[i], want_closest[k]))) {
            ++wrong;
        }
        k += has ? 1 : 0;
    }
    std::vector<vkisect::SegTriHit> got_hits(gpu_hits, gpu_hits + std::min(gpu_counter.hits, capacity));
    std::sort(got_hits.begin(), got_hits.end(), [](const auto& a, const auto& b) {
        return a.seg != b.seg ? a.seg < b.seg : a.tri < b.tri;
    });
    bool hits_equal = gpu_counter.hits == want_hits.size() && got_hits.size() == want_hits.size() &&
                      std::equal(got_hits.begin(), got_hits.end(), want_hits.begin(), same_hit);
    bool counter_ok = gpu_counter.vertex_count == std::min<uint32_t>(gpu_counter.hits, capacity) &&
                      gpu_counter.instance_count == 1 && gpu_counter.groups_x == (gpu_counter.vertex_count + 63) / 64;
    std::printf("engine: %u of %u rays x %zu triangles on %s: %zu closest hits, %u hits (counter), %s\n", rays_used,
                max_rays, mesh.size(), context.device().name.c_str(), want_closest.size(), gpu_counter.hits,
                wrong == 0 && hits_equal && counter_ok ? "equal to the CPU reference" : "DIFFERENT from the CPU reference");
    if (wrong != 0 || !hits_equal || !counter_ok) {
        std::fprintf(stderr, "engine: %d closest results differ; hits %s; counter %s\n", wrong,
                     hits_equal ? "equal" : "differ", counter_ok ? "consistent" : "inconsistent");
        return 1;
    }
    return 0;
}

} // namespace

int main()
{
    int status = 1;
    try {
        status = run();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "engine: %s\n", e.what());
        return 1;
    }
    if (!validation_messages.empty()) {
        std::fprintf(stderr, "engine: %zu validation messages\n", validation_messages.size());
        return 1;
    }
    return status;
}
