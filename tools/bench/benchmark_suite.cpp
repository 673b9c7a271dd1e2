#include "benchmark_suite.hpp"

#include "peers.hpp"
#include "scenes.hpp"
#include "scenes3d.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <tuple>

namespace vkisect::bench {
namespace {

// Backends in report order.
const std::vector<std::string> backend_order = {"gpu", "cpu", "loop", "cgal", "embree"};

// The backends that answer `kernel` in this build, in report order.
std::vector<std::string> backends_of(const std::string& kernel)
{
    std::vector<std::string> backends = {"gpu", "cpu", "loop"};
    if (kernel == "seg2d_count" && have_cgal()) {
        backends.push_back("cgal");
    }
    if ((kernel == "segtri_closest" || kernel == "segtri_any") && have_embree()) {
        backends.push_back("embree");
    }
    return backends;
}

bool selected(const SuiteOptions& options, const std::string& name)
{
    return !options.filter || std::regex_search(name, *options.filter);
}

std::string percent(double fraction)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.3g%%", 100.0 * fraction);
    return text;
}

// --- Scenes, and the peers' forms of them (prepared on first use, untimed) ---

struct Scene2D {
    std::vector<Segment2D> a, b;
    std::optional<Seg2DLoopData> loop;

    explicit Scene2D(size_t n) : a(tools::uniform_segments(n, 1, 0.35f)), b(tools::uniform_segments(n, 2, 0.35f)) {}
    Seg2DQuery query() const { return Seg2DQuery::between(a, b); }
    const Seg2DLoopData& loop_data()
    {
        if (!loop) {
            loop = prepare_seg2d(a, b);
        }
        return *loop;
    }
};

struct Scene3D {
    std::vector<Segment3D> segments;
    std::vector<Triangle3D> triangles;
    std::optional<SegTriLoopData> loop;
    std::unique_ptr<EmbreeSegTri> embree_scene;

    explicit Scene3D(size_t n) : segments(tools::uniform_segments3d(n, 1)), triangles(tools::uniform_triangles(n, 2)) {}
    SegTriQuery query() const { return SegTriQuery{segments, triangles, false}; }
    const SegTriLoopData& loop_data()
    {
        if (!loop) {
            loop = prepare_segtri(segments, triangles);
        }
        return *loop;
    }
    const EmbreeSegTri& embree()
    {
        if (!embree_scene) {
            embree_scene = std::make_unique<EmbreeSegTri>(triangles);
        }
        return *embree_scene;
    }
};

// --- Results in comparable form ---

std::vector<PairHit> pair_hits(const std::vector<Hit2D>& hits)
{
    std::vector<PairHit> out;
    out.reserve(hits.size());
    for (const Hit2D& h : hits) {
        out.push_back({h.a, h.b, h.t, h.u, static_cast<uint32_t>(h.kind)});
    }
    return out;
}

std::vector<PairHit> pair_hits(const std::vector<LoopHit2D>& hits)
{
    std::vector<PairHit> out;
    out.reserve(hits.size());
    for (const LoopHit2D& h : hits) {
        out.push_back({h.a, h.b, h.t, h.u, kind_not_reported});
    }
    return out;
}

std::vector<ClosestHit> closest_hits(const std::vector<SegTriHit>& hits, size_t segments)
{
    std::vector<ClosestHit> out(segments);
    for (const SegTriHit& h : hits) {
        out[h.seg] = {h.tri, static_cast<uint32_t>(h.kind), h.r};
    }
    return out;
}

std::vector<ClosestHit> closest_hits(const std::vector<uint32_t>& triangles, const std::vector<float>& r)
{
    std::vector<ClosestHit> out(triangles.size());
    for (size_t i = 0; i < triangles.size(); ++i) {
        out[i] = {triangles[i], kind_not_reported, r[i]};
    }
    return out;
}

std::vector<uint32_t> widened(const std::vector<uint8_t>& flags) { return {flags.begin(), flags.end()}; }

uint64_t total(const std::vector<uint32_t>& values)
{
    uint64_t sum = 0;
    for (uint32_t v : values) {
        sum += v;
    }
    return sum;
}

// --- Running ---

// Runs query(options) on a vkisect backend, timed; device time from its QueryStats.
template <class QueryFn>
auto run_vkisect(Timing& timing, QueryFn&& query)
{
    QueryStats stats;
    QueryOptions options;
    options.stats = &stats;
    auto result = time_query(timing, [&] { return query(options); });
    if (stats.device_timed) {
        timing.device_seconds = stats.device_seconds;
    }
    return result;
}

// One backend's way of running a kernel once: the query timed inside, its
// result brought to the kernel's comparable form outside the timing.
template <class Result>
struct Variant {
    std::string backend;
    std::function<Result(Timing&)> run;
};

// The gpu and cpu variants: query(backend, options) on each of vkisect's
// backends, timed with device time, its result then convert()ed.
template <class Result, class Backend, class QueryFn, class ConvertFn>
std::vector<Variant<Result>> vkisect_variants(Backend& gpu, Backend& cpu, QueryFn query, ConvertFn convert)
{
    auto variant = [&](const char* name, Backend* backend) {
        return Variant<Result>{name, [backend, query, convert](Timing& timing) {
                                   return convert(run_vkisect(
                                       timing, [&](const QueryOptions& options) { return query(*backend, options); }));
                               }};
    };
    return {variant("gpu", &gpu), variant("cpu", &cpu)};
}

// A peer's variant: query(out) fills `out` (timed), then convert(out).
template <class Result, class Out, class QueryFn, class ConvertFn>
Variant<Result> peer_variant(const char* name, QueryFn query, ConvertFn convert)
{
    return {name, [query, convert](Timing& timing) {
                Out out;
                time_query(timing, [&] {
                    query(out);
                    return 0;
                });
                return convert(out);
            }};
}

const auto as_is = [](auto&& result) { return std::forward<decltype(result)>(result); };

// A kernel at one size: its variants (one of them "cpu", the reference) and
// how their results compare.
template <class Result>
struct KernelRun {
    KernelRun(std::string kernel_name, size_t n, bool hits = false)
        : kernel(std::move(kernel_name)), size(n), reports_hits(hits)
    {
    }

