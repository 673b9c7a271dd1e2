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
// - a moving mesh: a scene (mesh and BVH) built once from the engine's
//   indexed height field; each frame the engine writes new heights into its
//   own vertex buffer, and records vkisect's refit of the scene from that
//   buffer and the rays' closest hits, in the same command buffer;
// - it submits once, waits, and checks every result against vkisect's C++
//   reference. Exit status 0 only if everything agrees and the validation
//   layer (when on) said nothing.
//
// Run as a test (ctest: engine_example) on lavapipe with validation on.
#include "example_engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using example::Buffer;
using example::Engine;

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

std::vector<std::string> validation_messages; // the engine's, kept after it is gone

// A (n + 1) x (n + 1) height field as an engine keeps it: positions x, y, z
// and one more float a vertex (16-byte stride), two triangles a cell.
struct IndexedField {
    std::vector<float> vertices;
    std::vector<uint32_t> indices;
};

IndexedField moving_field(int n, float time)
{
    IndexedField f;
    for (int y = 0; y <= n; ++y) {
        for (int x = 0; x <= n; ++x) {
            float z = 2.0f * std::sin(0.4f * float(x) + time) * std::cos(0.3f * float(y) - 0.5f * time);
            f.vertices.insert(f.vertices.end(), {float(x), float(y), z, 1.0f});
        }
    }
    auto at = [n](int x, int y) { return static_cast<uint32_t>(y * (n + 1) + x); };
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            f.indices.insert(f.indices.end(), {at(x, y), at(x + 1, y), at(x + 1, y + 1)});
            f.indices.insert(f.indices.end(), {at(x, y), at(x + 1, y + 1), at(x, y + 1)});
        }
    }
    return f;
}

std::vector<vkisect::Triangle3D> triangles_of(const IndexedField& f)
{
    std::vector<vkisect::Triangle3D> out;
    for (size_t k = 0; k < f.indices.size(); k += 3) {
        const float* a = &f.vertices[4 * f.indices[k]];
        const float* b = &f.vertices[4 * f.indices[k + 1]];
        const float* c = &f.vertices[4 * f.indices[k + 2]];
        out.push_back({a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]});
    }
    return out;
}

