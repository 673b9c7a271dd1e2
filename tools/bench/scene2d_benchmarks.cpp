#include "scene2d_benchmarks.hpp"

#include "peers.hpp"
#include "scenes.hpp"

#include <chrono>
#include <algorithm>
#include <cstring>
#include <functional>
#include <optional>
#include <span>

namespace vkisect::bench {
namespace {

double seconds_of(const std::function<void()>& f)
{
    const auto start = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// 8594544 as "8,594,544".
std::string grouped(uint64_t n)
{
    std::string digits = std::to_string(n), out;
    for (size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) {
            out += ',';
        }
        out += digits[i];
    }
    return out;
}

// The (a, b) of every record, in the records' (a, b) order.
std::vector<SegmentPair> pairs_of(const std::vector<Hit2D>& hits)
{
    std::vector<SegmentPair> pairs;
    pairs.reserve(hits.size());
    for (const Hit2D& h : hits) {
        pairs.emplace_back(h.a, h.b);
    }
    return pairs;
}

// How a peer's pairs (sorted) match vkisect's (sorted): the shared ones,
// and those only one side has.
std::string pair_agreement(const std::vector<SegmentPair>& got, const std::vector<SegmentPair>& want,
                           const std::string& peer)
{
    size_t i = 0, j = 0, same = 0;
    while (i < got.size() && j < want.size()) {
        if (got[i] == want[j]) {
            ++same, ++i, ++j;
        } else if (got[i] < want[j]) {
            ++i;
        } else {
            ++j;
        }
    }
    std::string text = grouped(same) + " of vkisect's " + grouped(want.size()) + " pairs";
    if (same != want.size()) {
        text += ", " + grouped(want.size() - same) + " only in vkisect";
    }
    if (same != got.size()) {
        text += ", " + grouped(got.size() - same) + " only in " + peer;
    }
    return text;
}

// The GPU backend's hits against the CPU backend's: the same (a, b, kind) in
// every record is required (else `failed`); records that also have the same
// bits in every field are counted.
std::string compare_hits(const std::vector<Hit2D>& got, const std::vector<Hit2D>& want, bool& failed)
{
    if (got.size() != want.size()) {
        failed = true;
        return "DIFFERS from cpu: " + grouped(got.size()) + " records, cpu " + grouped(want.size());
    }
    size_t bitwise = 0;
    for (size_t i = 0; i < got.size(); ++i) {
        if (got[i].a != want[i].a || got[i].b != want[i].b || got[i].kind != want[i].kind) {
            failed = true;
            return "DIFFERS from cpu at record " + grouped(i);
        }
        bitwise += std::memcmp(&got[i], &want[i], sizeof(Hit2D)) == 0 ? 1 : 0;
    }
    failed = false;
    if (bitwise == got.size()) {
        return "identical to cpu";
    }
    return "same (a, b, kind) as cpu; " + grouped(got.size() - bitwise) + " records differ in t, u, x or y";
}

std::string compare_closest(const std::vector<Hit2D>& got, const std::vector<Hit2D>& want, bool& failed)
{
    failed = got.size() != want.size() || std::memcmp(got.data(), want.data(), got.size() * sizeof(Hit2D)) != 0;
    return failed ? "DIFFERS from cpu" : "identical to cpu";
}

Scene2DBenchRow row_of(const std::string& benchmark, const std::string& backend)
{
    Scene2DBenchRow row;
    row.benchmark = benchmark;
    row.backend = backend;
    return row;
}

const char* accel_label(Accel accel)
{
    switch (accel) {
    case Accel::automatic: return "gpu";
    case Accel::bvh: return "gpu bvh";
    case Accel::all_pairs: return "gpu all pairs";
    }
    return "gpu";
}

class Runner {
public:
    Runner(Context& context, const Scene2DBenchOptions& options, std::FILE* progress)
        : options_(options), progress_(progress), gpu_(make_gpu_seg2d(context)), cpu_(make_cpu_seg2d())
    {
    }

    std::vector<Scene2DBenchRow> rows;
    std::vector<std::string> notes;

    // The 2D kernels' first dispatches compile them (lavapipe): not timed.
    void warm_up()
    {
        const std::vector<Segment2D> few = tools::fixed_length_segments(2000, 9, 0.05f);
        const std::vector<Segment2D> rays = tools::uniform_rays(200, 10);
        for (Precision precision : {Precision::exact, Precision::float32}) {
            for (Accel accel : {Accel::bvh, Accel::all_pairs}) {
                QueryOptions o;
                o.accel = accel;
                o.precision = precision;
                gpu_->hits(Seg2DQuery::within(few), o);
                gpu_->closest(Seg2DQuery::between(rays, few, true), o);
            }
        }
    }

