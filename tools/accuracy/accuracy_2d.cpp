// vkisect-accuracy --2d: the 2D kinds of both precisions (QueryOptions::
// precision) against CGAL's exact kernel (tools/common/exact_oracle_2d.hpp),
// every pair of each set, on the GPU and CPU backends.
#include "accuracy_2d.hpp"

#include "exact_oracle_2d.hpp"
#include "scenes.hpp"

#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace vkisect::tools::accuracy {
namespace {

struct Set2D {
    std::string name;
    std::vector<Segment2D> a;
    std::vector<Segment2D> b; // empty: within(a)
    bool rays;
};

enum Diff2D : size_t { agree, false_miss, false_hit, wrong_hit_kind, wrong_miss_kind, touch_as_cross, diff2d_count };

Seg2DQuery query_of(const Set2D& s)
{
    return s.b.empty() ? Seg2DQuery::within(s.a, s.rays) : Seg2DQuery::between(s.a, s.b, s.rays);
}

std::array<uint64_t, diff2d_count> compare(const std::vector<Kind2D>& exact, const std::vector<Kind2D>& got)
{
    std::array<uint64_t, diff2d_count> n{};
    for (size_t k = 0; k < exact.size(); ++k) {
        const bool e = is_hit(exact[k]);
        const bool g = is_hit(got[k]);
        Diff2D d = agree;
        if (exact[k] != got[k]) {
            d = e && !g ? false_miss : (!e && g ? false_hit : (e ? wrong_hit_kind : wrong_miss_kind));
        }
        n[d] += 1;
        n[touch_as_cross] += exact[k] == Kind2D::touch && got[k] == Kind2D::cross ? 1 : 0;
    }
    return n;
}

} // namespace

int run_2d(Context* context, bool cpu, uint64_t seed)
{
    std::vector<Set2D> sets;
    sets.push_back({"adversarial float, within 2000", adversarial_float_segments(2000, seed), {}, false});
    sets.push_back({"adversarial float, 1000 x 2000", adversarial_float_segments(1000, seed + 1),
                    adversarial_float_segments(2000, seed + 2), false});
    sets.push_back({"adversarial float rays, 1000 x 2000", adversarial_float_segments(1000, seed + 3),
                    adversarial_float_segments(2000, seed + 4), true});
    sets.push_back({"adversarial integer, within 2000", adversarial_integer_segments(2000, seed), {}, false});
    sets.push_back({"offset 1e4, within 2000", offset_segments(2000, seed), {}, false});
    sets.push_back({"uniform, within 2000", uniform_segments(2000, seed), {}, false});

    std::printf("\n2D: kinds of every pair against CGAL's exact kernel (Epeck) on the same float32 coordinates\n");
    std::printf("%-38s %10s %8s %-9s %-4s %10s %9s %9s %9s %14s\n", "set", "pairs", "meet", "precision", "on",
                "false miss", "false hit", "hit kind", "miss kind", "touch as cross");
    std::unique_ptr<Seg2DBackend> gpu = context ? make_gpu_seg2d(*context) : nullptr;
    std::unique_ptr<Seg2DBackend> cpu_backend = cpu ? make_cpu_seg2d() : nullptr;
    uint64_t exact_wrong = 0;
    for (const Set2D& set : sets) {
        std::fprintf(stderr, "vkisect-accuracy --2d: %s\n", set.name.c_str());
        const Seg2DQuery q = query_of(set);
        std::vector<Kind2D> oracle;
        oracle.reserve(q.pair_count());
        const std::vector<Segment2D>& b = set.b.empty() ? set.a : set.b;
        uint64_t meet = 0;
        for (size_t i = 0; i < set.a.size(); ++i) {
            for (size_t j = set.b.empty() ? i + 1 : 0; j < b.size(); ++j) {
                oracle.push_back(exact_oracle_2d(set.a[i], b[j], set.rays).kind);
                meet += is_hit(oracle.back()) ? 1 : 0;
            }
        }
        for (Precision p : {Precision::exact, Precision::float32}) {
            QueryOptions o;
            o.precision = p;
            o.accel = Accel::all_pairs;
            for (Seg2DBackend* backend : {gpu.get(), cpu_backend.get()}) {
                if (backend == nullptr) {
                    continue;
                }
                const std::array<uint64_t, diff2d_count> n = compare(oracle, backend->pairs(q, o));
                if (p == Precision::exact) {
                    exact_wrong += q.pair_count() - n[agree];
                }
                std::printf("%-38s %10llu %8llu %-9s %-4s %10llu %9llu %9llu %9llu %14llu\n", set.name.c_str(),
                            static_cast<unsigned long long>(q.pair_count()), static_cast<unsigned long long>(meet),
                            p == Precision::exact ? "exact" : "float", std::string(backend->name()).c_str(),
                            static_cast<unsigned long long>(n[false_miss]),
                            static_cast<unsigned long long>(n[false_hit]),
                            static_cast<unsigned long long>(n[wrong_hit_kind]),
                            static_cast<unsigned long long>(n[wrong_miss_kind]),
                            static_cast<unsigned long long>(n[touch_as_cross]));
                std::fflush(stdout);
            }
        }
    }
    std::printf("exact precision: %llu pairs differ from the exact kernel\n",
                static_cast<unsigned long long>(exact_wrong));
    return exact_wrong == 0 ? 0 : 1;
}

} // namespace vkisect::tools::accuracy