    std::string kernel;
    size_t size;
    bool reports_hits;
    std::vector<Variant<Result>> variants;
    std::function<Agreement(const Result& reference, const Result& result)> compare;
    std::function<uint64_t(const Result&)> hit_count;          // hits kernels
    std::function<std::string(const Result&)> describe_scene;  // the reference's hit rate
    std::map<std::string, std::function<std::string()>> notes; // backend -> note (e.g. a build time)
};

std::string scene_text(const char* scene, size_t n, double fraction, const char* of_what)
{
    return std::string(scene) + " scene, N = " + std::to_string(n) + ": " + percent(fraction) + " of " + of_what;
}

std::string build_note(const EmbreeSegTri& embree)
{
    char text[64];
    std::snprintf(text, sizeof text, "BVH build %.3g ms, not timed", 1e3 * embree.build_seconds());
    return text;
}

class SuiteRunner {
public:
    SuiteRunner(Context& context, const SuiteOptions& options, std::FILE* progress)
        : gpu2d_(make_gpu_seg2d(context)), cpu2d_(make_cpu_seg2d()), gpu3d_(make_gpu_segtri(context)),
          cpu3d_(make_cpu_segtri()), options_(options), progress_(progress)
    {
    }

    SuiteResults run()
    {
        for (size_t n : options_.sizes) {
            Scene2D scene2d(n);
            Scene3D scene3d(n);
            run_kernel(seg2d_count(scene2d, n));
            run_kernel(seg2d_hits(scene2d, n));
            run_kernel(segtri_count(scene3d, n));
            run_kernel(segtri_closest(scene3d, n));
            run_kernel(segtri_any(scene3d, n));
        }
        auto rank = [](const BenchmarkRecord& r) {
            auto k = std::find(kernel_names().begin(), kernel_names().end(), r.kernel) - kernel_names().begin();
            auto b = std::find(backend_order.begin(), backend_order.end(), r.backend) - backend_order.begin();
            return std::tuple(k, r.size, b);
        };
        std::stable_sort(results_.records.begin(), results_.records.end(),
                         [&](const BenchmarkRecord& x, const BenchmarkRecord& y) { return rank(x) < rank(y); });
        return std::move(results_);
    }

private:
    using Counts = std::vector<uint32_t>;

    KernelRun<Counts> seg2d_count(Scene2D& scene, size_t n)
    {
        KernelRun<Counts> k("seg2d_count", n);
        k.variants = vkisect_variants<Counts>(
            *gpu2d_, *cpu2d_, [&scene](Seg2DBackend& b, const QueryOptions& o) { return b.count(scene.query(), o); },
            as_is);
        k.variants.push_back(peer_variant<Counts, Counts>(
            "loop", [&scene](Counts& per_a) { loop_seg2d_count(scene.loop_data(), per_a); }, as_is));
        k.variants.push_back(peer_variant<Counts, Counts>(
            "cgal", [&scene](Counts& per_a) { cgal_seg2d_count(scene.a, scene.b, per_a); }, as_is));
        k.compare = [](const Counts& want, const Counts& got) { return compare_per_element(want, got, "A elements"); };
        k.describe_scene = [n](const Counts& counts) {
            return scene_text("2D", n, double(total(counts)) / (double(n) * double(n)), "pairs hit");
        };
        return k;
    }

