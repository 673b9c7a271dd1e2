// The 2D test sets shared by the GPU and broad-phase suites: random,
// clustered, offset, the adversarial integer lattice, rays, few A against
// many B.
#pragma once

#include "scenes.hpp"

#include <vkisect/seg2d.hpp>

#include <vector>

namespace vkisect::test {

struct Set {
    const char* name;
    std::vector<Segment2D> a;
    std::vector<Segment2D> b; // empty: within(a)
    bool rays;
};

inline std::vector<Set> float_and_integer_sets()
{
    std::vector<Set> sets;
    sets.push_back({"uniform", tools::uniform_segments(2000, 1), {}, false});
    sets.push_back({"clustered", tools::clustered_segments(1500, 2), {}, false});
    sets.push_back({"offset 1e4, short", tools::offset_segments(2000, 3), {}, false});
    sets.push_back({"adversarial integer", tools::adversarial_integer_segments(3000, 4), {}, false});
    sets.push_back({"uniform A x B", tools::uniform_segments(1000, 5, 0.3f), tools::uniform_segments(1500, 6), false});
    sets.push_back({"integer rays x segments", tools::adversarial_integer_segments(700, 7),
                    tools::adversarial_integer_segments(2000, 8), true});
    sets.push_back({"uniform rays x segments", tools::uniform_segments(500, 9), tools::uniform_segments(1500, 10), true});
    // Few A, many B: the count kernel spreads B over 11 workgroup rows of
    // 546 (the last 540) and adds their counts atomically.
    sets.push_back({"few A x many B", tools::uniform_segments(50, 11, 0.5f), tools::uniform_segments(6000, 12), false});
    return sets;
}

inline Seg2DQuery query_of(const Set& s)
{
    return s.b.empty() ? Seg2DQuery::within(s.a, s.rays) : Seg2DQuery::between(s.a, s.b, s.rays);
}

} // namespace vkisect::test
