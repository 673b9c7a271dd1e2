// vkisect-accuracy: how often the float 3D segment x triangle method
// (Sunday's parametric plane coordinates, shaders/common/segtri.glsl, in
// float precision; --precision exact measures exact precision instead)
// disagrees with the exact integer oracle (tools/common/exact_segtri.hpp).
//
//   vkisect-accuracy [--backend gpu|cpu|both] [--cells N] [--segments N] [--seed S] [--precision float|exact]
//                    [--device NAME] [--validation]
//   vkisect-accuracy --2d [--backend gpu|cpu|both] [--seed S] [--device NAME] [--validation]
//
// A. The adversarial lattice scene, as segments and as rays: the pairs whose
//    float kind or feature differs from the exact one, by category, and the
//    confusion table exact kind x float kind.
// B. The closed lattice cube and segments aimed exactly at its vertices and
//    edge points: the segments that find no triangle (leaks), the pairs that
//    differ from the oracle, by target class.
// --2d instead: the 2D kinds of both precisions against CGAL's exact kernel
//    (accuracy_2d.cpp; exit status 1 if exact precision gets a pair wrong).
//
// Prints a plain text report on stdout, progress on stderr. Exit status 0 on
// success, 1 on an error (or if the oracle finds an aimed segment that meets
// no triangle, or with --precision exact if a pair differs from the oracle
// or a segment leaks), CLI11's non-zero code on bad usage.
#include "accuracy_2d.hpp"
#include "command_line.hpp"
#include "exact_segtri.hpp"
#include "scenes3d.hpp"

#include <vkisect/vkisect.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace vkisect;

struct Options {
    std::string backend = "both";
    int cells = 8;
    size_t segments = 20000;
    uint64_t seed = 1;
    std::string device;
    bool validation = false;
    bool two_d = false;
    std::string precision = "float"; // the 3D runs: float (the method measured here) or exact
};

Precision precision_of(const Options& o) { return o.precision == "exact" ? Precision::exact : Precision::float32; }

// Memory per pair: 8 bytes for the oracle's answer, 8 per backend (kind and feature).
constexpr uint64_t max_pairs = 100'000'000;

constexpr size_t kind_count = static_cast<size_t>(SegTriKind::degenerate) + 1;

// How a float answer differs from the exact one.
enum Diff : size_t {
    same = 0,
    false_miss,      // exact hit, float miss
    false_hit,       // exact miss, float hit
    wrong_hit_kind,  // both hits, different kinds
    wrong_feature,   // same kind edge or vertex, different index
    wrong_miss_kind, // both misses, different kinds
    diff_count,
};

constexpr std::array<const char*, diff_count> diff_names = {
    "agree", "false miss", "false hit", "wrong hit kind", "wrong feature", "wrong miss kind",
};

bool has_feature(SegTriKind kind) { return kind == SegTriKind::edge || kind == SegTriKind::vertex; }

Diff classify(SegTriKind exact, uint32_t exact_feature, SegTriKind got, uint32_t got_feature)
{
    bool exact_hit = is_hit(exact);
    bool got_hit = is_hit(got);
    if (exact_hit && !got_hit) {
        return false_miss;
    }
    if (!exact_hit && got_hit) {
        return false_hit;
    }
    if (exact != got) {
        return exact_hit ? wrong_hit_kind : wrong_miss_kind;
    }
    if (has_feature(exact) && exact_feature != got_feature) {
        return wrong_feature;
    }
    return same;
}

// The float answer of one backend for every pair of a query.
struct FloatResult {
    std::string name;
    std::vector<SegTriKind> kinds;  // row-major segments x triangles
    std::vector<uint32_t> features; // per pair, no_feature for misses and kinds without one
    std::vector<uint32_t> counts;   // hits per segment (count()); only where asked for
};