    // Which peers a crossings benchmark runs (each also as the options allow).
    struct Peers {
        bool loop, cgal, geos;
    };

    // Every hit of within(segments): the CPU backend (the reference), the GPU
    // backend with each of `accels` (the first of them also as the backend's
    // first query of that size, when `first_query`), then the peers.
    void crossings(const std::string& set, std::span<const Segment2D> segments, const std::vector<Accel>& accels,
                   bool first_query, Peers peers)
    {
        const std::string name = set + "/" + std::to_string(segments.size());
        const Seg2DQuery query = Seg2DQuery::within(segments);
        std::vector<Hit2D> reference;
        {
            Scene2DBenchRow row = row_of(name, "cpu");
            row.query_seconds = seconds_of([&] { reference = cpu_->hits(query); });
            row.results = reference.size();
            row.agreement = "reference";
            add(row);
        }
        for (size_t k = 0; k < accels.size(); ++k) {
            for (int pass = (k == 0 && first_query) ? 0 : 1; pass < 2; ++pass) {
                QueryOptions o;
                o.accel = accels[k];
                QueryStats stats;
                o.stats = &stats;
                std::vector<Hit2D> hits;
                const std::string backend = std::string(accel_label(accels[k])) + (pass == 0 ? ", 1st query" : "");
                Scene2DBenchRow row = row_of(name, backend);
                row.query_seconds = seconds_of([&] { hits = gpu_->hits(query, o); });
                row.device_seconds = stats.device_timed ? stats.device_seconds : -1;
                row.results = hits.size();
                row.agreement = compare_hits(hits, reference, row.failed);
                add(row);
            }
        }
        // Exact precision's cost: the float-precision queries beside the
        // exact ones above (their hits may differ from the exact reference
        // where float32 misjudges a pair).
        {
            QueryOptions o;
            o.precision = Precision::float32;
            std::vector<Hit2D> hits;
            bool differs = false; // not a failure: float precision is not exact
            Scene2DBenchRow cpu_row = row_of(name, "cpu, float precision");
            cpu_row.query_seconds = seconds_of([&] { hits = cpu_->hits(query, o); });
            cpu_row.results = hits.size();
            cpu_row.agreement = compare_hits(hits, reference, differs);
            add(cpu_row);
            // A second query, as the exact "gpu" row is (the first of a
            // size pays for allocations the second reuses), each with the
            // memory of the previous result freed, as the exact rows have
            // it: memory the machine never touched costs up to 20 times
            // more to fault in (BENCHMARKS.md, "Huge pages from end to end").
            hits = {};
            hits = gpu_->hits(query, o);
            hits = {};
            QueryStats stats;
            o.stats = &stats;
            Scene2DBenchRow row = row_of(name, "gpu, float precision");
            row.query_seconds = seconds_of([&] { hits = gpu_->hits(query, o); });
            row.device_seconds = stats.device_timed ? stats.device_seconds : -1;
            row.results = hits.size();
            row.agreement = compare_hits(hits, reference, differs);
            add(row);
        }
        const std::vector<SegmentPair> want = pairs_of(reference);
        reference = {};

        if (peers.loop && options_.loop) {
            // All pairs of A x A: both orders of every pair i != j, twice the
            // pairs within() tests; its pairs i < j are compared.
            Scene2DBenchRow row = row_of(name, "loop");
            std::optional<Seg2DLoopData> data;
            row.build_seconds = seconds_of([&] { data.emplace(prepare_seg2d(segments, segments)); });
            std::vector<LoopHit2D> hits;
            row.query_seconds = seconds_of([&] { loop_seg2d_hits(*data, hits); });
            std::vector<SegmentPair> got;
            for (const LoopHit2D& h : hits) {
                if (h.a < h.b) {
                    got.emplace_back(h.a, h.b);
                }
            }
            row.results = got.size();
            row.agreement = pair_agreement(got, want, "loop") + " (A x A: " + grouped(hits.size()) + " ordered pairs)";
            add(row);
        }
        if (peers.cgal && options_.cgal && have_cgal()) {
            Scene2DBenchRow row = row_of(name, "cgal box");
            std::vector<SegmentPair> got;
            const PeerSeconds s = cgal_seg2d_self_pairs(segments, got);
            row.build_seconds = s.build;
            row.query_seconds = s.query;
            row.results = got.size();
            row.agreement = pair_agreement(got, want, "cgal");
            add(row);

            Scene2DBenchRow sweep = row_of(name, "cgal sweep");
            uint64_t points = 0;
            size_t skipped = 0;
            const PeerSeconds t = cgal_seg2d_sweep_points(segments, points, skipped);
            sweep.build_seconds = t.build;
            sweep.query_seconds = t.query;
            sweep.results = points;
            sweep.agreement = grouped(points) + " intersection points (vkisect: " + grouped(want.size()) + " pairs)";
            if (skipped > 0) {
                sweep.agreement += "; " + grouped(skipped) + " zero-length segments left out";
            }
            add(sweep);
        }
        if (peers.geos && options_.geos && have_geos()) {
            Scene2DBenchRow row = row_of(name, "geos");
            const GeosNoding noding = geos_node(segments);
            row.build_seconds = noding.seconds.build;
            row.query_seconds = noding.seconds.query;
            row.results = (noding.output_lines - std::min(noding.output_lines, noding.input_lines)) / 2;
            row.agreement = "noded linework: " + grouped(noding.output_lines) + " lines from " +
                            grouped(noding.input_lines) + "; (lines out - lines in) / 2 = " + grouped(row.results) +
                            " (vkisect: " + grouped(want.size()) + " pairs)";
            add(row);
        }
    }