// Frames of a moving mesh: returns the number of rays whose closest hit
// differs from the C++ reference on that frame's mesh, over every frame.
// Each frame the engine records the scene's refit (the tree built once, on
// the host) or, with `rebuild`, the scene's whole build on the device.
int moving_mesh_frames(Engine& engine, vkisect::Context& context, vkisect::Recorder& recorder,
                       const std::vector<vkisect::Segment3D>& rays, bool rebuild)
{
    const int n = 32;
    IndexedField field = moving_field(n, 0.0f);
    auto scene = rebuild ? vkisect::make_gpu_scene_for_recording(context, static_cast<uint32_t>(field.indices.size() / 3))
                         : vkisect::make_gpu_scene(context, vkisect::IndexedMesh{field.vertices, 16, field.indices});
    const VkBufferUsageFlags storage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    const VkDeviceSize vertex_bytes = field.vertices.size() * sizeof(float);
    const VkDeviceSize index_bytes = field.indices.size() * sizeof(uint32_t);
    const VkDeviceSize ray_bytes = rays.size() * sizeof(vkisect::Segment3D);
    const VkDeviceSize closest_bytes = rays.size() * sizeof(vkisect::SegTriHit);
    Buffer& staging = engine.buffer(vertex_bytes + index_bytes + ray_bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
    Buffer& vertices = engine.buffer(vertex_bytes, storage, false);
    Buffer& indices = engine.buffer(index_bytes, storage, false);
    Buffer& ray_buffer = engine.buffer(ray_bytes, storage, false);
    Buffer& closest = engine.buffer(closest_bytes, storage, false);
    Buffer& readback = engine.buffer(closest_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    std::memcpy(static_cast<char*>(staging.mapped) + vertex_bytes, field.indices.data(), index_bytes);
    std::memcpy(static_cast<char*>(staging.mapped) + vertex_bytes + index_bytes, rays.data(), ray_bytes);
    auto cpu = vkisect::make_cpu_segtri();
    int wrong = 0;
    for (int frame = 0; frame < 4; ++frame) {
        field = moving_field(n, 0.35f * float(frame));
        std::memcpy(staging.mapped, field.vertices.data(), vertex_bytes);
        VkCommandBuffer cb = engine.begin();
        // The engine's pass: this frame's vertices (and, once, indices and rays).
        VkBufferCopy copies[] = {{0, 0, vertex_bytes}, {vertex_bytes, 0, index_bytes},
                                 {vertex_bytes + index_bytes, 0, ray_bytes}};
        vkCmdCopyBuffer(cb, staging.buffer, vertices.buffer, 1, &copies[0]);
        if (frame == 0) {
            vkCmdCopyBuffer(cb, staging.buffer, indices.buffer, 1, &copies[1]);
            vkCmdCopyBuffer(cb, staging.buffer, ray_buffer.buffer, 1, &copies[2]);
        }
        Engine::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
        const uint32_t vertex_count = static_cast<uint32_t>(field.vertices.size() / 4);
        const vkisect::IndexedMeshBuffers mesh_buffers{{vertices.buffer, 0, vertex_bytes}, vertex_count, 16,
                                                       {indices.buffer, 0, index_bytes}};
        if (rebuild) {
            recorder.scene_build(cb, *scene, mesh_buffers);
        } else {
            recorder.scene_refit(cb, *scene, mesh_buffers);
        }
        vkisect::SceneBuffers in{{ray_buffer.buffer, 0, ray_bytes}, {static_cast<uint32_t>(rays.size()), std::nullopt},
                                 true};
        recorder.scene_closest(cb, *scene, in, {closest.buffer, 0, closest_bytes});
        Engine::barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                        VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
        VkBufferCopy back{0, 0, closest_bytes};
        vkCmdCopyBuffer(cb, closest.buffer, readback.buffer, 1, &back);
        Engine::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                        VK_ACCESS_HOST_READ_BIT);
        engine.submit_and_wait(cb);
        recorder.reset();

        const std::vector<vkisect::Triangle3D> mesh = triangles_of(field);
        std::vector<vkisect::SegTriHit> want = cpu->closest({rays, mesh, true});
        const auto* got = static_cast<const vkisect::SegTriHit*>(readback.mapped);
        size_t k = 0, hit = 0, unfinished = 0;
        for (uint32_t i = 0; i < rays.size(); ++i) {
            bool has = k < want.size() && want[k].seg == i;
            // A ray the device leaves to the host (scene_unfinished: past its
            // step budget, or a pair exact precision decides on the host) is
            // the host API's to answer: an engine would query it there.
            if (static_cast<uint32_t>(got[i].kind) == vkisect::scene_unfinished) {
                ++unfinished;
            } else if (has != vkisect::is_hit(got[i].kind) || (has && !same_hit(got[i], want[k]))) {
                ++wrong;
            }
            hit += has ? 1 : 0;
            k += has ? 1 : 0;
        }
        std::printf("engine: moving mesh, frame %d: %zu triangles %s on the device, %zu of %zu rays hit, %zu left "
                    "to the host\n",
                    frame, mesh.size(), rebuild ? "rebuilt" : "refit", hit, rays.size(), unfinished);
    }
    return wrong;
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

    const char* env = std::getenv("VKISECT_VALIDATION");
    Engine engine(env != nullptr && std::strcmp(env, "1") == 0);
    auto context = std::make_unique<vkisect::Context>(engine.lend());
    auto recorder_owner = std::make_unique<vkisect::Recorder>(*context);
    vkisect::Recorder& recorder = *recorder_owner;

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
                max_rays, mesh.size(), context->device().name.c_str(), want_closest.size(), gpu_counter.hits,
                wrong == 0 && hits_equal && counter_ok ? "equal to the CPU reference" : "DIFFERENT from the CPU reference");
    std::vector<vkisect::Segment3D> field_rays(2000);
    std::uniform_real_distribution<float> over(0.0f, 32.0f);
    for (vkisect::Segment3D& r : field_rays) {
        float x = over(rng), y = over(rng);
        r = {x, y, 10.0f, x + tilt(rng), y + tilt(rng), 9.0f};
    }
    for (bool rebuild : {false, true}) {
        const int moving_wrong = moving_mesh_frames(engine, *context, recorder, field_rays, rebuild);
        std::printf("engine: moving mesh, %s: %s\n", rebuild ? "rebuilt" : "refit",
                    moving_wrong == 0 ? "every frame equal to the CPU reference" : "DIFFERENT from the CPU reference");
        wrong += moving_wrong;
    }
    // vkisect's objects go first, then the engine's; the layer reports at
    // vkDestroyDevice anything left behind.
    recorder_owner.reset();
    context.reset();
    engine.destroy();
    validation_messages = engine.messages();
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
