#include "orbit_camera.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>

namespace vkisect::view {

Sphere bounding_sphere(std::span<const Segment3D> segments, std::span<const Triangle3D> triangles)
{
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    auto add = [&](float x, float y, float z) {
        lo = glm::min(lo, glm::vec3(x, y, z));
        hi = glm::max(hi, glm::vec3(x, y, z));
    };
    for (const Segment3D& s : segments) {
        add(s.x0, s.y0, s.z0);
        add(s.x1, s.y1, s.z1);
    }
    for (const Triangle3D& t : triangles) {
        add(t.x0, t.y0, t.z0);
        add(t.x1, t.y1, t.z1);
        add(t.x2, t.y2, t.z2);
    }
    if (lo.x > hi.x) {
        return {};
    }
    glm::vec3 centre = 0.5f * (lo + hi);
    float radius = 0.0f;
    auto reach = [&](float x, float y, float z) { radius = std::max(radius, glm::length(glm::vec3(x, y, z) - centre)); };
    for (const Segment3D& s : segments) {
        reach(s.x0, s.y0, s.z0);
        reach(s.x1, s.y1, s.z1);
    }
    for (const Triangle3D& t : triangles) {
        reach(t.x0, t.y0, t.z0);
        reach(t.x1, t.y1, t.z1);
        reach(t.x2, t.y2, t.z2);
    }
    return {centre, radius > 0.0f ? radius : 1.0f};
}

void OrbitCamera::fit(const Sphere& scene)
{
    scene_ = scene;
    target_ = scene.centre;
    distance_ = 1.05f * scene.radius / std::sin(glm::radians(0.5f * vertical_fov_degrees));
    yaw_degrees_ = 35.0f;
    pitch_degrees_ = 25.0f;
}

void OrbitCamera::rotate(double dx_px, double dy_px)
{
    yaw_degrees_ -= float(0.3 * dx_px);
    pitch_degrees_ = std::clamp(pitch_degrees_ + float(0.3 * dy_px), -89.0f, 89.0f);
}

void OrbitCamera::zoom(double wheel_steps)
{
    distance_ = std::clamp(distance_ * float(std::pow(0.85, wheel_steps)), 1e-3f * scene_.radius, 1e3f * scene_.radius);
}

void OrbitCamera::pan(double dx_px, double dy_px, uint32_t viewport_height)
{
    // World units per pixel at the target's distance.
    float per_px = 2.0f * distance_ * std::tan(glm::radians(0.5f * vertical_fov_degrees)) / float(viewport_height);
    glm::vec3 right = glm::normalize(glm::cross(forward(), glm::vec3(0, 1, 0)));
    glm::vec3 up = glm::cross(right, forward());
    target_ += (-float(dx_px) * right + float(dy_px) * up) * per_px;
}

glm::vec3 OrbitCamera::forward() const
{
    float yaw = glm::radians(yaw_degrees_), pitch = glm::radians(pitch_degrees_);
    // The eye sits at target - forward * distance.
    return -glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
}

glm::vec3 OrbitCamera::eye() const { return target_ - forward() * distance_; }

glm::mat4 OrbitCamera::world_to_clip(uint32_t width, uint32_t height) const
{
    glm::mat4 view = glm::lookAt(eye(), target_, glm::vec3(0, 1, 0));
    float near_plane = 0.05f * distance_;
    float far_plane = distance_ + 8.0f * scene_.radius;
    glm::mat4 projection = glm::perspective(glm::radians(vertical_fov_degrees), float(width) / float(height),
                                            near_plane, far_plane);
    projection[1][1] *= -1.0f; // Vulkan's clip y points down
    return projection * view;
}

} // namespace vkisect::view