    // closest() of rays against walls: the CPU backend (the reference), the
    // GPU backend, then (with `cgal`) CGAL's AABB tree.
    void rays_closest(const std::string& name, std::span<const Segment2D> rays, std::span<const Segment2D> walls,
                      bool cgal)
    {
        const Seg2DQuery query = Seg2DQuery::between(rays, walls, true);
        std::vector<Hit2D> reference;
        {
            Scene2DBenchRow row = row_of(name, "cpu");
            row.query_seconds = seconds_of([&] { reference = cpu_->closest(query); });
            row.results = reference.size();
            row.agreement = "reference";
            add(row);
        }
        {
            QueryOptions o;
            QueryStats stats;
            o.stats = &stats;
            std::vector<Hit2D> closest;
            Scene2DBenchRow row = row_of(name, "gpu");
            row.query_seconds = seconds_of([&] { closest = gpu_->closest(query, o); });
            row.device_seconds = stats.device_timed ? stats.device_seconds : -1;
            row.results = closest.size();
            row.agreement = compare_closest(closest, reference, row.failed);
            add(row);
            o.precision = Precision::float32;
            bool differs = false; // not a failure: float precision is not exact
            Scene2DBenchRow float_row = row_of(name, "gpu, float precision");
            float_row.query_seconds = seconds_of([&] { closest = gpu_->closest(query, o); });
            float_row.device_seconds = stats.device_timed ? stats.device_seconds : -1;
            float_row.results = closest.size();
            float_row.agreement = compare_closest(closest, reference, differs);
            add(float_row);
        }
        if (cgal) {
            Scene2DBenchRow row = row_of(name, "cgal aabb");
            std::optional<CgalAabbWalls2D> tree;
            row.build_seconds = seconds_of([&] { tree.emplace(walls); });
            std::vector<uint32_t> got;
            row.query_seconds = seconds_of([&] { tree->closest_rays(rays, got); });
            std::vector<uint32_t> want(rays.size(), UINT32_MAX);
            for (const Hit2D& h : reference) {
                want[h.a] = h.b;
            }
            size_t same = 0, hit = 0;
            for (size_t i = 0; i < rays.size(); ++i) {
                same += got[i] == want[i] ? 1 : 0;
                hit += got[i] != UINT32_MAX ? 1 : 0;
            }
            row.results = hit;
            row.agreement = grouped(same) + " of " + grouped(rays.size()) + " rays meet the same wall first";
            add(row);
        }
    }

private:
    void add(const Scene2DBenchRow& row)
    {
        rows.push_back(row);
        std::fprintf(progress_, "  %s/%s: build %.3f s, query %.3f s, %s results: %s\n", row.benchmark.c_str(),
                     row.backend.c_str(), row.build_seconds, row.query_seconds, grouped(row.results).c_str(),
                     row.agreement.c_str());
        std::fflush(progress_);
    }

