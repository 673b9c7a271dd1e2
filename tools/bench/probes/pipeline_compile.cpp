// Probe: what creating each kernel's compute pipeline costs on the first
// Vulkan device: vkCreateShaderModule + vkCreateComputePipelines of the
// kernels named on the command line (all without arguments), each timed
// alone, after one untimed pipeline (hit_scan) that pays the process's
// one-time costs. Quoted by BENCHMARKS.md ("Pipeline creation"), which runs
// it once per kernel, each in a fresh process (the time of a pipeline
// depended on which ones a process had created before it), with
// MESA_SHADER_CACHE_DISABLE=true and without. Not built by CMake. Build and
// run (from the repository root, after a build in build/):
//
//   { for f in build/host/generated/shaders/*_spv.h; do n=$(basename $f _spv.h);
//       echo "#include <${n}_spv.h>"; echo "KERNEL(${n})"; done; } > /tmp/pipeline_kernels.inc
//   g++ -std=c++20 -O2 -Ibuild/host/generated/shaders -I/tmp tools/bench/probes/pipeline_compile.cpp \
//       -lvulkan -o /tmp/pipeline_compile
//   for k in $(ls build/host/generated/shaders/*_spv.h | xargs -n1 basename | sed 's/_spv.h//'); do
//       MESA_SHADER_CACHE_DISABLE=true /tmp/pipeline_compile $k; /tmp/pipeline_compile $k; done
#include <vulkan/vulkan.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string_view>
#include <vector>

struct Kernel {
    const char* name;
    std::span<const uint32_t> spirv;
};

// The include list names each kernel twice: its header, then KERNEL(name).
#define KERNEL(n)
#include "pipeline_kernels.inc"
#undef KERNEL

static std::vector<Kernel> kernels()
{
    std::vector<Kernel> k;
#define KERNEL(n) k.push_back(Kernel{#n, n##_spv});
#include "pipeline_kernels.inc"
#undef KERNEL
    return k;
}

#define CHECK(call)                                                                                                    \
    do {                                                                                                               \
        VkResult r_ = (call);                                                                                          \
        if (r_ != VK_SUCCESS) {                                                                                        \
            std::fprintf(stderr, "%s failed: %d\n", #call, int(r_));                                                   \
            return 1;                                                                                                  \
        }                                                                                                              \
    } while (0)

int main(int argc, char** argv)
{
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_2;
    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pApplicationInfo = &app;
    VkInstance instance;
    CHECK(vkCreateInstance(&ici, nullptr, &instance));
    uint32_t n = 1;
    VkPhysicalDevice phys;
    vkEnumeratePhysicalDevices(instance, &n, &phys);
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(phys, &props);
    float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    VkPhysicalDeviceFeatures features{};
    features.shaderFloat64 = VK_TRUE;
    features.shaderInt64 = VK_TRUE;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.pEnabledFeatures = &features;
    VkDevice device;
    CHECK(vkCreateDevice(phys, &dci, nullptr, &device));
    std::printf("device: %s\n| kernel | SPIR-V words | pipeline ms |\n| --- | ---: | ---: |\n", props.deviceName);
    std::vector<VkDescriptorSetLayoutBinding> bindings(16);
    for (uint32_t i = 0; i < bindings.size(); ++i) {
        bindings[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    }
    VkDescriptorSetLayoutCreateInfo sci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    sci.bindingCount = uint32_t(bindings.size());
    sci.pBindings = bindings.data();
    VkDescriptorSetLayout set_layout;
    CHECK(vkCreateDescriptorSetLayout(device, &sci, nullptr, &set_layout));
    VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, 128};
    VkPipelineLayoutCreateInfo lci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    lci.setLayoutCount = 1;
    lci.pSetLayouts = &set_layout;
    lci.pushConstantRangeCount = 1;
    lci.pPushConstantRanges = &push;
    VkPipelineLayout layout;
    CHECK(vkCreatePipelineLayout(device, &lci, nullptr, &layout));
    const std::vector<Kernel> all = kernels();
    std::vector<Kernel> timed;
    for (const Kernel& k : all) {
        bool named = argc == 1;
        for (int i = 1; i < argc; ++i) {
            named = named || std::string_view(argv[i]) == k.name;
        }
        if (named) {
            timed.push_back(k);
        }
    }
    if (timed.size() != size_t(argc == 1 ? all.size() : argc - 1)) {
        std::fprintf(stderr, "pipeline_compile: a kernel named is not in pipeline_kernels.inc\n");
        return 2;
    }
    timed.insert(timed.begin(), Kernel{nullptr, hit_scan_spv}); // the untimed first pipeline
    for (const Kernel& k : timed) {
        const auto t0 = std::chrono::steady_clock::now();
        VkShaderModuleCreateInfo mci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
        mci.codeSize = k.spirv.size_bytes();
        mci.pCode = k.spirv.data();
        VkShaderModule module;
        CHECK(vkCreateShaderModule(device, &mci, nullptr, &module));
        VkComputePipelineCreateInfo pci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
        pci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        pci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        pci.stage.module = module;
        pci.stage.pName = "main";
        pci.layout = layout;
        VkPipeline pipeline;
        CHECK(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &pci, nullptr, &pipeline));
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (k.name != nullptr) {
            std::printf("| %s | %zu | %.1f |\n", k.name, k.spirv.size(), ms);
        }
        vkDestroyPipeline(device, pipeline, nullptr);
        vkDestroyShaderModule(device, module, nullptr);
    }
    vkDestroyPipelineLayout(device, layout, nullptr);
    vkDestroyDescriptorSetLayout(device, set_layout, nullptr);
    vkDestroyDevice(device, nullptr);
    vkDestroyInstance(instance, nullptr);
    return 0;
}