FloatResult run_float(SegTriBackend& backend, const std::string& name, const SegTriQuery& q, bool with_counts,
                      Precision precision)
{
    QueryOptions options;
    options.precision = precision;
    FloatResult r;
    r.name = name;
    r.kinds = backend.pairs(q, options);
    r.features.assign(r.kinds.size(), no_feature);
    size_t n_tri = q.triangles.size();
    for (const SegTriHit& h : backend.hits(q, options)) {
        size_t at = size_t(h.seg) * n_tri + h.tri;
        if (at >= r.kinds.size() || r.kinds[at] != h.kind) {
            throw std::runtime_error(name + ": hits() and pairs() disagree on pair (" + std::to_string(h.seg) + ", " +
                                     std::to_string(h.tri) + ")");
        }
        r.features[at] = h.feature;
    }
    if (with_counts) {
        r.counts = backend.count(q, options);
    }
    return r;
}

// The oracle for every pair, row-major, on every core.
std::vector<tools::ExactSegTri> run_exact(const SegTriQuery& q)
{
    size_t n_seg = q.segments.size();
    size_t n_tri = q.triangles.size();
    std::vector<tools::ExactSegTri> out(n_seg * n_tri);
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> errors(threads);
    for (unsigned w = 0; w < threads; ++w) {
        pool.emplace_back([&, w]() {
            try {
                for (size_t i = w; i < n_seg; i += threads) {
                    for (size_t j = 0; j < n_tri; ++j) {
                        out[i * n_tri + j] = tools::exact_segtri(q.segments[i], q.triangles[j], q.rays);
                    }
                }
            } catch (...) {
                errors[w] = std::current_exception();
            }
        });
    }
    for (std::thread& t : pool) {
        t.join();
    }
    for (const std::exception_ptr& e : errors) {
        if (e) {
            std::rethrow_exception(e);
        }
    }
    return out;
}

struct Stats {
    uint64_t pairs = 0;
    uint64_t exact_hits = 0;
    std::array<uint64_t, diff_count> diffs{};
    uint64_t inside_on_boundary = 0; // exact edge or vertex, float inside
    std::array<std::array<uint64_t, kind_count>, kind_count> confusion{};

    uint64_t differing() const
    {
        uint64_t n = 0;
        for (size_t d = 1; d < diff_count; ++d) {
            n += diffs[d];
        }
        return n;
    }
    void add(const tools::ExactSegTri& e, SegTriKind got, uint32_t got_feature)
    {
        ++pairs;
        exact_hits += is_hit(e.kind) ? 1 : 0;
        ++diffs[classify(e.kind, e.feature, got, got_feature)];
        inside_on_boundary += (has_feature(e.kind) && got == SegTriKind::inside) ? 1 : 0;
        ++confusion[static_cast<size_t>(e.kind)][static_cast<size_t>(got)];
    }
};

Stats compare_all(const std::vector<tools::ExactSegTri>& exact, const FloatResult& r)
{
    Stats s;
    for (size_t k = 0; k < exact.size(); ++k) {
        s.add(exact[k], r.kinds[k], r.features[k]);
    }
    return s;
}

// Pairs where two float results differ: in kind, and in feature with the same kind.
struct Agreement {
    uint64_t kind = 0;
    uint64_t feature = 0;
};

Agreement compare_backends(const FloatResult& a, const FloatResult& b)
{
    Agreement g;
    for (size_t k = 0; k < a.kinds.size(); ++k) {
        if (a.kinds[k] != b.kinds[k]) {
            ++g.kind;
        } else if (a.features[k] != b.features[k]) {
            ++g.feature;
        }
    }
    return g;
}

// ---- Printing ----

void print_row(const std::string& label, const std::vector<std::string>& cells, int label_width = 40, int width = 12)
{
    std::printf("%-*s", label_width, label.c_str());
    for (const std::string& c : cells) {
        std::printf("%*s", width, c.c_str());
    }
    std::printf("\n");
}

std::string num(uint64_t n) { return std::to_string(n); }

std::string percent(uint64_t n, uint64_t of)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f%%", of ? 100.0 * double(n) / double(of) : 0.0);
    return buf;
}

std::string kind_name(size_t k) { return std::string(to_string(static_cast<SegTriKind>(k))); }

