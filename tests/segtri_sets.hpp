// The 3D test sets shared by the GPU suites: random, adversarial lattice,
// aimed at a closed mesh, few segments against many triangles.
#pragma once

#include "scenes3d.hpp"

#include <vkisect/segtri.hpp>

#include <vector>

namespace vkisect::test {

struct Set {
    const char* name;
    std::vector<Segment3D> segments;
    std::vector<Triangle3D> triangles;
    bool rays;
};

inline std::vector<Set> sets()
{
    std::vector<Set> out;
    out.push_back({"uniform", tools::uniform_segments3d(1500, 1), tools::uniform_triangles(2000, 2), false});
    out.push_back({"uniform rays", tools::uniform_segments3d(600, 3), tools::uniform_triangles(1500, 4), true});
    out.push_back({"large triangles", tools::uniform_segments3d(800, 5, 0.5f), tools::uniform_triangles(700, 6, 0.4f), false});
    tools::SegTriSet adversarial = tools::adversarial_segtri_scene(4, 7);
    out.push_back({"adversarial lattice", adversarial.segments, adversarial.triangles, false});
    out.push_back({"adversarial lattice rays", adversarial.segments, adversarial.triangles, true});
    out.push_back({"aimed at a closed mesh", tools::aimed_segments(6, 2000, 8), tools::lattice_cube(6), false});
    // Few segments, many triangles: count and any spread the triangles over
    // 17 workgroup rows of 530 (the last 520) and add their results atomically.
    out.push_back({"few long segments, many triangles", tools::uniform_segments3d(40, 9, 1.5f),
                   tools::uniform_triangles(9000, 10, 0.2f), false});
    return out;
}

} // namespace vkisect::test
