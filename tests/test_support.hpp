// Helpers shared by the test suites: element-by-element comparison of
// results with a stated ULP bound.
#pragma once

#include <vkisect/error.hpp>
#include <vkisect/query_options.hpp>
#include <vkisect/seg2d.hpp>
#include <vkisect/segtri.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>
#include <string>
#include <type_traits>

namespace vkisect::test {

// The GPU/CPU parameter bound: t and u within 4 ULP of each other, x and y
// within 4 ULP at the magnitude of the point's terms (max of |x|, |x0|,
// |t (x1 - x0)|), since x = x0 + t (x1 - x0) inherits t's error scaled by
// the segment. Vulkan's division is accurate to 2.5 ULP; the rest is exact
// rounding of precise operations.
constexpr float max_ulps = 4.0f;

// Names parameterized cases after their `name` field, with every character
// that is not a letter or digit replaced by '_' (gtest's rule for names).
struct CaseName {
    template <class ParamInfo>
    std::string operator()(const ParamInfo& info) const
    {
        std::string name;
        for (char ch : std::string(info.param.name)) {
            name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
        }
        return name;
    }
};

// Options for a query in `precision` with broad phase `accel`.
inline QueryOptions with_precision(Precision precision, Accel accel = Accel::automatic)
{
    QueryOptions options;
    options.precision = precision;
    options.accel = accel;
    return options;
}

inline float ulp_at(float magnitude)
{
    magnitude = std::max(std::fabs(magnitude), std::numeric_limits<float>::min());
    return std::nextafter(magnitude, std::numeric_limits<float>::infinity()) - magnitude;
}

inline bool within_ulps(float a, float b, float scale)
{
    return std::fabs(a - b) <= max_ulps * ulp_at(std::max({std::fabs(a), std::fabs(b), std::fabs(scale)}));
}

inline std::string describe(const Hit2D& h)
{
    std::ostringstream s;
    s << "(" << h.a << ", " << h.b << ") " << to_string(h.kind) << " t=" << h.t << " u=" << h.u << " x=" << h.x
      << " y=" << h.y << " end t=" << h.t_end << " u=" << h.u_end << " x=" << h.x_end << " y=" << h.y_end;
    return s.str();
}

// Same pairs in the same order with the same kinds, parameters within the bound.
inline void expect_same_hits(std::span<const Hit2D> got, std::span<const Hit2D> want, std::span<const Segment2D> a,
                             const char* label)
{
    ASSERT_EQ(got.size(), want.size()) << label << ": hit count";
    size_t reported = 0;
    for (size_t k = 0; k < got.size() && reported < 10; ++k) {
        const Hit2D& g = got[k];
        const Hit2D& w = want[k];
        bool same = g.a == w.a && g.b == w.b && g.kind == w.kind;
        if (same) {
            const Segment2D& s = a[g.a];
            float sx = std::max(std::fabs(s.x0), std::fabs(s.x1 - s.x0) * std::max(std::fabs(w.t), std::fabs(w.t_end)));
            float sy = std::max(std::fabs(s.y0), std::fabs(s.y1 - s.y0) * std::max(std::fabs(w.t), std::fabs(w.t_end)));
            same = within_ulps(g.t, w.t, 0) && within_ulps(g.u, w.u, 0) && within_ulps(g.t_end, w.t_end, 0) &&
                   within_ulps(g.u_end, w.u_end, 0) && within_ulps(g.x, w.x, sx) && within_ulps(g.y, w.y, sy) &&
                   within_ulps(g.x_end, w.x_end, sx) && within_ulps(g.y_end, w.y_end, sy);
        }
        if (!same) {
            ADD_FAILURE() << label << ": hit " << k << " differs:\n  got  " << describe(g) << "\n  want " << describe(w);
            ++reported;
        }
    }
}

inline std::string describe(const SegTriHit& h)
{
    std::ostringstream s;
    s << "(" << h.seg << ", " << h.tri << ") " << to_string(h.kind) << " feature=" << static_cast<int64_t>(
        h.feature == no_feature ? -1 : static_cast<int64_t>(h.feature))
      << " r=" << h.r << " s=" << h.s << " t=" << h.t << " p=(" << h.x << ", " << h.y << ", " << h.z << ") end r="
      << h.r_end << " s=" << h.s_end << " t=" << h.t_end << " p=(" << h.x_end << ", " << h.y_end << ", " << h.z_end
      << ")";
    return s.str();
}

// 3D: the same pairs in the same order with the same kinds and features; r
// within the bound; the point within the bound at the magnitude of its terms
// (P0 and r (P1 - P0)); s and t within the bound at the magnitude of
// |P - V0| / (shortest edge of u, v), since s and t are differences of the
// point's coordinates divided by an edge (0 to 1 for a point in the triangle).
inline void expect_same_segtri_hits(std::span<const SegTriHit> got, std::span<const SegTriHit> want,
                                    std::span<const Segment3D> segments, std::span<const Triangle3D> triangles,
                                    const char* label)
{
    ASSERT_EQ(got.size(), want.size()) << label << ": hit count";
    size_t reported = 0;
    for (size_t k = 0; k < got.size() && reported < 10; ++k) {
        const SegTriHit& g = got[k];
        const SegTriHit& w = want[k];
        bool same = g.seg == w.seg && g.tri == w.tri && g.kind == w.kind && g.feature == w.feature;
        if (same) {
            const Segment3D& sg = segments[g.seg];
            const Triangle3D& tr = triangles[g.tri];
            float rmax = std::max(std::fabs(w.r), std::fabs(w.r_end));
            float px = std::max(std::fabs(sg.x0), std::fabs(sg.x1 - sg.x0) * rmax);
            float py = std::max(std::fabs(sg.y0), std::fabs(sg.y1 - sg.y0) * rmax);
            float pz = std::max(std::fabs(sg.z0), std::fabs(sg.z1 - sg.z0) * rmax);
            float edge = std::min(std::hypot(tr.x1 - tr.x0, tr.y1 - tr.y0, tr.z1 - tr.z0),
                                  std::hypot(tr.x2 - tr.x0, tr.y2 - tr.y0, tr.z2 - tr.z0));
            float st_scale = edge > 0 ? std::max(1.0f, std::max({px, py, pz, std::fabs(tr.x0), std::fabs(tr.y0),
                                                                 std::fabs(tr.z0)}) / edge)
                                      : 1.0f;
            same = within_ulps(g.r, w.r, 0) && within_ulps(g.r_end, w.r_end, 0) && within_ulps(g.x, w.x, px) &&
                   within_ulps(g.y, w.y, py) && within_ulps(g.z, w.z, pz) && within_ulps(g.x_end, w.x_end, px) &&
                   within_ulps(g.y_end, w.y_end, py) && within_ulps(g.z_end, w.z_end, pz) &&
                   within_ulps(g.s, w.s, st_scale) && within_ulps(g.t, w.t, st_scale) &&
                   within_ulps(g.s_end, w.s_end, st_scale) && within_ulps(g.t_end, w.t_end, st_scale);
        }
        if (!same) {
            ADD_FAILURE() << label << ": hit " << k << " differs:\n  got  " << describe(g) << "\n  want " << describe(w);
            ++reported;
        }
    }
}

// Records a query's progress calls: install() sets options.progress, which
// then checks that `done` never decreases; calls, last_done and last_total
// say what arrived.
struct ProgressLog {
    uint64_t calls = 0, last_done = 0, last_total = 0;
    void install(QueryOptions& options)
    {
        options.progress = [this](uint64_t done, uint64_t total) {
            EXPECT_GE(done, last_done);
            last_done = done;
            last_total = total;
            ++calls;
        };
    }
};

// f() must throw Error(invalid_input) whose what() contains `message`.
inline void expect_invalid_input(const std::function<void()>& f, const std::string& message)
{
    try {
        f();
        ADD_FAILURE() << "accepted; want an error naming " << message;
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_input);
        EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
}

// Bit for bit: the same records in the same order.
template <class T>
void expect_identical(std::span<const T> got, std::span<const T> want, const std::string& label)
{
    ASSERT_EQ(got.size(), want.size()) << label << ": size";
    size_t reported = 0;
    for (size_t k = 0; k < got.size() && reported < 10; ++k) {
        if (std::memcmp(&got[k], &want[k], sizeof(T)) != 0) {
            if constexpr (std::is_same_v<T, SegTriHit> || std::is_same_v<T, Hit2D>) {
                ADD_FAILURE() << label << ": record " << k << " differs:\n  got  " << describe(got[k])
                              << "\n  want " << describe(want[k]);
            } else {
                ADD_FAILURE() << label << ": element " << k << " is " << got[k] << ", want " << want[k];
            }
            ++reported;
        }
    }
}

template <class T>
void expect_same_elements(std::span<const T> got, std::span<const T> want, const char* label)
{
    ASSERT_EQ(got.size(), want.size()) << label;
    size_t reported = 0;
    for (size_t k = 0; k < got.size() && reported < 10; ++k) {
        if (!(got[k] == want[k])) {
            ADD_FAILURE() << label << ": element " << k << " differs: got " << static_cast<uint64_t>(got[k])
                          << ", want " << static_cast<uint64_t>(want[k]);
            ++reported;
        }
    }
}

} // namespace vkisect::test