void print_confusion(const Stats& s, const std::string& title)
{
    std::printf("\n%s (rows: exact kind, columns: float kind)\n", title.c_str());
    std::vector<std::string> header;
    for (size_t k = 0; k < kind_count; ++k) {
        header.push_back(kind_name(k));
    }
    print_row("  exact \\ float", header, 18, 15);
    for (size_t e = 0; e < kind_count; ++e) {
        std::vector<std::string> row;
        for (size_t g = 0; g < kind_count; ++g) {
            row.push_back(num(s.confusion[e][g]));
        }
        print_row("  " + kind_name(e), row, 18, 15);
    }
}

std::string quoted_command(int argc, char** argv)
{
    std::string out;
    for (int i = 0; i < argc; ++i) {
        std::string a = argv[i];
        bool plain = !a.empty() && a.find_first_of(" \t\"'\\$") == std::string::npos;
        out += (i ? " " : "") + (plain ? a : "'" + a + "'");
    }
    return out;
}

// ---- Backends ----

// The Vulkan context of --device and --validation.
std::unique_ptr<Context> make_context(const Options& o)
{
    ContextOptions c;
    if (!o.device.empty()) {
        c.device_name = o.device;
    }
    if (o.validation) {
        c.validation = true;
    }
    return std::make_unique<Context>(c);
}

class Backends {
public:
    explicit Backends(const Options& o)
    {
        if (o.backend != "cpu") {
            context_ = make_context(o);
            names_.push_back("gpu");
            backends_.push_back(make_gpu_segtri(*context_));
        }
        if (o.backend != "gpu") {
            names_.push_back("cpu");
            backends_.push_back(make_cpu_segtri());
        }
    }
    size_t size() const { return names_.size(); }
    const std::string& name(size_t i) const { return names_[i]; }
    SegTriBackend& backend(size_t i) { return *backends_[i]; }
    const Context* context() const { return context_.get(); }

private:
    std::unique_ptr<Context> context_;
    std::vector<std::string> names_;
    std::vector<std::unique_ptr<SegTriBackend>> backends_;
};

void check_size(const SegTriQuery& q, const char* what)
{
    if (q.pair_count() > max_pairs) {
        throw std::invalid_argument(std::string(what) + " has " + std::to_string(q.pair_count()) +
                                    " pairs, more than this tool keeps in memory (" + std::to_string(max_pairs) +
                                    "); reduce --cells or --segments");
    }
}

// ---- A. Adversarial scene ----

