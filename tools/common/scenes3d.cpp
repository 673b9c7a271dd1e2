#include "scenes3d.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

namespace vkisect::tools {
namespace {

using Rng = std::mt19937_64;

float uniform(Rng& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
int integer(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

struct P {
    int x, y, z;
};

Segment3D seg(P a, P b)
{
    return {float(a.x), float(a.y), float(a.z), float(b.x), float(b.y), float(b.z)};
}

Triangle3D tri(P a, P b, P c)
{
    return {float(a.x), float(a.y), float(a.z), float(b.x), float(b.y), float(b.z),
            float(c.x), float(c.y), float(c.z)};
}

// A point of face `face` (0..5: x = 0, x = max, y = 0, y = max, z = 0, z = max)
// at in-face coordinates (a, b).
P on_face(int face, int max, int a, int b)
{
    int fixed = face % 2 == 0 ? 0 : max;
    switch (face / 2) {
    case 0: return {fixed, a, b};
    case 1: return {a, fixed, b};
    default: return {a, b, fixed};
    }
}

// A random target on the lattice cube's surface: a grid vertex, a grid-line
// midpoint, or a diagonal midpoint (all integers, the grid spacing being 2).
P surface_target(Rng& rng, int cells)
{
    const int max = 2 * cells;
    int face = integer(rng, 0, 5);
    int a = 2 * integer(rng, 0, cells);
    int b = 2 * integer(rng, 0, cells);
    switch (integer(rng, 0, 2)) {
    case 0: break;                                   // vertex
    case 1: if (a < max) { a += 1; } break;          // midpoint of a grid line
    default: if (a < max && b < max) { a += 1; b += 1; } break; // centre of a cell: on its diagonal
    }
    return on_face(face, max, a, b);
}

} // namespace

std::vector<Triangle3D> uniform_triangles(size_t n, uint64_t seed, float size)
{
    Rng rng(seed);
    std::vector<Triangle3D> out(n);
    for (Triangle3D& t : out) {
        float c[3] = {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1)};
        float v[9];
        for (int k = 0; k < 9; ++k) {
            v[k] = c[k % 3] + uniform(rng, -size, size);
        }
        t = {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]};
    }
    return out;
}

std::vector<Triangle3D> uv_sphere(int slices, int stacks, float cx, float cy, float cz, float radius)
{
    const double pi = 3.14159265358979323846;
    // Vertex (i, j): slice i (mod slices), stack j from the north pole (0) to the south (stacks).
    auto vertex = [&](int i, int j) {
        if (j == 0 || j == stacks) {
            return std::array<float, 3>{cx, cy, cz + (j == 0 ? radius : -radius)};
        }
        double theta = pi * j / stacks;
        double phi = 2 * pi * (i % slices) / slices;
        return std::array<float, 3>{float(cx + radius * std::sin(theta) * std::cos(phi)),
                                    float(cy + radius * std::sin(theta) * std::sin(phi)),
                                    float(cz + radius * std::cos(theta))};
    };
    auto tri3 = [](std::array<float, 3> a, std::array<float, 3> b, std::array<float, 3> c) {
        return Triangle3D{a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]};
    };
    std::vector<Triangle3D> out;
    out.reserve(size_t(2) * slices * (stacks - 1));
    for (int j = 0; j < stacks; ++j) {
        for (int i = 0; i < slices; ++i) {
            if (j != 0) {
                out.push_back(tri3(vertex(i, j), vertex(i, j + 1), vertex(i + 1, j)));
            }
            if (j != stacks - 1) {
                out.push_back(tri3(vertex(i + 1, j), vertex(i, j + 1), vertex(i + 1, j + 1)));
            }
        }
    }
    return out;
}

std::vector<Segment3D> sphere_workload_segments(size_t n, uint64_t seed, float length)
{
    Rng rng(seed);
    std::vector<Segment3D> out(n);
    for (Segment3D& s : out) {
        float p[3] = {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1)};
        float z = uniform(rng, -1, 1);
        float phi = uniform(rng, 0, 6.2831853f);
        float r = std::sqrt(std::max(0.0f, 1 - z * z));
        float d[3] = {r * std::cos(phi), r * std::sin(phi), z};
        s = {p[0], p[1], p[2], p[0] + length * d[0], p[1] + length * d[1], p[2] + length * d[2]};
    }
    return out;
}

