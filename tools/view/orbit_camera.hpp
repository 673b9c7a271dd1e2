// The 3D view: a perspective camera orbiting a target point, y up.
//
// Left-drag rotates (yaw about y, pitch about the camera's right axis,
// limited to +-89 degrees), the wheel zooms (the distance to the target),
// right-drag pans (moves the target in the view plane). fit() frames a
// bounding sphere (its radius fills the vertical field of view, with 5% to
// spare): the first frame and the screenshot show the whole scene from yaw
// 35 degrees, pitch 25 degrees, looking at the sphere's centre.
#pragma once

#include <vkisect/segtri.hpp>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <span>

namespace vkisect::view {

struct Sphere {
    glm::vec3 centre{0.0f};
    float radius = 1.0f;
};

// Centred on the bounding box of every segment endpoint (a ray's origin and
// direction point) and triangle vertex, the radius reaching the farthest of
// them (1 if that is 0); a unit sphere at the origin when there are none.
Sphere bounding_sphere(std::span<const Segment3D> segments, std::span<const Triangle3D> triangles);

class OrbitCamera {
public:
    static constexpr float vertical_fov_degrees = 40.0f;

    void fit(const Sphere& scene);

    void rotate(double dx_px, double dy_px);
    void zoom(double wheel_steps);
    void pan(double dx_px, double dy_px, uint32_t viewport_height);

    // World to Vulkan clip space (x right, y down, depth 0 at the near plane,
    // 1 at the far plane) for an image of the given aspect ratio.
    glm::mat4 world_to_clip(uint32_t width, uint32_t height) const;
    glm::vec3 eye() const;
    // How far a ray is drawn from its origin: well past the far side of the scene.
    float ray_reach() const { return 4.0f * (distance_ + scene_.radius); }

private:
    glm::vec3 forward() const; // from the eye towards the target

    Sphere scene_;
    glm::vec3 target_{0.0f};
    float distance_ = 3.0f;
    float yaw_degrees_ = 35.0f;
    float pitch_degrees_ = 25.0f;
};

} // namespace vkisect::view
