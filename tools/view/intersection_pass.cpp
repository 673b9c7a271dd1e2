#include "intersection_pass.hpp"

#include "example_engine.hpp" // example::Engine::barrier

#include <algorithm>
#include <cstddef>
#include <cstring>

namespace vkisect::view {

using example::Engine;

namespace {

constexpr VkBufferUsageFlags input_usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
constexpr VkBufferUsageFlags output_usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;

// What the frames do with the pass's outputs: draw (indirect and vertex
// shader reads) and copy them (on-demand reads).
constexpr VkPipelineStageFlags use_stages =
    VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
constexpr VkAccessFlags use_access =
    VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;

// Room for this many hits at first, per input element; grown to fit after
// a query that found more.
constexpr uint32_t first_hits_per_element = 32;
constexpr uint32_t min_capacity = 1024;

} // namespace

IntersectionPass::IntersectionPass(ViewerDevice& device, vkisect::Context& context, const ViewScene& scene,
                                   bool closest_2d)
    : device_(device), scene_(scene), recorder_(context), closest_wanted_(scene.three_d || closest_2d)
{
    using Memory = GpuBuffer::Memory;
    struct Input {
        GpuBuffer* buffer;
        const void* data;
        VkDeviceSize bytes;
    };
    std::vector<Input> inputs;
    uint64_t elements = 0;
    if (scene.three_d) {
        inputs = {{&segments_, scene.segments.data(), scene.segments.size() * sizeof(Segment3D)},
                  {&triangles_, scene.triangles.data(), scene.triangles.size() * sizeof(Triangle3D)}};
        elements = scene.segments.size();
    } else {
        inputs = {{&a_, scene.a.data(), scene.a.size() * sizeof(Segment2D)}};
        if (!scene.self) {
            inputs.push_back({&b_, scene.b.data(), scene.b.size() * sizeof(Segment2D)});
        }
        elements = scene.a.size() + scene.b.size();
    }
    // One closest record per row of A (3D: per segment), also in 2D before
    // the closest query first runs: the 2D segments' draw binds it.
    const VkDeviceSize closest_bytes = scene.three_d ? scene.segments.size() * sizeof(SegTriHit)
                                                     : scene.a.size() * sizeof(Hit2D);
    closest_ = GpuBuffer(device, closest_bytes, output_usage, Memory::device_local);
    closest_readback_ = GpuBuffer(device, closest_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, Memory::host_visible);
    VkDeviceSize upload_bytes = 0;
    for (const Input& in : inputs) {
        upload_bytes += in.bytes;
    }
    staging_.emplace(device, upload_bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, Memory::host_visible);
    VkDeviceSize offset = 0;
    for (const Input& in : inputs) {
        *in.buffer = GpuBuffer(device, in.bytes, input_usage, Memory::device_local);
        if (in.bytes != 0) {
            std::memcpy(static_cast<unsigned char*>(staging_->mapped()) + offset, in.data, in.bytes);
            uploads_.push_back({in.buffer->handle(), VkBufferCopy{offset, 0, in.bytes}});
        }
        offset += in.bytes;
    }

    capacity_ = uint32_t(std::clamp<uint64_t>(first_hits_per_element * elements, min_capacity, max_capacity()));
    hits_ = GpuBuffer(device, uint64_t(capacity_) * record_bytes(), output_usage, Memory::device_local);
    counter_ = GpuBuffer(device, sizeof(HitCounter), output_usage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                         Memory::device_local);
    overlap_draw_ = GpuBuffer(device, sizeof(VkDrawIndirectCommand),
                              VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                              Memory::device_local);
    counter_readback_ = GpuBuffer(device, sizeof(HitCounter), VK_BUFFER_USAGE_TRANSFER_DST_BIT, Memory::host_visible);
}

uint32_t IntersectionPass::record_bytes() const
{
    return scene_.three_d ? uint32_t(sizeof(SegTriHit)) : uint32_t(sizeof(Hit2D));
}

uint32_t IntersectionPass::max_capacity() const
{
    // The hits are one storage binding.
    return device_.properties().limits.maxStorageBufferRange / record_bytes();
}

void IntersectionPass::record(VkCommandBuffer cb)
{
    if (staging_) {
        for (const auto& [target, region] : uploads_) {
            vkCmdCopyBuffer(cb, staging_->handle(), target, 1, &region);
        }
        const VkDrawIndirectCommand quad{6, 0, 0, 0}; // one quad; the instance count is copied from the counter
        vkCmdUpdateBuffer(cb, overlap_draw_.handle(), 0, sizeof quad, &quad);
    }
    // Before vkisect: the uploads visible to its reads and to the copies
    // below, and the previous frames' use of the outputs finished.
    Engine::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT | use_stages, VK_ACCESS_TRANSFER_WRITE_BIT,
                    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                    VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT);

    const BufferSpan hits{hits_.handle(), 0, uint64_t(capacity_) * record_bytes()};
    const BufferSpan counter{counter_.handle(), 0, sizeof(HitCounter)};
    if (scene_.three_d) {
        SegTriBuffers in;
        in.segments = {segments_.handle(), 0, segments_.size()};
        in.segment_count = {uint32_t(scene_.segments.size()), std::nullopt};
        in.triangles = {triangles_.handle(), 0, triangles_.size()};
        in.triangle_count = {uint32_t(scene_.triangles.size()), std::nullopt};
        in.rays = scene_.rays;
        recorder_.segtri_hits(cb, in, hits, capacity_, counter);
        recorder_.segtri_closest(cb, in, {closest_.handle(), 0, closest_.size()});
        closest_recorded_ = true;
    } else {
        Seg2DBuffers in;
        in.a = {a_.handle(), 0, a_.size()};
        in.a_count = {uint32_t(scene_.a.size()), std::nullopt};
        in.self = scene_.self;
        if (!scene_.self) {
            in.b = {b_.handle(), 0, b_.size()};
            in.b_count = {uint32_t(scene_.b.size()), std::nullopt};
        }
        in.a_rays = scene_.rays;
        recorder_.seg2d_hits(cb, in, hits, capacity_, counter);
        if (closest_wanted_ && !scene_.a.empty()) {
            recorder_.seg2d_closest(cb, in, {closest_.handle(), 0, closest_.size()});
            closest_recorded_ = true;
        }
    }