std::vector<Triangle3D> clustered_triangles(size_t n, size_t clusters, uint64_t seed)
{
    Rng rng(seed);
    std::vector<std::array<float, 3>> centres(std::max<size_t>(clusters, 1));
    for (auto& c : centres) {
        c = {uniform(rng, 0.1f, 0.9f), uniform(rng, 0.1f, 0.9f), uniform(rng, 0.1f, 0.9f)};
    }
    std::vector<Triangle3D> out(n);
    for (size_t k = 0; k < n; ++k) {
        float v[9];
        if (k % 97 == 0) {
            // A long sliver across the cube.
            float a[3] = {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1)};
            float b[3] = {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1)};
            for (int i = 0; i < 3; ++i) {
                v[i] = a[i];
                v[3 + i] = b[i];
                v[6 + i] = b[i] + uniform(rng, -1e-3f, 1e-3f);
            }
        } else {
            const auto& c = centres[k % centres.size()];
            float spread = 0.02f;
            float size = std::pow(10.0f, uniform(rng, -4, -1));
            float at[3];
            for (int i = 0; i < 3; ++i) {
                at[i] = c[i] + uniform(rng, -spread, spread);
            }
            for (int i = 0; i < 9; ++i) {
                v[i] = at[i % 3] + uniform(rng, -size, size);
            }
        }
        out[k] = {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]};
    }
    return out;
}

void move_smoothly(float& x, float& y, float& z, float phase)
{
    const float dx = 0.1f * std::sin(7 * y + phase), dy = 0.08f * std::cos(5 * z - phase),
                dz = 0.12f * std::sin(3 * x + 2 * phase);
    x += dx;
    y += dy;
    z += dz;
}

std::vector<Segment3D> uniform_segments3d(size_t n, uint64_t seed, float max_length)
{
    Rng rng(seed);
    std::vector<Segment3D> out(n);
    for (Segment3D& s : out) {
        float p[3] = {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1)};
        float d[3] = {uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
        float length = uniform(rng, 0, max_length);
        s = {p[0], p[1], p[2], p[0] + length * d[0], p[1] + length * d[1], p[2] + length * d[2]};
    }
    return out;
}

std::vector<Triangle3D> lattice_cube(int cells)
{
    const int max = 2 * cells;
    std::vector<Triangle3D> out;
    for (int face = 0; face < 6; ++face) {
        for (int i = 0; i < cells; ++i) {
            for (int j = 0; j < cells; ++j) {
                int a = 2 * i, b = 2 * j;
                P p00 = on_face(face, max, a, b), p10 = on_face(face, max, a + 2, b);
                P p01 = on_face(face, max, a, b + 2), p11 = on_face(face, max, a + 2, b + 2);
                if ((i + j) % 2 == 0) {
                    out.push_back(tri(p00, p10, p11));
                    out.push_back(tri(p00, p11, p01));
                } else {
                    out.push_back(tri(p00, p10, p01));
                    out.push_back(tri(p10, p11, p01));
                }
            }
        }
    }
    return out;
}

std::vector<Segment3D> aimed_segments(int cells, size_t n, uint64_t seed)
{
    Rng rng(seed);
    const int max = 2 * cells;
    std::vector<Segment3D> out;
    out.reserve(n);
    while (out.size() < n) {
        P t = surface_target(rng, cells);
        P p0{integer(rng, 1, max - 1), integer(rng, 1, max - 1), integer(rng, 1, max - 1)};
        int k = integer(rng, 3, 9);
        P p1{p0.x + k * (t.x - p0.x), p0.y + k * (t.y - p0.y), p0.z + k * (t.z - p0.z)};
        out.push_back(seg(p0, p1));
    }
    return out;
}