// Returns the pairs that differ from the oracle, over every backend and mode.
uint64_t adversarial(Backends& backends, const Options& o)
{
    tools::SegTriSet scene = tools::adversarial_segtri_scene(o.cells, o.seed);
    SegTriQuery q{scene.segments, scene.triangles, false};
    check_size(q, "the adversarial scene");
    std::printf("\nA. Adversarial lattice scene: adversarial_segtri_scene(cells %d, seed %llu): %zu segments x %zu "
                "triangles = %llu pairs\n\n",
                o.cells, static_cast<unsigned long long>(o.seed), scene.segments.size(), scene.triangles.size(),
                static_cast<unsigned long long>(q.pair_count()));

    std::vector<std::string> header;
    std::vector<std::vector<Stats>> stats(2);
    std::vector<Agreement> agreement;
    for (bool rays : {false, true}) {
        q.rays = rays;
        std::fprintf(stderr, "vkisect-accuracy: adversarial scene, %s: exact oracle\n", rays ? "rays" : "segments");
        std::vector<tools::ExactSegTri> exact = run_exact(q);
        std::vector<FloatResult> results;
        for (size_t b = 0; b < backends.size(); ++b) {
            std::fprintf(stderr, "vkisect-accuracy: adversarial scene, %s: %s\n", rays ? "rays" : "segments",
                         backends.name(b).c_str());
            results.push_back(run_float(backends.backend(b), backends.name(b), q, false, precision_of(o)));
            stats[rays ? 1 : 0].push_back(compare_all(exact, results.back()));
            header.push_back(std::string(rays ? "rays " : "segs ") + backends.name(b));
        }
        if (results.size() == 2) {
            agreement.push_back(compare_backends(results[0], results[1]));
        }
    }
    std::vector<const Stats*> columns;
    for (const std::vector<Stats>& per_mode : stats) {
        for (const Stats& s : per_mode) {
            columns.push_back(&s);
        }
    }
    auto row = [&](const std::string& label, auto value) {
        std::vector<std::string> cells;
        for (const Stats* s : columns) {
            cells.push_back(value(*s));
        }
        print_row(label, cells);
    };
    print_row("", header);
    row("pairs", [](const Stats& s) { return num(s.pairs); });
    row("exact hits", [](const Stats& s) { return num(s.exact_hits); });
    row("differ from exact (kind or feature)", [](const Stats& s) { return num(s.differing()); });
    row("  share of all pairs", [](const Stats& s) { return percent(s.differing(), s.pairs); });
    for (size_t d = 1; d < diff_count; ++d) {
        row(std::string("  ") + diff_names[d], [d](const Stats& s) { return num(s.diffs[d]); });
    }
    row("float inside, exactly edge or vertex", [](const Stats& s) { return num(s.inside_on_boundary); });
    if (!agreement.empty()) {
        std::printf("\ngpu vs cpu, pair for pair: segments: %llu pairs of different kind, %llu of different feature; "
                    "rays: %llu of different kind, %llu of different feature\n",
                    static_cast<unsigned long long>(agreement[0].kind),
                    static_cast<unsigned long long>(agreement[0].feature),
                    static_cast<unsigned long long>(agreement[1].kind),
                    static_cast<unsigned long long>(agreement[1].feature));
    }
    for (size_t b = 0; b < backends.size(); ++b) {
        print_confusion(stats[0][b], "Confusion, adversarial scene as segments, " + backends.name(b));
    }
    uint64_t differing = 0;
    for (const Stats* s : columns) {
        differing += s->differing();
    }
    return differing;
}

// ---- B. Closed mesh ----

// What an aimed segment is aimed at: every segment counts in column `all`,
// in one of vertex, grid line and diagonal (what the target is), and in one
// of cube edge and face (where it is).
enum Target : size_t {
    all_targets = 0,
    vertex_target,
    grid_edge_target,
    diagonal_target,
    cube_edge_target,
    face_target,
    target_count,
};

constexpr std::array<const char*, target_count> target_names = {"all",        "vertex",    "grid line",
                                                                 "diagonal",   "cube edge", "in a face"};

struct AimedTarget {
    bool found = false;
    int odd = 0;       // odd coordinates: 0 a vertex, 1 a grid-line point, 2 a diagonal point
    int on_bounds = 0; // coordinates equal to 0 or 2 cells: 1 inside a face, 2 or 3 on a cube edge or corner
};

// The target T of an aimed segment: P1 = P0 + k (T - P0) with k in 3..9 and
// P0 strictly inside the cube, so T is the one point where the segment
// crosses the surface and only one k gives an integer T on the surface.
AimedTarget recover_target(const Segment3D& s, int cells)
{
    const long max = 2L * cells;
    const long p0[3] = {long(s.x0), long(s.y0), long(s.z0)};
    const long d[3] = {long(s.x1) - p0[0], long(s.y1) - p0[1], long(s.z1) - p0[2]};
    for (long k = 3; k <= 9; ++k) {
        if (d[0] % k != 0 || d[1] % k != 0 || d[2] % k != 0) {
            continue;
        }
        AimedTarget t;
        bool within = true;
        for (int a = 0; a < 3; ++a) {
            long c = p0[a] + d[a] / k;
            within = within && c >= 0 && c <= max;
            t.on_bounds += (c == 0 || c == max) ? 1 : 0;
            t.odd += (c % 2 != 0) ? 1 : 0;
        }
        if (within && t.on_bounds > 0) {
            t.found = true;
            return t;
        }
    }
    return {};
}

