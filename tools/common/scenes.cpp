#include "scenes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace vkisect::tools {
namespace {

using Rng = std::mt19937_64;

float uniform(Rng& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
int integer(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

Segment2D from_ints(int x0, int y0, int x1, int y1)
{
    return {static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1), static_cast<float>(y1)};
}

int clamp1000(int v) { return std::clamp(v, -1000, 1000); }

} // namespace

std::vector<Segment2D> uniform_segments(size_t n, uint64_t seed, float max_length)
{
    Rng rng(seed);
    std::vector<Segment2D> out(n);
    for (Segment2D& s : out) {
        float x = uniform(rng, 0.0f, 1.0f);
        float y = uniform(rng, 0.0f, 1.0f);
        float angle = uniform(rng, 0.0f, 6.2831853f);
        float length = uniform(rng, 0.0f, max_length);
        s = {x, y, x + length * std::cos(angle), y + length * std::sin(angle)};
    }
    return out;
}

std::vector<Segment2D> clustered_segments(size_t n, uint64_t seed)
{
    Rng rng(seed);
    const int clusters = 8;
    std::vector<std::pair<float, float>> centres(clusters);
    for (auto& c : centres) {
        c = {uniform(rng, 0.0f, 1.0f), uniform(rng, 0.0f, 1.0f)};
    }
    std::normal_distribution<float> spread(0.0f, 0.02f);
    std::vector<Segment2D> out(n);
    for (Segment2D& s : out) {
        auto [cx, cy] = centres[static_cast<size_t>(integer(rng, 0, clusters - 1))];
        s = {cx + spread(rng), cy + spread(rng), cx + spread(rng), cy + spread(rng)};
    }
    return out;
}

std::vector<Segment2D> fixed_length_segments(size_t n, uint64_t seed, float length)
{
    Rng rng(seed);
    std::vector<Segment2D> out(n);
    for (Segment2D& s : out) {
        float x = uniform(rng, 0.0f, 1.0f);
        float y = uniform(rng, 0.0f, 1.0f);
        float angle = uniform(rng, 0.0f, 6.2831853f);
        float dx = 0.5f * length * std::cos(angle);
        float dy = 0.5f * length * std::sin(angle);
        s = {x - dx, y - dy, x + dx, y + dy};
    }
    return out;
}

std::vector<Segment2D> mixed_length_segments(size_t n, uint64_t seed)
{
    Rng rng(seed);
    const float cluster_x[3] = {0.2f, 0.5f, 0.8f};
    const float cluster_y[3] = {0.7f, 0.3f, 0.75f};
    std::vector<Segment2D> out(n);
    for (size_t i = 0; i < n; ++i) {
        float x, y, length;
        if (i % 100 == 0) {
            x = uniform(rng, 0.0f, 1.0f);
            y = uniform(rng, 0.0f, 1.0f);
            length = uniform(rng, 0.5f, 1.4f);
        } else if (i % 10 == 1) {
            const int c = integer(rng, 0, 2);
            x = cluster_x[c] + uniform(rng, -0.005f, 0.005f);
            y = cluster_y[c] + uniform(rng, -0.005f, 0.005f);
            length = uniform(rng, 0.0f, 0.01f);
        } else if (i % 50 == 7) {
            x = uniform(rng, 0.0f, 1.0f);
            y = uniform(rng, 0.0f, 1.0f);
            length = 0.0f; // a point
        } else {
            x = uniform(rng, 0.0f, 1.0f);
            y = uniform(rng, 0.0f, 1.0f);
            length = uniform(rng, 0.0f, 0.01f);
        }
        float angle = uniform(rng, 0.0f, 6.2831853f);
        out[i] = {x, y, x + length * std::cos(angle), y + length * std::sin(angle)};
    }
    return out;
}

std::vector<Segment2D> uniform_rays(size_t n, uint64_t seed)
{
    Rng rng(seed);
    std::vector<Segment2D> out(n);
    for (Segment2D& s : out) {
        float x = uniform(rng, 0.0f, 1.0f);
        float y = uniform(rng, 0.0f, 1.0f);
        float angle = uniform(rng, 0.0f, 6.2831853f);
        s = {x, y, x + std::cos(angle), y + std::sin(angle)};
    }
    return out;
}

std::vector<Segment2D> offset_segments(size_t n, uint64_t seed)
{
    Rng rng(seed);
    std::vector<Segment2D> out(n);
    for (Segment2D& s : out) {
        float x = 1.0e4f + uniform(rng, 0.0f, 4.0f);
        float y = 1.0e4f + uniform(rng, 0.0f, 4.0f);
        float angle = uniform(rng, 0.0f, 6.2831853f);
        float length = uniform(rng, 0.01f, 1.0f);
        s = {x, y, x + length * std::cos(angle), y + length * std::sin(angle)};
    }
    return out;
}

std::vector<Segment2D> adversarial_integer_segments(size_t n, uint64_t seed)
{
    Rng rng(seed);
    std::vector<Segment2D> out;
    out.reserve(n);
    // A small pool of points makes shared endpoints frequent.
    std::vector<std::pair<int, int>> pool(24);
    for (auto& p : pool) {
        p = {integer(rng, -40, 40), integer(rng, -40, 40)};
    }
    auto pick = [&] { return pool[static_cast<size_t>(integer(rng, 0, static_cast<int>(pool.size()) - 1))]; };
    while (out.size() < n) {
        switch (integer(rng, 0, 7)) {
        case 0: { // shared endpoints
            auto [x0, y0] = pick();
            auto [x1, y1] = pick();
            out.push_back(from_ints(x0, y0, x1, y1));
            break;
        }
        case 1: { // fan around a centre
            auto [cx, cy] = pick();
            int spokes = integer(rng, 3, 8);
            for (int k = 0; k < spokes && out.size() < n; ++k) {
                out.push_back(from_ints(cx, cy, clamp1000(cx + integer(rng, -60, 60)), clamp1000(cy + integer(rng, -60, 60))));
            }
            break;
        }
        case 2: { // T-junction: an endpoint exactly inside another segment
            int x = integer(rng, -50, 50), y = integer(rng, -50, 50);
            int dx = integer(rng, -5, 5), dy = integer(rng, -5, 5);
            int k = integer(rng, 2, 9);
            int j = integer(rng, 1, k - 1);
            out.push_back(from_ints(x, y, x + k * dx, y + k * dy));
            if (out.size() < n) {
                int ex = x + j * dx, ey = y + j * dy;
                out.push_back(from_ints(ex, ey, ex + integer(rng, -30, 30), ey + integer(rng, -30, 30)));
            }
            break;
        }
        case 3: { // collinear family on one lattice line
            int x = integer(rng, -50, 50), y = integer(rng, -50, 50);
            int dx = integer(rng, -4, 4), dy = integer(rng, -4, 4);
            int members = integer(rng, 2, 5);
            for (int m = 0; m < members && out.size() < n; ++m) {
                int k0 = integer(rng, -10, 10), k1 = integer(rng, -10, 10);
                out.push_back(from_ints(x + k0 * dx, y + k0 * dy, x + k1 * dx, y + k1 * dy));
            }
            break;
        }
        case 4: { // parallel strip
            int x = integer(rng, -50, 50), y = integer(rng, -50, 50);
            int dx = integer(rng, -6, 6), dy = integer(rng, -6, 6);
            int rows = integer(rng, 2, 4);
            for (int m = 0; m < rows && out.size() < n; ++m) {
                int ox = -dy * m, oy = dx * m;
                int len = integer(rng, 1, 6);
                out.push_back(from_ints(x + ox, y + oy, x + ox + len * dx, y + oy + len * dy));
            }
            break;
        }
        case 5: { // a point, often on a pool segment's lattice line
            auto [x0, y0] = pick();
            auto [x1, y1] = pick();
            int g = std::max(1, std::abs(std::gcd(x1 - x0, y1 - y0)));
            int j = integer(rng, -1, g + 1);
            int px = x0 + j * (x1 - x0) / g, py = y0 + j * (y1 - y0) / g;
            out.push_back(from_ints(px, py, px, py));
            break;
        }
        case 6: { // extreme magnitudes
            out.push_back(from_ints(integer(rng, -1000, 1000), integer(rng, -1000, 1000), integer(rng, -1000, 1000),
                                    integer(rng, -1000, 1000)));
            break;
        }
        default: { // short random lattice segments
            int x = integer(rng, -50, 50), y = integer(rng, -50, 50);
            out.push_back(from_ints(x, y, x + integer(rng, -20, 20), y + integer(rng, -20, 20)));
            break;
        }
        }
    }
    out.resize(n);
    return out;
}

std::vector<Segment2D> adversarial_float_segments(size_t n, uint64_t seed)
{
    Rng rng(seed);
    std::vector<Segment2D> out;
    out.reserve(n);
    auto push = [&](float x0, float y0, float x1, float y1) {
        if (out.size() < n) {
            out.push_back({x0, y0, x1, y1});
        }
    };
    // The line y = 0.5 x + 0.25 at x = m / 1024: every such point is exact.
    auto on_line = [](int m) {
        const float x = static_cast<float>(m) / 1024.0f;
        return std::pair<float, float>{x, 0.5f * x + 0.25f};
    };
    const std::vector<Segment2D> lattice = adversarial_integer_segments(n, seed + 1);
    size_t next_lattice = 0;
    while (out.size() < n) {
        switch (integer(rng, 0, 5)) {
        case 0:
        case 1: { // the integer set, mapped: near touches by a few ulps
            for (int k = 0; k < 8 && next_lattice < lattice.size(); ++k, ++next_lattice) {
                const Segment2D& s = lattice[next_lattice];
                auto map = [](float v) { return 0.1f * v + 0.37f; };
                push(map(s.x0), map(s.y0), map(s.x1), map(s.y1));
            }
            break;
        }
        case 2: { // a fan of near-parallel segments from one shared point
            const float cx = uniform(rng, -2.0f, 2.0f);
            const float cy = uniform(rng, -2.0f, 2.0f);
            const float angle = uniform(rng, 0.0f, 6.2831853f);
            const int spokes = integer(rng, 3, 7);
            for (int k = 0; k < spokes; ++k) {
                const double a = angle + k * std::ldexp(1.0, -20);
                const float length = uniform(rng, 0.5f, 3.0f);
                push(cx, cy, static_cast<float>(cx + length * std::cos(a)),
                     static_cast<float>(cy + length * std::sin(a)));
            }
            // and one through the shared point from the other side
            const float back = uniform(rng, 0.5f, 2.0f);
            push(static_cast<float>(cx - back * std::cos(angle)), static_cast<float>(cy - back * std::sin(angle)), cx,
                 cy);
            break;
        }
        case 3: { // an exactly collinear chain: overlaps, end-to-end touches, gaps
            int m = integer(rng, -2048, 2048);
            const int members = integer(rng, 2, 5);
            for (int k = 0; k < members; ++k) {
                const int m0 = m + integer(rng, -300, 300);
                const int m1 = m0 + integer(rng, -400, 400);
                auto [x0, y0] = on_line(m0);
                auto [x1, y1] = on_line(m1);
                push(x0, y0, x1, y1);
                m = m1; // the next one may start where this one ends
            }
            break;
        }
        case 4: { // points on the line, one ulp off it, and crossing segments through them
            auto [x, y] = on_line(integer(rng, -2048, 2048));
            switch (integer(rng, 0, 3)) {
            case 0: push(x, y, x, y); break;
            case 1: {
                const float off = std::nextafter(y, integer(rng, 0, 1) ? 10.0f : -10.0f);
                push(x, off, x, off);
                break;
            }
            case 2: push(x, y, x + uniform(rng, -1.0f, 1.0f), y - uniform(rng, 0.2f, 1.0f)); break;
            default: {
                const float off = std::nextafter(y, 10.0f);
                push(x, off, x + uniform(rng, -1.0f, 1.0f), off + uniform(rng, 0.2f, 1.0f));
                break;
            }
            }
            break;
        }
        default: { // a tiny segment (length about 1e-6) at a point of the line
            auto [x, y] = on_line(integer(rng, -2048, 2048));
            const float dx = uniform(rng, -1e-6f, 1e-6f);
            const float dy = uniform(rng, -1e-6f, 1e-6f);
            push(x - dx, y - dy, x + dx, y + dy);
            break;
        }
        }
    }
    return out;
}

std::vector<Segment2D> default_scene()
{
    std::vector<Segment2D> scene = uniform_segments(6000, 1);
    std::vector<Segment2D> clustered = clustered_segments(2000, 2);
    scene.insert(scene.end(), clustered.begin(), clustered.end());
    // The integer cases, scaled into the unit square by a power of two (exact).
    for (Segment2D s : adversarial_integer_segments(2000, 3)) {
        const float k = 1.0f / 128.0f;
        scene.push_back({0.5f + s.x0 * k, 0.5f + s.y0 * k, 0.5f + s.x1 * k, 0.5f + s.y1 * k});
    }
    return scene;
}

} // namespace vkisect::tools