SegTriSet adversarial_segtri_scene(int cells, uint64_t seed)
{
    Rng rng(seed);
    const int max = 2 * cells;
    SegTriSet scene;
    scene.triangles = lattice_cube(cells);
    // Degenerate triangles: collinear (distinct, and with two equal vertices) and points.
    for (int k = 0; k < 6; ++k) {
        P a = surface_target(rng, cells);
        P b = surface_target(rng, cells);
        P mid{(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2};
        P twice{2 * b.x - a.x, 2 * b.y - a.y, 2 * b.z - a.z};
        scene.triangles.push_back(tri(a, b, twice));
        scene.triangles.push_back(tri(a, a, b));
        scene.triangles.push_back(tri(mid, mid, mid));
    }
    // Small random lattice triangles around the cube.
    for (int k = 0; k < 12; ++k) {
        P a{integer(rng, -2, max + 2), integer(rng, -2, max + 2), integer(rng, -2, max + 2)};
        P b{a.x + integer(rng, -3, 3), a.y + integer(rng, -3, 3), a.z + integer(rng, -3, 3)};
        P c{a.x + integer(rng, -3, 3), a.y + integer(rng, -3, 3), a.z + integer(rng, -3, 3)};
        scene.triangles.push_back(tri(a, b, c));
    }

    std::vector<Segment3D>& s = scene.segments;
    for (const Segment3D& a : aimed_segments(cells, 96, seed + 1)) {
        s.push_back(a);
    }
    for (int k = 0; k < 24; ++k) {
        int face = integer(rng, 0, 5);
        // Coplanar on a face: along a grid line, across a diagonal, through a
        // vertex, partly outside the face, wholly outside it.
        int a = 2 * integer(rng, 0, cells), b = 2 * integer(rng, 0, cells);
        s.push_back(seg(on_face(face, max, a, -1), on_face(face, max, a, max + 3)));
        s.push_back(seg(on_face(face, max, -2, -2), on_face(face, max, max + 2, max + 2)));
        s.push_back(seg(on_face(face, max, a - 1, b + 1), on_face(face, max, a + 1, b - 1)));
        s.push_back(seg(on_face(face, max, integer(rng, 0, max), integer(rng, 0, max)),
                        on_face(face, max, integer(rng, -3, max + 3), integer(rng, -3, max + 3))));
        s.push_back(seg(on_face(face, max, max + 1, 0), on_face(face, max, max + 4, max)));
        // Zero-length: at a surface target, inside a face, off the surface.
        P t = surface_target(rng, cells);
        s.push_back(seg(t, t));
        P f = on_face(face, max, integer(rng, 0, max), integer(rng, 0, max));
        s.push_back(seg(f, f));
        P off{integer(rng, 1, max - 1), integer(rng, 1, max - 1), integer(rng, 1, max - 1)};
        s.push_back(seg(off, off));
        // Ending on a face from outside, and starting on it going out.
        P out{t.x + (t.x == 0 ? -3 : (t.x == max ? 3 : 0)), t.y + (t.y == 0 ? -3 : (t.y == max ? 3 : 0)),
              t.z + (t.z == 0 ? -3 : (t.z == max ? 3 : 0))};
        out.x += integer(rng, -1, 1);
        s.push_back(seg(out, t));
        s.push_back(seg(t, out));
    }
    // Random lattice segments crossing the cube.
    for (int k = 0; k < 48; ++k) {
        P a{integer(rng, -4, max + 4), integer(rng, -4, max + 4), integer(rng, -4, max + 4)};
        P b{integer(rng, -4, max + 4), integer(rng, -4, max + 4), integer(rng, -4, max + 4)};
        s.push_back(seg(a, b));
    }
    return scene;
}

namespace {

float mapped(float x) { return 0.1f * x + 0.37f; }

Triangle3D mapped(const Triangle3D& t)
{
    return {mapped(t.x0), mapped(t.y0), mapped(t.z0), mapped(t.x1), mapped(t.y1),
            mapped(t.z1), mapped(t.x2), mapped(t.y2), mapped(t.z2)};
}

// a + b, where it is exact in float32.
bool exact_sum(float a, float b, float& out)
{
    out = a + b;
    return static_cast<double>(out) == static_cast<double>(a) + static_cast<double>(b);
}

} // namespace

FloatSegTriSet adversarial_float_segtri_scene(int cells, size_t through, uint64_t seed)
{
    FloatSegTriSet out;
    SegTriSet integer_scene = adversarial_segtri_scene(cells, seed);
    for (const Triangle3D& t : integer_scene.triangles) {
        out.scene.triangles.push_back(mapped(t));
    }
    for (const Segment3D& s : integer_scene.segments) {
        out.scene.segments.push_back(
            {mapped(s.x0), mapped(s.y0), mapped(s.z0), mapped(s.x1), mapped(s.y1), mapped(s.z1)});
    }
    out.first_through = out.scene.segments.size();
    // The mapped cube's triangles come first (lattice_cube order).
    const size_t cube = lattice_cube(cells).size();
    Rng rng(seed + 1);
    while (out.scene.segments.size() - out.first_through < through) {
        const Triangle3D& t = out.scene.triangles[static_cast<size_t>(integer(rng, 0, static_cast<int>(cube) - 1))];
        const float v[3][3] = {{t.x0, t.y0, t.z0}, {t.x1, t.y1, t.z1}, {t.x2, t.y2, t.z2}};
        const int a = integer(rng, 0, 2);
        const int b = integer(rng, 0, 1) == 0 ? a : (a + 1) % 3; // a vertex, or an edge's midpoint
        // delta on a coarse dyadic grid, up to about one cell in each axis.
        float p0[3], p1[3];
        bool exact = true;
        for (int k = 0; k < 3; ++k) {
            const float delta = std::ldexp(static_cast<float>(integer(rng, -64, 64)), -8);
            exact = exact && exact_sum(v[a][k], -delta, p0[k]) && exact_sum(v[b][k], delta, p1[k]);
        }
        const bool moves = p0[0] != p1[0] || p0[1] != p1[1] || p0[2] != p1[2];
        if (exact && moves) {
            out.scene.segments.push_back({p0[0], p0[1], p0[2], p1[0], p1[1], p1[2]});
        }
    }
    return out;
}

} // namespace vkisect::tools