    KernelRun<std::vector<PairHit>> seg2d_hits(Scene2D& scene, size_t n)
    {
        using Hits = std::vector<PairHit>;
        KernelRun<Hits> k("seg2d_hits", n, true);
        k.variants = vkisect_variants<Hits>(
            *gpu2d_, *cpu2d_, [&scene](Seg2DBackend& b, const QueryOptions& o) { return b.hits(scene.query(), o); },
            [](const std::vector<Hit2D>& hits) { return pair_hits(hits); });
        k.variants.push_back(peer_variant<Hits, std::vector<LoopHit2D>>(
            "loop", [&scene](std::vector<LoopHit2D>& hits) { loop_seg2d_hits(scene.loop_data(), hits); },
            [](const std::vector<LoopHit2D>& hits) { return pair_hits(hits); }));
        k.compare = [](const Hits& want, const Hits& got) { return compare_hits(want, got); };
        k.hit_count = [](const Hits& hits) { return uint64_t(hits.size()); };
        k.describe_scene = [n](const Hits& hits) {
            return scene_text("2D", n, double(hits.size()) / (double(n) * double(n)), "pairs hit");
        };
        return k;
    }

    KernelRun<Counts> segtri_count(Scene3D& scene, size_t n)
    {
        KernelRun<Counts> k("segtri_count", n);
        k.variants = vkisect_variants<Counts>(
            *gpu3d_, *cpu3d_, [&scene](SegTriBackend& b, const QueryOptions& o) { return b.count(scene.query(), o); },
            as_is);
        k.variants.push_back(peer_variant<Counts, Counts>(
            "loop", [&scene](Counts& per_segment) { loop_segtri_count(scene.loop_data(), per_segment); }, as_is));
        k.compare = [](const Counts& want, const Counts& got) { return compare_per_element(want, got, "segments"); };
        k.describe_scene = [n](const Counts& counts) {
            return scene_text("3D", n, double(total(counts)) / (double(n) * double(n)), "pairs hit");
        };
        return k;
    }

    KernelRun<std::vector<ClosestHit>> segtri_closest(Scene3D& scene, size_t n)
    {
        using Closest = std::vector<ClosestHit>;
        // What the peers return: per segment its triangle and r.
        using PeerClosest = std::pair<std::vector<uint32_t>, std::vector<float>>;
        auto from_peer = [](const PeerClosest& c) { return closest_hits(c.first, c.second); };
        KernelRun<Closest> k("segtri_closest", n);
        k.variants = vkisect_variants<Closest>(
            *gpu3d_, *cpu3d_,
            [&scene](SegTriBackend& b, const QueryOptions& o) { return b.closest(scene.query(), o); },
            [n](const std::vector<SegTriHit>& hits) { return closest_hits(hits, n); });
        k.variants.push_back(peer_variant<Closest, PeerClosest>(
            "loop", [&scene](PeerClosest& c) { loop_segtri_closest(scene.loop_data(), c.first, c.second); },
            from_peer));
        k.variants.push_back(peer_variant<Closest, PeerClosest>(
            "embree", [&scene](PeerClosest& c) { scene.embree().closest(scene.segments, c.first, c.second); },
            from_peer));
        k.compare = [](const Closest& want, const Closest& got) { return compare_closest(want, got); };
        k.describe_scene = [n](const Closest& closest) {
            auto hitting = std::count_if(closest.begin(), closest.end(),
                                         [](const ClosestHit& h) { return h.triangle != no_triangle; });
            return scene_text("3D", n, double(hitting) / double(n), "segments hit a triangle");
        };
        k.notes["embree"] = [&scene] { return build_note(scene.embree()); };
        return k;
    }

    KernelRun<Counts> segtri_any(Scene3D& scene, size_t n)
    {
        using Flags = std::vector<uint8_t>;
        KernelRun<Counts> k("segtri_any", n);
        k.variants = vkisect_variants<Counts>(
            *gpu3d_, *cpu3d_, [&scene](SegTriBackend& b, const QueryOptions& o) { return b.any(scene.query(), o); },
            as_is);
        k.variants.push_back(peer_variant<Counts, Flags>(
            "loop", [&scene](Flags& any) { loop_segtri_any(scene.loop_data(), any); }, widened));
        k.variants.push_back(peer_variant<Counts, Flags>(
            "embree", [&scene](Flags& any) { scene.embree().any(scene.segments, any); }, widened));
        k.compare = [](const Counts& want, const Counts& got) { return compare_per_element(want, got, "segments"); };
        k.describe_scene = [n](const Counts& any) {
            return scene_text("3D", n, double(total(any)) / double(n), "segments hit a triangle");
        };
        k.notes["embree"] = [&scene] { return build_note(scene.embree()); };
        return k;
    }