    const Scene2DBenchOptions& options_;
    std::FILE* progress_;
    std::unique_ptr<Seg2DBackend> gpu_;
    std::unique_ptr<Seg2DBackend> cpu_;
};

} // namespace

Scene2DBenchResults run_scene2d_benchmarks(Context& context, const Scene2DBenchOptions& options,
                                           std::FILE* progress)
{
    Runner run(context, options, progress);
    run.warm_up();

    // GEOS nodes the whole set, or (geos_segments below its size) its first
    // geos_segments segments, as a benchmark of their own.
    auto crossings_with_peers = [&](const std::string& set, const std::vector<Segment2D>& segments,
                                    const std::vector<Accel>& accels, bool first_query) {
        const bool geos_whole = options.geos_segments >= segments.size();
        run.crossings(set, segments, accels, first_query, {true, true, geos_whole});
        if (!geos_whole && options.geos && have_geos()) {
            const std::span<const Segment2D> first(segments.data(), options.geos_segments);
            std::fprintf(progress, "scenes 2d: the first %zu of them, with GEOS\n", first.size());
            run.crossings(set, first, {Accel::automatic}, false, {false, false, true});
        }
    };

    const std::vector<Segment2D> map = tools::fixed_length_segments(options.map_segments, 1, 0.05f);
    std::fprintf(progress, "scenes 2d: map of %zu segments of length 0.05\n", map.size());
    std::vector<Accel> accels = {Accel::automatic, Accel::bvh};
    if (options.gpu_all_pairs) {
        accels.push_back(Accel::all_pairs);
    }
    const std::string map_name = "map_crossings/" + std::to_string(map.size());
    crossings_with_peers("map_crossings", map, accels, true);
    for (const Scene2DBenchRow& r : run.rows) {
        // The target is for the 100,000-segment map.
        if (map.size() == 100'000 && r.benchmark == map_name && r.backend == "gpu") {
            char text[160];
            std::snprintf(text, sizeof text, "%s on the GPU backend: %.3f s against the target of 0.5 s (%.2f x the "
                          "target)", map_name.c_str(), r.query_seconds, r.query_seconds / 0.5);
            run.notes.push_back(text);
        }
    }

    const std::vector<Segment2D> mixed = tools::mixed_length_segments(options.map_segments, 2);
    std::fprintf(progress, "scenes 2d: %zu segments of mixed lengths\n", mixed.size());
    crossings_with_peers("mixed_crossings", mixed, {Accel::automatic}, false);

    const std::vector<Segment2D> rays = tools::uniform_rays(options.rays, 3);
    const std::vector<Segment2D> walls = tools::fixed_length_segments(options.walls, 1, 0.05f);
    std::fprintf(progress, "scenes 2d: %zu rays against %zu walls (the map's generator and seed)\n", rays.size(),
                 walls.size());
    const bool cgal_rays = options.cgal && have_cgal();
    run.rays_closest("rays_walls_closest/" + std::to_string(rays.size()), rays, walls,
                     cgal_rays && rays.size() <= options.cgal_rays);
    if (cgal_rays && rays.size() > options.cgal_rays) {
        // CGAL's tree tests some 400 triangles per ray here (its leaves hold
        // one, and the walls' boxes overlap): it answers the first rays only,
        // and the vkisect backends answer them again.
        const std::span<const Segment2D> first(rays.data(), std::min(rays.size(), options.cgal_rays));
        std::fprintf(progress, "scenes 2d: the first %zu rays, with CGAL\n", first.size());
        run.rays_closest("rays_walls_closest/" + std::to_string(first.size()), first, walls, true);
    }
    run.notes.push_back("rays_walls_closest: no plain loop (the loops answer segments, not rays; all pairs would be " +
                        grouped(static_cast<uint64_t>(rays.size()) * walls.size()) +
                        " tests); no GEOS row (GEOS casts no rays: its STRtree answers envelope and nearest-distance "
                        "queries)");
    return {std::move(run.rows), std::move(run.notes)};
}

void print_scene2d_table(std::FILE* out, const Scene2DBenchResults& results)
{
    std::fprintf(out, "\n%-28s %-20s %9s %9s %9s %9s %8s %12s  %s\n", "2d scene benchmark", "backend", "build s",
                 "query s", "total s", "device s", "/ gpu", "results", "agreement");
    for (const Scene2DBenchRow& r : results.rows) {
        double gpu_total = 0;
        for (const Scene2DBenchRow& g : results.rows) {
            if (g.benchmark == r.benchmark && g.backend == "gpu") {
                gpu_total = g.build_seconds + g.query_seconds;
            }
        }
        const double total = r.build_seconds + r.query_seconds;
        char device[32] = "-";
        if (r.device_seconds >= 0) {
            std::snprintf(device, sizeof device, "%.3f", r.device_seconds);
        }
        std::fprintf(out, "%-28s %-20s %9.3f %9.3f %9.3f %9s %8.2f %12s  %s\n", r.benchmark.c_str(),
                     r.backend.c_str(), r.build_seconds, r.query_seconds, total, device,
                     gpu_total > 0 ? total / gpu_total : 0.0, grouped(r.results).c_str(), r.agreement.c_str());
    }
    for (const std::string& note : results.notes) {
        std::fprintf(out, "note: %s\n", note.c_str());
    }
}

} // namespace vkisect::bench
