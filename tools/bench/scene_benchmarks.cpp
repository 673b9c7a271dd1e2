#include "scene_benchmarks.hpp"

#include "peers.hpp"
#include "scenes3d.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <type_traits>

namespace vkisect::bench {
namespace {

double seconds_of(const std::function<void()>& f)
{
    const auto start = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What one segment's answer is, to compare backends: the closest hit's
// triangle (UINT32_MAX for none), or any's 0 or 1.
using Answers = std::vector<uint32_t>;

Answers closest_answers(const std::vector<SegTriHit>& hits, size_t n)
{
    Answers a(n, UINT32_MAX);
    for (const SegTriHit& h : hits) {
        a[h.seg] = h.tri;
    }
    return a;
}

std::string agreement(const Answers& got, const Answers& want)
{
    size_t same = 0;
    for (size_t i = 0; i < want.size(); ++i) {
        same += got[i] == want[i] ? 1 : 0;
    }
    char text[96];
    std::snprintf(text, sizeof text, "%zu of %zu segments agree", same, want.size());
    return text;
}

// Fills row's times from `runs` runs of run(build_seconds, query_seconds):
// the run of least build + query, and the first run's total.
void time_runs(SceneBenchRow& row, int runs, const std::function<void(double&, double&)>& run)
{
    for (int k = 0; k < runs; ++k) {
        double build = 0;
        double query = 0;
        run(build, query);
        if (k == 0) {
            row.first_run_seconds = build + query;
        }
        if (k == 0 || build + query < row.build_seconds + row.query_seconds) {
            row.build_seconds = build;
            row.query_seconds = query;
        }
    }
}

enum class Mode { closest, any, count };

struct Workload {
    std::string name;
    Mode mode;
    std::span<const Segment3D> segments;
};

} // namespace

std::vector<SceneBenchRow> run_scene_benchmarks(Context& context, const SceneBenchOptions& options,
                                                std::FILE* progress)
{
    const std::vector<Triangle3D> sphere = tools::uv_sphere(options.slices, options.stacks, 0.5f, 0.5f, 0.5f, 0.35f);
    const std::vector<Segment3D> segments = tools::sphere_workload_segments(options.segments, 1, 0.5f);
    const std::vector<Segment3D> few = tools::sphere_workload_segments(options.few_segments, 2, 0.5f);
    std::fprintf(progress, "scenes: sphere of %zu triangles, %zu and %zu segments\n", sphere.size(), segments.size(),
                 few.size());
    {
        // The scene kernels' first dispatch compiles them (lavapipe): not timed.
        auto warm = make_gpu_scene(context, tools::uv_sphere(16, 8, 0.5f, 0.5f, 0.5f, 0.35f));
        make_gpu_scene(context, tools::uv_sphere(16, 8, 0.5f, 0.5f, 0.5f, 0.35f), BvhBuilder::device_lbvh);
        warm->closest({few, false});
        warm->any({few, false});
        warm->count({few, false});
    }
    const std::vector<Workload> workloads = {
        {"sphere_closest/" + std::to_string(segments.size()), Mode::closest, segments},
        {"sphere_any/" + std::to_string(segments.size()), Mode::any, segments},
        {"sphere_count/" + std::to_string(segments.size()), Mode::count, segments},
        {"sphere_closest/" + std::to_string(few.size()), Mode::closest, few},
    };
    std::vector<SceneBenchRow> rows;
    for (const Workload& w : workloads) {
        const size_t n = w.segments.size();
        Answers reference;
        std::vector<SegTriHit> cpu_closest;
        std::vector<uint32_t> cpu_flags; // any or count
        for (const char* backend : {"cpu", "gpu", "gpu-lbvh"}) {
            SceneBenchRow row{w.name, backend, 0, 0, 0, "", false};
            std::vector<SegTriHit> closest;
            std::vector<uint32_t> flags;
            time_runs(row, options.runs, [&](double& build_seconds, double& query_seconds) {
                std::unique_ptr<SegTriScene> scene;
                build_seconds = seconds_of([&] {
                    if (std::strcmp(backend, "gpu-lbvh") == 0) {
                        scene = make_gpu_scene(context, sphere, BvhBuilder::device_lbvh);
                    } else {
                        scene =
                            std::strcmp(backend, "gpu") == 0 ? make_gpu_scene(context, sphere) : make_cpu_scene(sphere);
                    }
                });
                closest.clear();
                flags.clear();
                query_seconds = seconds_of([&] {
                    if (w.mode == Mode::closest) {
                        closest = scene->closest({w.segments, false});
                    } else if (w.mode == Mode::any) {
                        flags = scene->any({w.segments, false});
                    } else {
                        flags = scene->count({w.segments, false});
                    }
                });
            });
            if (std::strcmp(backend, "cpu") == 0) {
                cpu_closest = closest;
                cpu_flags = flags;
                reference = w.mode == Mode::closest ? closest_answers(closest, n) : flags;
                row.agreement = "reference";
            } else {
                bool same = w.mode == Mode::closest ? closest.size() == cpu_closest.size() &&
                                                          std::memcmp(closest.data(), cpu_closest.data(),
                                                                      closest.size() * sizeof(SegTriHit)) == 0
                                                    : flags == cpu_flags;
                row.agreement = same ? "identical to cpu" : "DIFFERS from cpu";
                row.failed = !same;
            }
            rows.push_back(row);
            std::fprintf(progress, "  %s/%s: build %.3f s, query %.3f s (first run %.3f s)\n", w.name.c_str(), backend,
                         row.build_seconds, row.query_seconds, row.first_run_seconds);
        }
        if (w.mode == Mode::count) {
            continue; // Embree and CGAL's peers answer closest and any
        }
        // A peer: its build, then closest (the triangle per segment) or any.
        auto run_peer = [&](const char* name, auto build) {
            SceneBenchRow row{w.name, name, 0, 0, 0, "", false};
            Answers got;
            std::vector<float> r;
            std::vector<uint8_t> any;
            time_runs(row, options.runs, [&](double& build_seconds, double& query_seconds) {
                std::optional<decltype(build())> peer;
                build_seconds = seconds_of([&] { peer.emplace(build()); });
                query_seconds = seconds_of([&] {
                    if (w.mode == Mode::closest) {
                        if constexpr (std::is_same_v<decltype(build()), EmbreeSegTri>) {
                            peer->closest(w.segments, got, r);
                        } else {
                            peer->closest(w.segments, got);
                        }
                    } else {
                        peer->any(w.segments, any);
                    }
                });
            });
            if (w.mode != Mode::closest) {
                got.assign(any.begin(), any.end());
            }
            row.agreement = agreement(got, reference);
            rows.push_back(row);
            std::fprintf(progress, "  %s/%s: build %.3f s, query %.3f s (first run %.3f s)\n", w.name.c_str(), name,
                         row.build_seconds, row.query_seconds, row.first_run_seconds);
        };
        if (have_embree()) {
            run_peer("embree", [&] { return EmbreeSegTri(sphere); });
        }
        if (have_cgal() && options.cgal) {
            run_peer("cgal", [&] { return CgalAabbSegTri(sphere); });
        }
    }
    // Refit: the sphere deformed (each vertex moved by a smooth function of
    // its position), the scenes refit (build column) then queried for the
    // closest hits; Embree builds the deformed mesh anew.
    std::vector<Triangle3D> moved = sphere;
    for (Triangle3D& t : moved) {
        float* f = &t.x0;
        for (int k = 0; k < 3; ++k) {
            float& x = f[3 * k];
            float& y = f[3 * k + 1];
            float& z = f[3 * k + 2];
            const float dx = 0.05f * std::sin(9 * y), dy = 0.05f * std::cos(7 * z), dz = 0.05f * std::sin(5 * x);
            x += dx;
            y += dy;
            z += dz;
        }
    }
    const std::string refit_name = "sphere_refit_closest/" + std::to_string(segments.size());
    std::vector<SegTriHit> cpu_closest;
    Answers reference;
    for (const char* backend : {"cpu", "gpu"}) {
        const bool gpu = std::strcmp(backend, "gpu") == 0;
        SceneBenchRow row{refit_name, backend, 0, 0, 0, "", false};
        std::vector<SegTriHit> closest;
        time_runs(row, options.runs, [&](double& build_seconds, double& query_seconds) {
            std::unique_ptr<SegTriScene> scene = gpu ? make_gpu_scene(context, sphere) : make_cpu_scene(sphere);
            build_seconds = seconds_of([&] { scene->refit(moved); });
            query_seconds = seconds_of([&] { closest = scene->closest({segments, false}); });
        });
        if (!gpu) {
            cpu_closest = closest;
            reference = closest_answers(closest, segments.size());
            row.agreement = "reference (refit on the host)";
        } else {
            const bool same = closest.size() == cpu_closest.size() &&
                              std::memcmp(closest.data(), cpu_closest.data(), closest.size() * sizeof(SegTriHit)) == 0;
            row.agreement = same ? "identical to cpu (refit on the host)" : "DIFFERS from cpu";
            row.failed = !same;
        }
        rows.push_back(row);
        std::fprintf(progress, "  %s/%s: refit %.3f s, query %.3f s (first run %.3f s)\n", refit_name.c_str(), backend,
                     row.build_seconds, row.query_seconds, row.first_run_seconds);
    }
    if (have_embree()) {
        SceneBenchRow row{refit_name, "embree", 0, 0, 0, "", false};
        Answers got;
        std::vector<float> r;
        time_runs(row, options.runs, [&](double& build_seconds, double& query_seconds) {
            std::optional<EmbreeSegTri> embree;
            build_seconds = seconds_of([&] { embree.emplace(moved); });
            query_seconds = seconds_of([&] { embree->closest(segments, got, r); });
        });
        row.agreement = agreement(got, reference) + " (built anew)";
        rows.push_back(row);
    }
    return rows;
}

void print_scene_table(std::FILE* out, const std::vector<SceneBenchRow>& rows)
{
    std::fprintf(out, "\n%-30s %-8s %10s %10s %10s %10s %12s  %s\n", "scene benchmark", "backend", "build s", "query s",
                 "total s", "/ gpu", "first run s", "results");
    for (const SceneBenchRow& r : rows) {
        double gpu_total = 0;
        for (const SceneBenchRow& g : rows) {
            if (g.benchmark == r.benchmark && g.backend == "gpu") {
                gpu_total = g.build_seconds + g.query_seconds;
            }
        }
        const double total = r.build_seconds + r.query_seconds;
        std::fprintf(out, "%-30s %-8s %10.3f %10.3f %10.3f %10.2f %12.3f  %s\n", r.benchmark.c_str(), r.backend.c_str(),
                     r.build_seconds, r.query_seconds, total, gpu_total > 0 ? total / gpu_total : 0.0,
                     r.first_run_seconds, r.agreement.c_str());
    }
}

} // namespace vkisect::bench