    template <class Result>
    void run_kernel(const KernelRun<Result>& k)
    {
        const std::vector<std::string> available = backends_of(k.kernel);
        std::vector<const Variant<Result>*> chosen;
        const Variant<Result>* reference_variant = nullptr;
        for (const Variant<Result>& v : k.variants) {
            if (v.backend == "cpu") {
                reference_variant = &v;
            }
            if (std::find(available.begin(), available.end(), v.backend) != available.end() &&
                selected(options_, benchmark_name(k.kernel, v.backend, k.size))) {
                chosen.push_back(&v);
            }
        }
        if (chosen.empty()) {
            return;
        }
        // The cpu benchmark first: its first timed run is the reference.
        std::stable_partition(chosen.begin(), chosen.end(),
                              [&](const Variant<Result>* v) { return v == reference_variant; });
        std::optional<Result> reference;
        if (chosen.front() != reference_variant) {
            Timing untimed;
            reference = reference_variant->run(untimed);
            note_scene(k.describe_scene(*reference));
        }

        for (const Variant<Result>* v : chosen) {
            BenchmarkRecord record;
            record.kernel = k.kernel;
            record.backend = v->backend;
            record.size = k.size;
            record.pairs = uint64_t(k.size) * k.size;
            record.reports_hits = k.reports_hits;
            record.must_agree = v->backend == "gpu" || v->backend == "cpu";
            auto check = [&](const Result& result) {
                Agreement agreement = k.compare(*reference, result);
                if (record.agreement.unit.empty() || record.agreement.agrees()) {
                    record.agreement = std::move(agreement);
                }
            };
            // --repeat, or once the first timed run says how long one takes.
            std::optional<size_t> repetitions;
            if (options_.repetitions) {
                repetitions = size_t(*options_.repetitions);
            }
            auto add_repetition = [&](const Timing& timing, const Result& result) {
                record.repetitions.push_back(timing);
                if (k.reports_hits) {
                    record.hits.push_back(k.hit_count(result));
                }
                if (!repetitions) {
                    repetitions = size_t(default_repetitions(timing.wall_seconds));
                }
            };
            if (v == reference_variant) {
                Timing timing;
                reference = v->run(timing);
                note_scene(k.describe_scene(*reference));
                check(*reference);
                add_repetition(timing, *reference);
            } else {
                Timing warm_up;
                check(v->run(warm_up));
            }
            while (!record.failed() && (!repetitions || record.repetitions.size() < *repetitions)) {
                Timing timing;
                Result result = v->run(timing);
                check(result);
                add_repetition(timing, result);
            }
            if (auto note = k.notes.find(v->backend); note != k.notes.end()) {
                record.note = note->second();
            }
            report_progress(record);
            results_.records.push_back(std::move(record));
        }
    }

    void note_scene(const std::string& note)
    {
        if (std::find(results_.scene_notes.begin(), results_.scene_notes.end(), note) == results_.scene_notes.end()) {
            results_.scene_notes.push_back(note);
        }
    }

    void report_progress(const BenchmarkRecord& r)
    {
        if (progress_ == nullptr) {
            return;
        }
        if (r.failed()) {
            std::fprintf(progress_, "vkisect-bench: %s FAILED: %s\n", r.name().c_str(), r.agreement.summary().c_str());
        } else {
            std::fprintf(progress_, "vkisect-bench: %-28s %.3g pairs/s (median of %zu)\n", r.name().c_str(),
                         spread_of(r.wall_pairs_per_second()).median, r.repetitions.size());
        }
        std::fflush(progress_);
    }

    std::unique_ptr<Seg2DBackend> gpu2d_, cpu2d_;
    std::unique_ptr<SegTriBackend> gpu3d_, cpu3d_;
    const SuiteOptions& options_;
    std::FILE* progress_;
    SuiteResults results_;
};

} // namespace

int default_repetitions(double first_timed_seconds)
{
    constexpr double timed_seconds = 1.0;
    constexpr int most = 5;
    return first_timed_seconds * most <= timed_seconds ? most : std::max(1, int(timed_seconds / first_timed_seconds));
}

const std::vector<std::string>& kernel_names()
{
    static const std::vector<std::string> names = {"seg2d_count", "seg2d_hits", "segtri_count", "segtri_closest",
                                                   "segtri_any"};
    return names;
}

std::vector<std::string> benchmark_names(const SuiteOptions& options)
{
    std::vector<std::string> names;
    for (const std::string& kernel : kernel_names()) {
        for (size_t n : options.sizes) {
            for (const std::string& backend : backends_of(kernel)) {
                std::string name = benchmark_name(kernel, backend, n);
                if (selected(options, name)) {
                    names.push_back(std::move(name));
                }
            }
        }
    }
    return names;
}

SuiteResults run_suite(Context& context, const SuiteOptions& options, std::FILE* progress)
{
    return SuiteRunner(context, options, progress).run();
}

} // namespace vkisect::bench
