// Probe: the share of 2D pairs that exact precision's filter leaves to the
// exact stage (shaders/common/seg2d.glsl), per benchmark workload, on the
// pairs a query tests:
//   - the map and mixed sets of vkisect-bench --scenes-2d (within(), as the
//     broad phase tests them: every pair whose boxes overlap, found by a
//     sweep over x);
//   - the rays of rays_walls_closest against the walls their slab
//     traversal would visit is not reproduced here: rays are tested against
//     every wall of a 2,000-wall map instead (all pairs);
//   - uniform and adversarial sets, all pairs.
// Counts, per set: pairs tested, those the count and hits kernels' first pass
// leaves undecided (seg2d_crossing_undecided), those seg2d_intersect
// (pairs, finish, closest) sends to the exact stage, and its certain misses
// that need one exact sign (d's) for their kind. Not built by CMake;
// BENCHMARKS.md ("Exact precision") quotes its figures. Build and run:
//
//   g++ -std=c++20 -O2 -ffp-contract=off -Ihost/include -Ihost/src -Ishaders -Itools/common \
//       tools/bench/probes/exact_share.cpp tools/common/scenes.cpp -o /tmp/exact_share && /tmp/exact_share
#include "scenes.hpp"
#include "shared_formulas.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using vkisect::Segment2D;
namespace shared = vkisect::shared;

struct Share {
    uint64_t pairs = 0;
    uint64_t undecided = 0;   // by the count and hits kernels' first pass
    uint64_t exact_stage = 0; // by seg2d_intersect's filter
    uint64_t one_sign = 0;    // seg2d_intersect's misses that need d's exact sign only
};

void test_pair(const Segment2D& a, const Segment2D& b, bool ray, Share& share)
{
    const shared::vec2 p0(a.x0, a.y0), p1(a.x1, a.y1), q0(b.x0, b.y0), q1(b.x1, b.y1);
    const shared::Seg2DCrossing c = shared::seg2d_crossing(p1 - p0, q1 - q0, q0 - p0);
    share.pairs += 1;
    share.undecided += shared::seg2d_crossing_undecided(c, ray, true) ? 1 : 0;
    // seg2d_intersect_filtered: the whole exact stage, or (a certain miss
    // of uncertain d between two segments of positive length) one exact sign.
    const bool decided =
        shared::seg2d_crossing_certainly_crosses(c, ray) || shared::seg2d_crossing_certainly_misses(c, ray);
    const bool point = (a.x0 == a.x1 && a.y0 == a.y1) || (b.x0 == b.x1 && b.y0 == b.y1);
    share.exact_stage += decided ? 0 : 1;
    share.one_sign += decided && !(c.d > c.err) && !point ? 1 : 0;
}

Share all_pairs(const std::vector<Segment2D>& a, const std::vector<Segment2D>& b, bool ray)
{
    Share share;
    for (const Segment2D& s : a) {
        for (const Segment2D& t : b) {
            test_pair(s, t, ray, share);
        }
    }
    return share;
}

// within(): the pairs i < j whose boxes overlap (closed), as a broad phase tests them.
Share overlapping_pairs(const std::vector<Segment2D>& s)
{
    struct Box {
        float x0, y0, x1, y1;
        size_t i;
    };
    std::vector<Box> boxes;
    for (size_t i = 0; i < s.size(); ++i) {
        boxes.push_back({std::min(s[i].x0, s[i].x1), std::min(s[i].y0, s[i].y1), std::max(s[i].x0, s[i].x1),
                         std::max(s[i].y0, s[i].y1), i});
    }
    std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.x0 < b.x0; });
    Share share;
    for (size_t k = 0; k < boxes.size(); ++k) {
        for (size_t m = k + 1; m < boxes.size() && boxes[m].x0 <= boxes[k].x1; ++m) {
            if (boxes[m].y0 <= boxes[k].y1 && boxes[k].y0 <= boxes[m].y1) {
                const size_t i = std::min(boxes[k].i, boxes[m].i);
                const size_t j = std::max(boxes[k].i, boxes[m].i);
                test_pair(s[i], s[j], false, share);
            }
        }
    }
    return share;
}

void print(const std::string& name, const Share& s)
{
    std::printf("%-44s %10llu pairs  undecided %8llu (%.1e)  exact stage %8llu (%.1e)  one sign %8llu (%.1e)\n",
                name.c_str(), static_cast<unsigned long long>(s.pairs), static_cast<unsigned long long>(s.undecided),
                double(s.undecided) / double(s.pairs), static_cast<unsigned long long>(s.exact_stage),
                double(s.exact_stage) / double(s.pairs), static_cast<unsigned long long>(s.one_sign),
                double(s.one_sign) / double(s.pairs));
}

} // namespace

int main()
{
    using namespace vkisect::tools;
    print("map_crossings/100000, box-overlapping pairs", overlapping_pairs(fixed_length_segments(100'000, 1, 0.05f)));
    print("mixed_crossings/100000, box-overlapping pairs", overlapping_pairs(mixed_length_segments(100'000, 2)));
    print("uniform rays x 2000 walls, all pairs",
          all_pairs(uniform_rays(2000, 3), fixed_length_segments(2000, 1, 0.05f), true));
    print("uniform 2000 x 2000, all pairs", all_pairs(uniform_segments(2000, 1), uniform_segments(2000, 2), false));
    print("offset 1e4 2000 x 2000, all pairs", all_pairs(offset_segments(2000, 3), offset_segments(2000, 4), false));
    print("adversarial integer 2000 x 2000, all pairs",
          all_pairs(adversarial_integer_segments(2000, 4), adversarial_integer_segments(2000, 5), false));
    print("adversarial float 2000 x 2000, all pairs",
          all_pairs(adversarial_float_segments(2000, 21), adversarial_float_segments(2000, 22), false));
    return 0;
}