struct MeshStats {
    uint64_t segments = 0;
    uint64_t exact_no_hit = 0;
    uint64_t float_no_hit = 0;     // count() == 0
    uint64_t wrong_count = 0;      // count() != the exact number of hits
    uint64_t segments_differ = 0;  // segments with at least one differing pair
    uint64_t count_vs_pairs = 0;   // count() != the hits pairs() reports on the row
    Stats pairs;
};

int closed_mesh(Backends& backends, const Options& o)
{
    std::vector<Triangle3D> triangles = tools::lattice_cube(o.cells);
    std::vector<Segment3D> segments = tools::aimed_segments(o.cells, o.segments, o.seed);
    SegTriQuery q{segments, triangles, false};
    check_size(q, "the closed mesh");
    std::printf("\nB. Closed mesh: lattice_cube(%d) = %zu triangles, aimed_segments(%d, %zu, seed %llu); %llu pairs\n",
                o.cells, triangles.size(), o.cells, segments.size(), static_cast<unsigned long long>(o.seed),
                static_cast<unsigned long long>(q.pair_count()));

    std::fprintf(stderr, "vkisect-accuracy: closed mesh: exact oracle\n");
    std::vector<tools::ExactSegTri> exact = run_exact(q);
    std::vector<FloatResult> results;
    for (size_t b = 0; b < backends.size(); ++b) {
        std::fprintf(stderr, "vkisect-accuracy: closed mesh: %s\n", backends.name(b).c_str());
        results.push_back(run_float(backends.backend(b), backends.name(b), q, true, precision_of(o)));
    }

    // Target classes per segment: vertex if the oracle reports a vertex hit
    // on its row, else an edge point, split by the recovered target.
    size_t n_tri = triangles.size();
    std::vector<std::vector<Target>> classes(segments.size());
    std::vector<uint32_t> exact_count(segments.size(), 0);
    uint64_t recovered = 0;
    uint64_t recovered_agree = 0;
    for (size_t i = 0; i < segments.size(); ++i) {
        bool vertex = false;
        for (size_t j = 0; j < n_tri; ++j) {
            const tools::ExactSegTri& e = exact[i * n_tri + j];
            exact_count[i] += is_hit(e.kind) ? 1 : 0;
            vertex = vertex || e.kind == SegTriKind::vertex;
        }
        AimedTarget t = recover_target(segments[i], o.cells);
        recovered += t.found ? 1 : 0;
        recovered_agree += (t.found && (t.odd == 0) == vertex) ? 1 : 0;
        Target what = vertex ? vertex_target : (t.found && t.odd == 2 ? diagonal_target : grid_edge_target);
        classes[i] = {all_targets, what};
        if (t.found) {
            classes[i].push_back(t.on_bounds >= 2 ? cube_edge_target : face_target);
        }
    }

    std::vector<std::array<MeshStats, target_count>> stats(results.size());
    for (size_t b = 0; b < results.size(); ++b) {
        const FloatResult& r = results[b];
        for (size_t i = 0; i < segments.size(); ++i) {
            for (Target t : classes[i]) {
                MeshStats& m = stats[b][t];
                ++m.segments;
                m.exact_no_hit += exact_count[i] == 0 ? 1 : 0;
                m.float_no_hit += r.counts[i] == 0 ? 1 : 0;
                m.wrong_count += r.counts[i] != exact_count[i] ? 1 : 0;
                uint64_t before = m.pairs.differing();
                uint32_t row_hits = 0;
                for (size_t j = 0; j < n_tri; ++j) {
                    size_t k = i * n_tri + j;
                    m.pairs.add(exact[k], r.kinds[k], r.features[k]);
                    row_hits += is_hit(r.kinds[k]) ? 1 : 0;
                }
                m.count_vs_pairs += r.counts[i] != row_hits ? 1 : 0;
                m.segments_differ += m.pairs.differing() != before ? 1 : 0;
            }
        }
    }

    std::printf("targets: vertex if the oracle reports a vertex hit on the segment, else an edge point (grid line\n"
                "or diagonal, by the target T recovered from P1 = P0 + k (T - P0)); cube edge: T on an edge or corner\n"
                "of the cube (two faces meet), in a face: elsewhere. %llu of %zu targets recovered, %llu agreeing\n"
                "with the oracle's vertex/edge class\n\n",
                static_cast<unsigned long long>(recovered), segments.size(),
                static_cast<unsigned long long>(recovered_agree));
    std::vector<std::string> header(target_names.begin(), target_names.end());
    print_row("", header);
    const std::array<MeshStats, target_count>& first = stats.front();
    auto row = [](const std::string& label, const std::array<MeshStats, target_count>& m, auto value) {
        std::vector<std::string> cells;
        for (const MeshStats& s : m) {
            cells.push_back(value(s));
        }
        print_row(label, cells);
    };
    row("segments", first, [](const MeshStats& s) { return num(s.segments); });
    row("exact: segments that meet no triangle", first, [](const MeshStats& s) { return num(s.exact_no_hit); });
    row("exact: hits", first, [](const MeshStats& s) { return num(s.pairs.exact_hits); });
    for (size_t b = 0; b < results.size(); ++b) {
        const std::string p = results[b].name + ": ";
        const std::array<MeshStats, target_count>& m = stats[b];
        row(p + "segments with count 0 (leaks)", m, [](const MeshStats& s) { return num(s.float_no_hit); });
        row(p + "  share of segments", m, [](const MeshStats& s) { return percent(s.float_no_hit, s.segments); });
        row(p + "segments with a wrong count", m, [](const MeshStats& s) { return num(s.wrong_count); });
        row(p + "count() != hits in pairs()", m, [](const MeshStats& s) { return num(s.count_vs_pairs); });
        row(p + "segments with a differing pair", m, [](const MeshStats& s) { return num(s.segments_differ); });
        row(p + "pairs differing from exact", m, [](const MeshStats& s) { return num(s.pairs.differing()); });
        for (size_t d = 1; d < diff_count; ++d) {
            row(p + "  " + diff_names[d], m, [d](const MeshStats& s) { return num(s.pairs.diffs[d]); });
        }
        row(p + "inside, exactly edge or vertex", m,
            [](const MeshStats& s) { return num(s.pairs.inside_on_boundary); });
    }
    if (results.size() == 2) {
        Agreement g = compare_backends(results[0], results[1]);
        uint64_t counts_differ = 0;
        for (size_t i = 0; i < segments.size(); ++i) {
            counts_differ += results[0].counts[i] != results[1].counts[i] ? 1 : 0;
        }
        std::printf("\ngpu vs cpu, pair for pair: %llu pairs of different kind, %llu of different feature, %llu "
                    "segments with different counts\n",
                    static_cast<unsigned long long>(g.kind), static_cast<unsigned long long>(g.feature),
                    static_cast<unsigned long long>(counts_differ));
    }
    for (size_t b = 0; b < results.size(); ++b) {
        print_confusion(stats[b][all_targets].pairs, "Confusion, closed mesh, " + results[b].name);
    }

    uint64_t exact_none = first[all_targets].exact_no_hit;
    if (exact_none != 0) {
        std::fprintf(stderr,
                     "vkisect-accuracy: the exact oracle finds %llu aimed segments that meet no triangle of the "
                     "closed mesh; every one must meet it\n",
                     static_cast<unsigned long long>(exact_none));
        return 1;
    }
    if (o.precision == "exact") {
        uint64_t differing = 0;
        for (size_t b = 0; b < results.size(); ++b) {
            differing += stats[b][all_targets].pairs.differing() + stats[b][all_targets].float_no_hit;
        }
        if (differing != 0) {
            std::fprintf(stderr,
                         "vkisect-accuracy: exact precision differs from the oracle on the closed mesh (%llu pairs "
                         "and leaks)\n",
                         static_cast<unsigned long long>(differing));
            return 1;
        }
    }
    return 0;
}

