#include "picking.hpp"

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace vkisect::view {

namespace {

// Distance from p to the segment a-b (all in pixels).
double distance_to_segment(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b)
{
    glm::dvec2 d = b - a;
    double len2 = glm::dot(d, d);
    double t = len2 > 0 ? std::clamp(glm::dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * d));
}

// The clip-space line a-b in pixels, cut at the near plane (as the shaders
// do); nothing when it lies wholly behind it.
std::optional<std::pair<glm::dvec2, glm::dvec2>> to_pixels(glm::vec4 a, glm::vec4 b, uint32_t width, uint32_t height)
{
    if (a.z < 0 && b.z < 0) {
        return std::nullopt;
    }
    if (a.z < 0) {
        a = glm::mix(a, b, a.z / (a.z - b.z));
    } else if (b.z < 0) {
        b = glm::mix(b, a, b.z / (b.z - a.z));
    }
    auto px = [&](glm::vec4 c) {
        return glm::dvec2((c.x / c.w + 1.0) * 0.5 * width, (c.y / c.w + 1.0) * 0.5 * height);
    };
    return std::make_pair(px(a), px(b));
}

// A 2D ray's far point as drawn: its line extended past the frame's edge.
glm::dvec2 ray_end_2d(glm::dvec2 o, glm::dvec2 d, uint32_t width, uint32_t height)
{
    double reach = 2.0 * (width + height) + glm::length(o);
    double len = glm::length(d - o);
    return len > 0 ? o + (d - o) * (reach / len) : o;
}

std::string point(double x, double y)
{
    char text[64];
    std::snprintf(text, sizeof text, "(%g, %g)", x, y);
    return text;
}

} // namespace

std::optional<PickedSegment> pick_segment(const ViewScene& scene, const glm::mat4& world_to_clip, uint32_t width,
                                          uint32_t height, float ray_reach, double x, double y,
                                          std::span<const Hit2D> closest_2d)
{
    std::optional<PickedSegment> best;
    double best_px = pick_radius_px;
    auto consider = [&](PickedSegment s, glm::vec3 p0, glm::vec3 p1, bool ray) {
        if (ray && scene.three_d && p1 != p0) {
            p1 = p0 + glm::normalize(p1 - p0) * ray_reach;
        }
        auto line = to_pixels(world_to_clip * glm::vec4(p0, 1), world_to_clip * glm::vec4(p1, 1), width, height);
        if (!line) {
            return;
        }
        auto [a, b] = *line;
        if (ray && !scene.three_d) {
            b = ray_end_2d(a, b, width, height);
        }
        double d = distance_to_segment({x, y}, a, b);
        if (d <= best_px) {
            best_px = d;
            best = s;
        }
    };
    if (scene.three_d) {
        for (uint32_t i = 0; i < scene.segments.size(); ++i) {
            const Segment3D& s = scene.segments[i];
            consider({false, i}, {s.x0, s.y0, s.z0}, {s.x1, s.y1, s.z1}, scene.rays);
        }
    } else {
        for (uint32_t i = 0; i < scene.a.size(); ++i) {
            const Segment2D& s = scene.a[i];
            if (i < closest_2d.size() && is_hit(closest_2d[i].kind)) {
                consider({false, i}, {s.x0, s.y0, 0}, {closest_2d[i].x, closest_2d[i].y, 0}, false);
            } else {
                consider({false, i}, {s.x0, s.y0, 0}, {s.x1, s.y1, 0}, scene.rays);
            }
        }
        for (uint32_t i = 0; i < scene.b.size(); ++i) {
            const Segment2D& s = scene.b[i];
            consider({true, i}, {s.x0, s.y0, 0}, {s.x1, s.y1, 0}, false);
        }
    }
    return best;
}

