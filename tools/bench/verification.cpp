#include "verification.hpp"

#include <vkisect/seg2d.hpp>
#include <vkisect/segtri.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace vkisect::bench {
namespace {

float ulp_at(float magnitude)
{
    magnitude = std::max(std::fabs(magnitude), std::numeric_limits<float>::min());
    return std::nextafter(magnitude, std::numeric_limits<float>::infinity()) - magnitude;
}

// Records a difference at reference index `at`, the first one with its detail.
void note_difference(Agreement& agreement, uint64_t at, const std::string& detail)
{
    ++agreement.differing;
    if (!agreement.first_difference || at < *agreement.first_difference) {
        agreement.first_difference = at;
        agreement.first_detail = detail;
    }
}

Agreement nothing_compared_yet(std::string unit, uint64_t reference_size)
{
    Agreement agreement;
    agreement.unit = std::move(unit);
    agreement.compared = reference_size;
    return agreement;
}

bool same_kind(uint32_t x, uint32_t y) { return x == kind_not_reported || y == kind_not_reported || x == y; }

std::string pair_text(uint32_t a, uint32_t b)
{
    char text[32];
    std::snprintf(text, sizeof text, "(%u, %u)", a, b);
    return text;
}

std::string number_text(float x)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", double(x));
    return text;
}

} // namespace

std::string Agreement::summary() const
{
    if (agrees()) {
        return "agree on " + std::to_string(compared) + "/" + std::to_string(compared) + " " + unit;
    }
    std::string text = std::to_string(differing) + " of " + std::to_string(compared) + " " + unit + " differ";
    if (first_difference) {
        text += "; first at " + std::to_string(*first_difference) + " (" + first_detail + ")";
    }
    return text;
}

bool within_ulps(float x, float y, int ulps)
{
    return std::fabs(x - y) <= float(ulps) * ulp_at(std::max(std::fabs(x), std::fabs(y)));
}

Agreement compare_per_element(std::span<const uint32_t> reference, std::span<const uint32_t> result,
                              std::string unit)
{
    Agreement agreement = nothing_compared_yet(std::move(unit), reference.size());
    const size_t common = std::min(reference.size(), result.size());
    for (size_t i = 0; i < common; ++i) {
        if (reference[i] != result[i]) {
            note_difference(agreement, i,
                            "result " + std::to_string(result[i]) + ", reference " + std::to_string(reference[i]));
        }
    }
    if (reference.size() != result.size()) {
        agreement.differing += std::max(reference.size(), result.size()) - common;
        if (!agreement.first_difference) {
            agreement.first_difference = common;
            agreement.first_detail = "result has " + std::to_string(result.size()) + " elements";
        }
    }
    return agreement;
}

Agreement compare_hits(std::span<const PairHit> reference, std::span<const PairHit> result)
{
    Agreement agreement = nothing_compared_yet("hits", reference.size());
    auto before = [](const PairHit& x, const PairHit& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; };
    size_t i = 0;
    size_t j = 0;
    while (i < reference.size() || j < result.size()) {
        if (j == result.size() || (i < reference.size() && before(reference[i], result[j]))) {
            note_difference(agreement, i, "missing " + pair_text(reference[i].a, reference[i].b));
            ++i;
        } else if (i == reference.size() || before(result[j], reference[i])) {
            note_difference(agreement, i, "extra " + pair_text(result[j].a, result[j].b));
            ++j;
        } else {
            const PairHit& want = reference[i];
            const PairHit& got = result[j];
            if (!same_kind(want.kind, got.kind)) {
                note_difference(agreement, i, pair_text(want.a, want.b) + " " +
                                                  std::string(to_string(Kind2D(got.kind))) + ", reference " +
                                                  std::string(to_string(Kind2D(want.kind))));
            } else if (!within_ulps(want.t, got.t, max_ulps) || !within_ulps(want.u, got.u, max_ulps)) {
                note_difference(agreement, i, pair_text(want.a, want.b) + " t, u = " + number_text(got.t) + ", " +
                                                  number_text(got.u) + ", reference " + number_text(want.t) + ", " +
                                                  number_text(want.u));
            }
            ++i;
            ++j;
        }
    }
    return agreement;
}

Agreement compare_closest(std::span<const ClosestHit> reference, std::span<const ClosestHit> result)
{
    Agreement agreement = nothing_compared_yet("segments", reference.size());
    if (reference.size() != result.size()) {
        agreement.differing = std::max(reference.size(), result.size());
        agreement.first_difference = 0;
        agreement.first_detail = "result has " + std::to_string(result.size()) + " segments";
        return agreement;
    }
    auto triangle_text = [](uint32_t t) { return t == no_triangle ? std::string("none") : std::to_string(t); };
    for (size_t i = 0; i < reference.size(); ++i) {
        const ClosestHit& want = reference[i];
        const ClosestHit& got = result[i];
        if (want.triangle != got.triangle) {
            note_difference(agreement, i, "triangle " + triangle_text(got.triangle) + ", reference " +
                                              triangle_text(want.triangle));
        } else if (!same_kind(want.kind, got.kind)) {
            note_difference(agreement, i, std::string(to_string(SegTriKind(got.kind))) + ", reference " +
                                              std::string(to_string(SegTriKind(want.kind))));
        }
    }
    return agreement;
}

} // namespace vkisect::bench
