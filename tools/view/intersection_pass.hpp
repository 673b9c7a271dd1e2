// vkisect's queries on the viewer's scene, recorded with vkisect::Recorder
// into the viewer's command buffers on the viewer's device buffers, which
// the renderer then draws from (DrawSources).
//
// record() writes, into one command buffer: the first time, the inputs'
// upload; the queries (2D: seg2d_hits, and seg2d_closest once closest hits
// are wanted; 3D: segtri_hits and segtri_closest); a copy of the
// HitCounter's vertex count into the instance count of the overlap bands'
// draw command, and of the counter and the closest records to host
// buffers; then the barrier from those writes to the frame's use
// (DRAW_INDIRECT / INDIRECT_COMMAND_READ, VERTEX_SHADER / SHADER_READ,
// TRANSFER / TRANSFER_READ). Nothing is read back between the queries and
// the draws: the host copies are read by finish(), after the commands
// completed, to grow the hits buffer when it was too small and to count
// the closest hits.
#pragma once

#include "draw_sources.hpp"
#include "gpu_objects.hpp"
#include "view_scene.hpp"

#include <vkisect/vkisect.hpp>

#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace vkisect::view {

class IntersectionPass {
public:
    // The scene must outlive the pass; the context is the one lent `device`.
    // `closest_2d`: record seg2d_closest from the first record() on (3D
    // always records segtri_closest).
    IntersectionPass(ViewerDevice& device, vkisect::Context& context, const ViewScene& scene,
                     bool closest_2d = false);

    void record(VkCommandBuffer cb);
    // 2D: record seg2d_closest too from the next record() on.
    void compute_closest() { closest_wanted_ = true; }
    bool computes_closest() const { return closest_wanted_; }

    struct Outcome {
        uint32_t hits = 0;     // every hit the queries found
        uint32_t stored = 0;   // those in the hits buffer (and drawn)
        uint32_t capacity = 0; // the room the hits buffer had
        bool grown = false;    // it was too small and now holds them all: record again
        // When the closest query ran: how many of the `elements` rows of A
        // (3D: segments) hit anything.
        std::optional<uint32_t> closest;
        uint32_t elements = 0;
    };
    // Call when the commands record() wrote have completed, and no frame that
    // draws from the pass is in flight (a grown buffer replaces the old one:
    // sources() changes). Releases what the recorder kept for those commands.
    Outcome finish();

    DrawSources sources() const;
    uint32_t capacity() const { return capacity_; }
    // The hits found by the last finished record(), in their record order
    // (grouped by tile, then ordered by pair); the closest hit of each row
    // of A (when computed: kind disjoint for none) or 3D segment. On demand:
    // copies and waits for the queue.
    std::vector<Hit2D> read_hits_2d();
    std::vector<SegTriHit> read_hits_3d();
    std::vector<Hit2D> read_closest_2d();
    std::vector<SegTriHit> read_closest_3d();

private:
    // Copies `bytes` from the start of `source` to the host and waits.
    std::vector<unsigned char> read_back(VkBuffer source, VkDeviceSize bytes);
    uint32_t record_bytes() const;
    uint32_t max_capacity() const;

    ViewerDevice& device_;
    const ViewScene& scene_;
    vkisect::Recorder recorder_;
    GpuBuffer a_, b_, segments_, triangles_;   // inputs
    std::optional<GpuBuffer> staging_;         // their upload, until the first finish()
    std::vector<std::pair<VkBuffer, VkBufferCopy>> uploads_; // from staging_ into the inputs
    GpuBuffer hits_, counter_, closest_, overlap_draw_, counter_readback_, closest_readback_;
    uint32_t capacity_ = 0;
    uint32_t stored_ = 0;
    bool closest_wanted_ = false;
    bool closest_recorded_ = false; // by the record() not yet finished
};

} // namespace vkisect::view