    // After vkisect: its writes visible to the copies and to the frames.
    Engine::barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, use_stages, use_access);
    VkBufferCopy instances{offsetof(HitCounter, vertex_count), offsetof(VkDrawIndirectCommand, instanceCount),
                           sizeof(uint32_t)};
    vkCmdCopyBuffer(cb, counter_.handle(), overlap_draw_.handle(), 1, &instances);
    VkBufferCopy whole{0, 0, sizeof(HitCounter)};
    vkCmdCopyBuffer(cb, counter_.handle(), counter_readback_.handle(), 1, &whole);
    if (closest_recorded_ && closest_.size() != 0) {
        VkBufferCopy records{0, 0, closest_.size()};
        vkCmdCopyBuffer(cb, closest_.handle(), closest_readback_.handle(), 1, &records);
    }
    Engine::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                    VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                    VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_HOST_READ_BIT);
}

IntersectionPass::Outcome IntersectionPass::finish()
{
    recorder_.reset();
    staging_.reset();
    uploads_.clear();
    HitCounter c;
    std::memcpy(&c, counter_readback_.mapped(), sizeof c);
    Outcome o;
    o.hits = c.hits;
    o.stored = std::min(c.hits, capacity_);
    o.capacity = capacity_;
    o.elements = uint32_t(scene_.three_d ? scene_.segments.size() : scene_.a.size());
    if (closest_recorded_) {
        // Both records hold their kind at byte 8: 0 (disjoint) for no hit.
        static_assert(offsetof(Hit2D, kind) == 8 && offsetof(SegTriHit, kind) == 8);
        const auto* records = static_cast<const unsigned char*>(closest_readback_.mapped());
        const size_t stride = record_bytes();
        uint32_t with_hit = 0;
        for (uint32_t i = 0; i < o.elements; ++i) {
            uint32_t kind = 0;
            std::memcpy(&kind, records + i * stride + offsetof(Hit2D, kind), sizeof kind);
            with_hit += kind != 0 ? 1 : 0;
        }
        o.closest = with_hit;
        closest_recorded_ = false;
    }
    stored_ = o.stored;
    if (c.hits > capacity_) {
        uint32_t wanted = std::min(c.hits, max_capacity());
        if (wanted > capacity_) {
            capacity_ = wanted;
            hits_ = GpuBuffer(device_, uint64_t(capacity_) * record_bytes(), output_usage,
                              GpuBuffer::Memory::device_local);
            o.grown = true;
        }
    }
    return o;
}

DrawSources IntersectionPass::sources() const
{
    DrawSources s;
    s.three_d = scene_.three_d;
    s.rays = scene_.rays;
    s.a = a_.handle();
    s.a_count = uint32_t(scene_.a.size());
    s.b = b_.handle();
    s.b_count = uint32_t(scene_.b.size());
    s.self = scene_.self;
    s.segments = segments_.handle();
    s.segment_count = uint32_t(scene_.segments.size());
    s.triangles = triangles_.handle();
    s.triangle_count = uint32_t(scene_.triangles.size());
    s.closest = closest_.handle();
    s.hits = hits_.handle();
    s.hit_counter = counter_.handle();
    s.overlap_draw = overlap_draw_.handle();
    return s;
}

std::vector<unsigned char> IntersectionPass::read_back(VkBuffer source, VkDeviceSize bytes)
{
    if (bytes == 0) {
        return {};
    }
    GpuBuffer host(device_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, GpuBuffer::Memory::host_visible);
    VkCommandBuffer cb = device_.begin_commands();
    VkBufferCopy copy{0, 0, bytes};
    vkCmdCopyBuffer(cb, source, host.handle(), 1, &copy);
    Engine::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                    VK_ACCESS_HOST_READ_BIT);
    device_.submit_and_wait(cb);
    const auto* data = static_cast<const unsigned char*>(host.mapped());
    return std::vector<unsigned char>(data, data + bytes);
}

namespace {

template <class Record>
std::vector<Record> as_records(const std::vector<unsigned char>& bytes)
{
    std::vector<Record> out(bytes.size() / sizeof(Record));
    if (!out.empty()) {
        std::memcpy(out.data(), bytes.data(), out.size() * sizeof(Record));
    }
    return out;
}

} // namespace

std::vector<Hit2D> IntersectionPass::read_hits_2d()
{
    return as_records<Hit2D>(read_back(hits_.handle(), uint64_t(stored_) * sizeof(Hit2D)));
}

std::vector<SegTriHit> IntersectionPass::read_hits_3d()
{
    return as_records<SegTriHit>(read_back(hits_.handle(), uint64_t(stored_) * sizeof(SegTriHit)));
}

std::vector<Hit2D> IntersectionPass::read_closest_2d()
{
    return as_records<Hit2D>(read_back(closest_.handle(), scene_.a.size() * sizeof(Hit2D)));
}

std::vector<SegTriHit> IntersectionPass::read_closest_3d()
{
    return as_records<SegTriHit>(read_back(closest_.handle(), scene_.segments.size() * sizeof(SegTriHit)));
}

} // namespace vkisect::view
