// The Embree peer: the triangles in an Embree 3 BVH, one ray per segment.
// Without Embree 3 (CMake did not find it), the definitions at the end only
// report that: have_embree() is false and EmbreeSegTri throws.
#include "peers.hpp"
#include "peers_parallel.hpp"

#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>

#ifdef VKISECT_BENCH_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace vkisect::bench {

#ifdef VKISECT_BENCH_HAVE_EMBREE

namespace {

void check(RTCDevice device, const char* what)
{
    const RTCError error = rtcGetDeviceError(device);
    if (error != RTC_ERROR_NONE) {
        throw std::runtime_error(std::string("Embree: ") + what + " failed (RTCError " +
                                 std::to_string(static_cast<int>(error)) + ")");
    }
}

// The segment as an Embree ray (Embree 3 API reference, RTCRay): origin P0,
// direction P1 - P0, t in [0, 1], every mask bit, no motion blur.
RTCRay segment_ray(const Segment3D& s)
{
    RTCRay ray{};
    ray.org_x = s.x0;
    ray.org_y = s.y0;
    ray.org_z = s.z0;
    ray.dir_x = s.x1 - s.x0;
    ray.dir_y = s.y1 - s.y0;
    ray.dir_z = s.z1 - s.z0;
    ray.tnear = 0.0f;
    ray.tfar = 1.0f;
    ray.time = 0.0f;
    ray.mask = std::numeric_limits<unsigned>::max();
    ray.id = 0;
    ray.flags = 0;
    return ray;
}

} // namespace

// Owns the device and the committed scene (rtcNewDevice, rtcNewScene; released in reverse order).
struct EmbreeSegTri::Scene {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    double build_seconds = 0.0;

    ~Scene()
    {
        if (scene != nullptr) {
            rtcReleaseScene(scene);
        }
        if (device != nullptr) {
            rtcReleaseDevice(device);
        }
    }
};

bool have_embree() { return true; }

EmbreeSegTri::EmbreeSegTri(std::span<const Triangle3D> triangles) : scene_(std::make_unique<Scene>())
{
    const auto start = std::chrono::steady_clock::now();
    scene_->device = rtcNewDevice(nullptr);
    if (scene_->device == nullptr) {
        throw std::runtime_error("Embree: rtcNewDevice failed");
    }
    RTCDevice device = scene_->device;
    scene_->scene = rtcNewScene(device);
    check(device, "rtcNewScene");

    // One triangle mesh, each triangle its own three vertices (primID = index
    // into `triangles`). rtcSetNewGeometryBuffer allocates with the padding
    // Embree's vector loads need.
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), 3 * triangles.size()));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), triangles.size()));
    check(device, "rtcSetNewGeometryBuffer");
    for (size_t j = 0; j < triangles.size(); ++j) {
        const Triangle3D& t = triangles[j];
        const float corners[9] = {t.x0, t.y0, t.z0, t.x1, t.y1, t.z1, t.x2, t.y2, t.z2};
        for (size_t k = 0; k < 9; ++k) {
            vertices[9 * j + k] = corners[k];
        }
        for (unsigned k = 0; k < 3; ++k) {
            indices[3 * j + k] = static_cast<unsigned>(3 * j) + k;
        }
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_->scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene_->scene); // builds the BVH
    check(device, "rtcCommitScene");
    scene_->build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double EmbreeSegTri::build_seconds() const { return scene_->build_seconds; }

void EmbreeSegTri::closest(std::span<const Segment3D> segments, std::vector<uint32_t>& tri,
                           std::vector<float>& r) const
{
    tri.assign(segments.size(), std::numeric_limits<uint32_t>::max());
    r.assign(segments.size(), 0.0f);
    RTCScene scene = scene_->scene;
    detail::for_each_row(segments.size(), [&](size_t i) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit query{};
        query.ray = segment_ray(segments[i]);
        query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &context, &query);
        if (query.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
            tri[i] = query.hit.primID;
            r[i] = query.ray.tfar; // the hit's t
        }
    });
}

void EmbreeSegTri::any(std::span<const Segment3D> segments, std::vector<uint8_t>& any) const
{
    any.assign(segments.size(), 0);
    RTCScene scene = scene_->scene;
    detail::for_each_row(segments.size(), [&](size_t i) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRay ray = segment_ray(segments[i]);
        rtcOccluded1(scene, &context, &ray);
        // rtcOccluded1 sets tfar to -inf when it finds a hit.
        any[i] = ray.tfar == -std::numeric_limits<float>::infinity() ? 1 : 0;
    });
}

#else

struct EmbreeSegTri::Scene {};

bool have_embree() { return false; }

EmbreeSegTri::EmbreeSegTri(std::span<const Triangle3D>) { throw std::runtime_error("built without Embree"); }

double EmbreeSegTri::build_seconds() const { return 0.0; }

// Unreachable: the constructor throws.
void EmbreeSegTri::closest(std::span<const Segment3D>, std::vector<uint32_t>&, std::vector<float>&) const {}

void EmbreeSegTri::any(std::span<const Segment3D>, std::vector<uint8_t>&) const {}

#endif

EmbreeSegTri::~EmbreeSegTri() = default;
EmbreeSegTri::EmbreeSegTri(EmbreeSegTri&&) noexcept = default;
EmbreeSegTri& EmbreeSegTri::operator=(EmbreeSegTri&&) noexcept = default;

} // namespace vkisect::bench