void print_hits(std::FILE* out, const ViewScene& scene, PickedSegment picked, const std::vector<Hit2D>& hits,
                const Hit2D* closest)
{
    const char* a_name = "A";
    const char* b_name = scene.self ? "A" : "B";
    std::vector<Hit2D> mine;
    for (const Hit2D& h : hits) {
        bool as_a = !picked.in_b && h.a == picked.index;
        bool as_b = (picked.in_b || scene.self) && h.b == picked.index;
        if (as_a || as_b) {
            mine.push_back(h);
        }
    }
    std::sort(mine.begin(), mine.end(), [](const Hit2D& p, const Hit2D& q) { return p.a != q.a ? p.a < q.a : p.b < q.b; });
    const Segment2D& s = picked.in_b ? scene.b[picked.index] : scene.a[picked.index];
    std::fprintf(out, "%s %u %s-%s%s: %zu hit%s", picked.in_b ? b_name : a_name, picked.index,
                 point(s.x0, s.y0).c_str(), point(s.x1, s.y1).c_str(), scene.rays && !picked.in_b ? " (ray)" : "",
                 mine.size(), mine.size() == 1 ? "" : "s");
    if (closest != nullptr && !picked.in_b && is_hit(closest->kind)) {
        std::fprintf(out, ", the closest %s %u at t = %g", b_name, closest->b, closest->t);
    }
    std::fprintf(out, "\n");
    for (const Hit2D& h : mine) {
        std::string kind(to_string(h.kind));
        if (h.kind == Kind2D::overlap) {
            std::fprintf(out, "  %s %u x %s %u: overlap from %s to %s, t = %g to %g, u = %g to %g\n", a_name, h.a,
                         b_name, h.b, point(h.x, h.y).c_str(), point(h.x_end, h.y_end).c_str(), h.t, h.t_end, h.u,
                         h.u_end);
        } else {
            std::fprintf(out, "  %s %u x %s %u: %s at %s, t = %g, u = %g\n", a_name, h.a, b_name, h.b, kind.c_str(),
                         point(h.x, h.y).c_str(), h.t, h.u);
        }
    }
    std::fflush(out);
}

void print_hits(std::FILE* out, const ViewScene& scene, uint32_t segment, const std::vector<SegTriHit>& hits,
                const SegTriHit& closest)
{
    std::vector<SegTriHit> mine;
    for (const SegTriHit& h : hits) {
        if (h.seg == segment) {
            mine.push_back(h);
        }
    }
    std::sort(mine.begin(), mine.end(),
              [](const SegTriHit& p, const SegTriHit& q) { return p.r != q.r ? p.r < q.r : p.tri < q.tri; });
    const Segment3D& s = scene.segments[segment];
    std::fprintf(out, "segment %u (%g, %g, %g)-(%g, %g, %g)%s: %zu hit%s", segment, s.x0, s.y0, s.z0, s.x1, s.y1, s.z1,
                 scene.rays ? " (ray)" : "", mine.size(), mine.size() == 1 ? "" : "s");
    if (is_hit(closest.kind)) {
        std::fprintf(out, ", the closest triangle %u at r = %g", closest.tri, closest.r);
    }
    std::fprintf(out, "\n");
    for (const SegTriHit& h : mine) {
        std::string kind(to_string(h.kind));
        char feature[16] = "";
        if (h.feature != no_feature) {
            std::snprintf(feature, sizeof feature, " %u", h.feature);
        }
        if (h.kind == SegTriKind::coplanar) {
            std::fprintf(out, "  triangle %u: coplanar from (%g, %g, %g) to (%g, %g, %g), r = %g to %g\n", h.tri, h.x,
                         h.y, h.z, h.x_end, h.y_end, h.z_end, h.r, h.r_end);
        } else {
            std::fprintf(out, "  triangle %u: %s%s at (%g, %g, %g), r = %g, s = %g, t = %g\n", h.tri, kind.c_str(),
                         feature, h.x, h.y, h.z, h.r, h.s, h.t);
        }
    }
    std::fflush(out);
}

} // namespace vkisect::view