int run_2d(const Options& o, const std::string& command)
{
    std::printf("vkisect-accuracy: 2D segment x segment kinds, exact and float precision, against an exact kernel\n");
    std::printf("command: %s\n", command.c_str());
    std::unique_ptr<Context> context;
    if (o.backend != "cpu") {
        context = make_context(o);
        std::printf("gpu: %s [%s]\n", context->device().name.c_str(), to_string(context->device().type));
    }
    if (o.backend != "gpu") {
        std::printf("cpu: C++ reference, %u threads\n", std::max(1u, std::thread::hardware_concurrency()));
    }
#if defined(VKISECT_ACCURACY_2D)
    return vkisect::tools::accuracy::run_2d(context.get(), o.backend != "gpu", o.seed);
#else
    std::fprintf(stderr, "vkisect-accuracy: --2d needs CGAL (Debian: libcgal-dev), which this build did not find\n");
    return 1;
#endif
}

int run(const Options& o, const std::string& command)
{
    if (o.two_d) {
        return run_2d(o, command);
    }
    std::printf("vkisect-accuracy: float segment x triangle (parametric plane coordinates) against the exact oracle\n");
    std::printf("command: %s\n", command.c_str());
    std::printf("options: --backend %s --cells %d --segments %zu --seed %llu --precision %s%s%s%s\n", o.backend.c_str(),
                o.cells, o.segments, static_cast<unsigned long long>(o.seed), o.precision.c_str(),
                o.device.empty() ? "" : " --device ", o.device.c_str(), o.validation ? " --validation" : "");
    std::unique_ptr<Backends> backends;
    try {
        backends = std::make_unique<Backends>(o);
    } catch (const Error& e) {
        std::fprintf(stderr, "vkisect-accuracy: cannot create the Vulkan context: %s\n", e.what());
        return 1;
    }
    if (const Context* c = backends->context()) {
        std::printf("gpu: %s [%s]\n", c->device().name.c_str(), to_string(c->device().type));
    }
    if (o.backend != "gpu") {
        std::printf("cpu: C++ reference, %u threads\n", std::max(1u, std::thread::hardware_concurrency()));
    }
    std::fflush(stdout);
    const uint64_t adversarial_differing = adversarial(*backends, o);
    std::fflush(stdout);
    if (o.precision == "exact" && adversarial_differing != 0) {
        std::fprintf(stderr, "vkisect-accuracy: exact precision differs from the oracle on %llu adversarial pairs\n",
                     static_cast<unsigned long long>(adversarial_differing));
        closed_mesh(*backends, o);
        return 1;
    }
    return closed_mesh(*backends, o);
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"vkisect-accuracy: the float segment x triangle method against the exact integer oracle"};
    Options o;
    app.add_option("--backend", o.backend, "gpu, cpu, or both (both also compares GPU and CPU pair for pair)")
        ->check(CLI::IsMember({"gpu", "cpu", "both"}));
    app.add_option("--cells", o.cells, "lattice cube cells per face side (coordinates 0..2 cells)")
        ->check(CLI::Range(1, 256));
    app.add_option("--segments", o.segments, "aimed segments against the closed mesh")
        ->check(CLI::Range(1, 100'000'000));
    app.add_option("--seed", o.seed, "scene seed");
    app.add_option("--device", o.device,
                   "Vulkan device name substring (default: $VKISECT_DEVICE, then the best GPU, then lavapipe)");
    app.add_flag("--validation", o.validation, "enable VK_LAYER_KHRONOS_validation (also VKISECT_VALIDATION=1)");
    app.add_flag("--2d", o.two_d, "instead: the 2D kinds of both precisions against CGAL's exact kernel");
    app.add_option("--precision", o.precision,
                   "the 3D runs' precision: float (the float32 method these tables measure) or exact (every "
                   "count 0)")
        ->check(CLI::IsMember({"float", "exact"}))
        ->capture_default_str();

    if (std::optional<int> status = vkisect::tools::parse_command_line(app, argc, argv)) {
        return *status;
    }

    try {
        return run(o, quoted_command(argc, argv));
    } catch (const Error& e) {
        std::fprintf(stderr, "vkisect-accuracy: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "vkisect-accuracy: %s\n", e.what());
        return 1;
    }
}
