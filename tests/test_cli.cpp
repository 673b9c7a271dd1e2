// The vkisect command line: output formats, empty inputs, and every error
// path (exit status and a message naming the file and line).
#include "scenes3d.hpp"
#include "scenes.hpp"
#include "temp_dir_test.hpp"

#include <vkisect/context.hpp>
#include <vkisect/seg2d.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Outcome {
    int status;
    std::string out;
    std::string err;
};

class Cli : public vkisect::test::TempDirTest {
protected:
    Outcome run(const std::string& args)
    {
        fs::path out = dir_ / "stdout.txt";
        fs::path err = dir_ / "stderr.txt";
        std::string command = std::string(VKISECT_CLI) + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
        int raw = std::system(command.c_str());
        return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
    }
};

const char* crossing_pair = "x0,y0,x1,y1\n0,0,2,2\n0,2,2,0\n";

// CSV rows of a 2D set, of 3D segments and of triangles, 9 digits.
std::string csv_of(const std::vector<vkisect::Segment2D>& set)
{
    std::ostringstream out;
    out.precision(9);
    for (const vkisect::Segment2D& x : set) {
        out << x.x0 << ',' << x.y0 << ',' << x.x1 << ',' << x.y1 << '\n';
    }
    return out.str();
}

std::string csv_of(const std::vector<vkisect::Segment3D>& set)
{
    std::ostringstream out;
    out.precision(9);
    for (const vkisect::Segment3D& x : set) {
        out << x.x0 << ',' << x.y0 << ',' << x.z0 << ',' << x.x1 << ',' << x.y1 << ',' << x.z1 << '\n';
    }
    return out.str();
}

std::string csv_of(const std::vector<vkisect::Triangle3D>& set)
{
    std::ostringstream out;
    out.precision(9);
    for (const vkisect::Triangle3D& t : set) {
        out << t.x0 << ',' << t.y0 << ',' << t.z0 << ',' << t.x1 << ',' << t.y1 << ',' << t.z1 << ',' << t.x2 << ','
            << t.y2 << ',' << t.z2 << '\n';
    }
    return out.str();
}

TEST_F(Cli, HitsCountAndPairsOutputs)
{
    std::string a = file("a.csv", crossing_pair);
    for (const char* backend : {"gpu", "cpu"}) {
        SCOPED_TRACE(backend);
        Outcome hits = run("seg2d " + a + " --backend " + backend);
        EXPECT_EQ(hits.status, 0) << hits.err;
        EXPECT_EQ(hits.out, "a,b,kind,t,u,x,y,t_end,u_end,x_end,y_end\n0,1,cross,0.5,0.5,1,1,0.5,0.5,1,1\n");
        Outcome count = run("seg2d " + a + " --mode count --backend " + backend);
        EXPECT_EQ(count.out, "a,hits\n0,1\n1,0\n");
        Outcome pairs = run("seg2d " + a + " " + a + " --mode pairs --backend " + backend);
        EXPECT_EQ(pairs.out, "a,b,kind\n0,0,overlap\n0,1,cross\n1,0,cross\n1,1,overlap\n");
    }
}

TEST_F(Cli, OverlapReportsBothEndsAndRaysAreUnbounded)
{
    std::string a = file("a.csv", "0,0,4,0\n");
    std::string b = file("b.csv", "1,0,6,0\n9,-1,9,1\n");
    for (const char* backend : {"gpu", "cpu"}) {
        SCOPED_TRACE(backend);
        Outcome overlap = run("seg2d " + a + " " + b + " --backend " + backend);
        EXPECT_EQ(overlap.out, "a,b,kind,t,u,x,y,t_end,u_end,x_end,y_end\n0,0,overlap,0.25,0,1,0,1,0.6,4,0\n");
        Outcome rays = run("seg2d " + a + " " + b + " --rays --mode count --backend " + backend);
        EXPECT_EQ(rays.out, "a,hits\n0,2\n");
    }
}

// Ray casting by hand: a ray from (0, 0) along +x meets the walls x = 3
// (b 0) and x = 1 (b 1) and first the near one; a ray along +y meets none;
// a ray along -x starts on wall 2's end (t = 0, a touch). A ray against the
// same two walls at the same t keeps the smaller b.
TEST_F(Cli, Seg2DClosestIsTheFirstWallEachRayMeets)
{
    std::string rays = file("rays.csv", "0,0,1,0\n0,0,0,1\n5,0,4,0\n");
    std::string walls = file("walls.csv", "3,-1,3,1\n1,-1,1,1\n5,0,5,2\n1,-2,1,2\n");
    for (const char* backend : {"gpu", "cpu"}) {
        for (const char* accel : {"on", "off"}) {
            SCOPED_TRACE(std::string(backend) + " " + accel);
            Outcome r = run("seg2d " + rays + " " + walls + " --rays --mode closest --backend " + backend +
                            " --accel " + accel);
            EXPECT_EQ(r.status, 0) << r.err;
            EXPECT_EQ(r.out, "a,b,kind,t,u,x,y,t_end,u_end,x_end,y_end\n"
                             "0,1,cross,1,0.5,1,0,1,0.5,1,0\n"
                             "2,2,touch,0,0,5,0,0,0,5,0\n");
        }
    }
}

// On 3,000 mixed-length segments with clusters and points (auto picks the
// broad phase): every mode's output is byte for byte the same with --accel
// on, off and auto on both backends, for a self query and for rays x
// segments; --timing reports reading, the build (not with off), the query
// and writing on a line each.
TEST_F(Cli, Seg2DAccelChoicesWriteTheSameOutput)
{
    const std::string segs = file("mixed.csv", csv_of(vkisect::tools::mixed_length_segments(3000, 9)));
    const std::string rays = file("rays.csv", csv_of(vkisect::tools::uniform_rays(500, 10)));
    for (const std::string& query : {"seg2d " + segs, "seg2d " + rays + " " + segs + " --rays"}) {
        for (const char* mode : {"hits", "closest", "count"}) {
            Outcome want = run(query + " --mode " + mode + " --backend cpu --accel off");
            ASSERT_EQ(want.status, 0) << want.err;
            EXPECT_GT(std::count(want.out.begin(), want.out.end(), '\n'), 300) << mode;
            for (const char* backend : {"gpu", "cpu"}) {
                for (const char* accel : {"auto", "on", "off"}) {
                    SCOPED_TRACE(query + " " + mode + " " + backend + " " + accel);
                    Outcome got = run(query + " --mode " + mode + " --backend " + backend + " --accel " + accel +
                                      " --timing");
                    EXPECT_EQ(got.status, 0) << got.err;
                    EXPECT_TRUE(got.out == want.out) << "outputs differ";
                    const bool built = got.err.find(" build: BVH of 3000 segments in ") != std::string::npos;
                    EXPECT_EQ(built, std::string(accel) != "off") << got.err;
                    EXPECT_NE(got.err.find("vkisect: read: "), std::string::npos) << got.err;
                    EXPECT_NE(got.err.find(std::string(" ") + mode + ": "), std::string::npos) << got.err;
                    EXPECT_NE(got.err.find("vkisect: write: "), std::string::npos) << got.err;
                }
            }
        }
    }
}

// --hits-per-chunk: --mode hits in ranges of rows (a count query first)
// writes the same output as one query, for A against itself, rays against B
// and 3D through the BVH and all pairs, on both backends; the timing line
// says so.
TEST_F(Cli, HitsInRangesWriteTheSameOutput)
{
    const std::string segs = file("mixed.csv", csv_of(vkisect::tools::mixed_length_segments(2000, 9)));
    const std::string rays = file("rays.csv", csv_of(vkisect::tools::uniform_rays(300, 10)));
    const std::string mesh = "segtri " +
                             file("segs3.csv", csv_of(vkisect::tools::sphere_workload_segments(1500, 7, 0.5f))) + " " +
                             file("tris.csv", csv_of(vkisect::tools::uv_sphere(30, 20, 0.5f, 0.5f, 0.5f, 0.35f)));
    for (const std::string& query :
         {"seg2d " + segs, "seg2d " + rays + " " + segs + " --rays", mesh + " --accel on", mesh + " --accel off"}) {
        for (const char* backend : {"gpu", "cpu"}) {
            SCOPED_TRACE(query + " " + backend);
            const std::string common = query + " --mode hits --backend " + backend;
            Outcome want = run(common);
            ASSERT_EQ(want.status, 0) << want.err;
            EXPECT_GT(std::count(want.out.begin(), want.out.end(), '\n'), 400);
            EXPECT_EQ(want.out.rfind(query.rfind("segtri", 0) == 0 ? "seg,tri," : "a,b,", 0), 0u);
            for (const char* per_chunk : {"1", "97"}) {
                Outcome got = run(common + " --hits-per-chunk " + per_chunk + " --timing");
                EXPECT_EQ(got.status, 0) << got.err;
                EXPECT_TRUE(got.out == want.out) << "outputs differ at --hits-per-chunk " << per_chunk;
                EXPECT_NE(got.err.find(" hits (count, then ranges): "), std::string::npos) << got.err;
            }
        }
    }
    Outcome bad = run("seg2d " + segs + " --hits-per-chunk 0");
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.err.find("--hits-per-chunk"), std::string::npos) << bad.err;
}

// --precision: exact is the default, the same output on both backends; float
// precision answers differently on float input built to defeat it.
TEST_F(Cli, Seg2DPrecisionExactByDefaultFloatOnRequest)
{
    const std::string segs = file("adversarial.csv", csv_of(vkisect::tools::adversarial_float_segments(800, 40)));
    for (const char* mode : {"hits", "count"}) {
        SCOPED_TRACE(mode);
        const Outcome exact = run("seg2d " + segs + " --mode " + mode + " --backend cpu --precision exact");
        ASSERT_EQ(exact.status, 0) << exact.err;
        for (const char* backend : {"gpu", "cpu"}) {
            const Outcome by_default = run("seg2d " + segs + " --mode " + mode + " --backend " + backend);
            EXPECT_EQ(by_default.status, 0) << by_default.err;
            EXPECT_TRUE(by_default.out == exact.out) << backend << ": the default is not exact precision";
            const Outcome plain = run("seg2d " + segs + " --mode " + mode + " --backend " + backend +
                                      " --precision float");
            EXPECT_EQ(plain.status, 0) << plain.err;
            EXPECT_FALSE(plain.out == exact.out) << backend << ": float precision answered exactly on this set";
        }
    }
}

// segtri --precision: the same contract on the float 3D set built to defeat
// float32 (segments exactly through a closed mesh's vertices and edges).
TEST_F(Cli, SegTriPrecisionExactByDefaultFloatOnRequest)
{
    const vkisect::tools::FloatSegTriSet set = vkisect::tools::adversarial_float_segtri_scene(3, 300, 41);
    const std::string segs = file("adversarial3d.csv", csv_of(set.scene.segments));
    const std::string tris = file("adversarial3d_tris.csv", csv_of(set.scene.triangles));
    for (const char* mode : {"hits", "count"}) {
        SCOPED_TRACE(mode);
        const Outcome exact =
            run("segtri " + segs + " " + tris + " --mode " + mode + " --backend cpu --accel off --precision exact");
        ASSERT_EQ(exact.status, 0) << exact.err;
        for (const char* backend : {"gpu", "cpu"}) {
            const std::string base = "segtri " + segs + " " + tris + " --mode " + mode + " --backend " + backend;
            const Outcome by_default = run(base);
            EXPECT_EQ(by_default.status, 0) << by_default.err;
            EXPECT_TRUE(by_default.out == exact.out) << backend << ": the default is not exact precision";
            const Outcome plain = run(base + " --precision float");
            EXPECT_EQ(plain.status, 0) << plain.err;
            EXPECT_FALSE(plain.out == exact.out) << backend << ": float precision answered exactly on this set";
        }
    }
}

// --backend auto (the default of seg2d and segtri): --timing names the
// backend it chose and why; the output is that backend's, byte for byte.
// Small queries go to the CPU backend on every machine, without Vulkan;
// larger ones by the device: on a CPU device (lavapipe) to the CPU backend
// too (below 2e9 pairs in 2D), on others to the GPU backend. A device named
// with --device keeps the GPU backend.
TEST_F(Cli, BackendAutoNamesItsChoiceAndWritesThatBackendsOutput)
{
    const std::string segs2d = file("a.csv", "0,0,4,0\n1,-1,1,3\n2,2,2,-2\n0,0,0,0\n");
    const std::string segs3d = file("s.csv", "0,0,1,0,0,-1\n0.25,0.25,1,0.25,0.25,-1\n5,5,5,6,6,6\n");
    const std::string mesh = file("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    // 1500 x 1500 pairs of all-pairs 2D, past the small-query bound of 2e6 pairs.
    std::string grid;
    for (int i = 0; i < 1500; ++i) {
        const double x = (i % 40) * 0.025, y = (i / 40) * 0.025;
        grid += std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(x + 0.03) + "," +
                std::to_string(y + 0.03 * ((i % 3) - 1)) + "\n";
    }
    const std::string segs2d_large = file("large.csv", grid);
    // VKISECT_DEVICE names a device, and auto then takes the GPU backend:
    // this test looks at the choice without one (restored afterwards).
    const char* env_device = std::getenv("VKISECT_DEVICE");
    const std::string saved_device = env_device != nullptr ? env_device : "";
    ::unsetenv("VKISECT_DEVICE");
    std::vector<vkisect::DeviceInfo> devices = vkisect::Context::list_devices();
    const auto chosen = std::find_if(devices.begin(), devices.end(), [](const vkisect::DeviceInfo& d) { return d.chosen; });
    ASSERT_NE(chosen, devices.end()) << "the GPU tests need a device";
    const bool cpu_device = chosen->type == VK_PHYSICAL_DEVICE_TYPE_CPU;
    struct Case {
        std::string query;
        bool small;
    };
    for (const Case& c :
         {Case{"seg2d " + segs2d, true}, Case{"segtri " + segs3d + " " + mesh, true},
          Case{"seg2d " + segs2d_large + " " + segs2d_large + " --accel off --precision float", false}}) {
        SCOPED_TRACE(c.query);
        Outcome got = run(c.query + " --timing");
        ASSERT_EQ(got.status, 0) << got.err;
        const std::string tag = "vkisect: backend: ";
        const size_t at = got.err.find(tag);
        ASSERT_NE(at, std::string::npos) << got.err;
        const std::string backend = got.err.substr(at + tag.size(), 3);
        ASSERT_TRUE(backend == "cpu" || backend == "gpu") << got.err;
        EXPECT_NE(got.err.find("(auto: "), std::string::npos) << got.err;
        EXPECT_NE(got.err.find("vkisect: " + backend + " ("), std::string::npos) << "the query ran elsewhere: " << got.err;
        const bool said_small = got.err.find("(auto: a small query") != std::string::npos;
        EXPECT_EQ(said_small, c.small) << got.err;
        if (c.small || cpu_device) {
            EXPECT_EQ(backend, "cpu") << "on " << chosen->name << ": " << got.err;
        } else {
            EXPECT_EQ(backend, "gpu") << "on " << chosen->name << ": " << got.err;
        }
        if (!c.small) {
            EXPECT_NE(got.err.find(chosen->name), std::string::npos)
                << "the choice did not name the device: " << got.err;
        }
        Outcome explicit_choice = run(c.query + " --backend " + backend);
        EXPECT_EQ(explicit_choice.status, 0) << explicit_choice.err;
        EXPECT_EQ(got.out, explicit_choice.out);
        EXPECT_GT(std::count(got.out.begin(), got.out.end(), '\n'), 1) << "no hit: the test compares nothing";

        Outcome named = run(c.query + " --timing --device \"" + chosen->name + "\"");
        EXPECT_EQ(named.status, 0) << named.err;
        EXPECT_NE(named.err.find(tag + "gpu (auto: a device was named)"), std::string::npos) << named.err;
    }

    // Without a Vulkan driver (the loader pointed at a file that does not
    // exist): a small query still answers, on the CPU backend, for being
    // small; a larger one on the CPU backend for want of a device.
    const char* driver_variables[] = {"VK_ICD_FILENAMES", "VK_DRIVER_FILES"};
    std::vector<std::pair<std::string, std::string>> saved_drivers;
    for (const char* name : driver_variables) {
        const char* value = std::getenv(name);
        if (value != nullptr) {
            saved_drivers.emplace_back(name, value);
        }
        ::setenv(name, (dir_ / "no-such-driver.json").c_str(), 1);
    }
    const Outcome small = run("seg2d " + segs2d + " --timing");
    EXPECT_EQ(small.status, 0) << small.err;
    EXPECT_NE(small.err.find("backend: cpu (auto: a small query"), std::string::npos) << small.err;
    const Outcome larger = run("seg2d " + segs2d_large + " " + segs2d_large + " --accel off --timing");
    EXPECT_EQ(larger.status, 0) << larger.err;
    EXPECT_NE(larger.err.find("backend: cpu (auto: no "), std::string::npos) << larger.err;
    for (const char* name : driver_variables) {
        ::unsetenv(name);
    }
    for (const auto& [name, value] : saved_drivers) {
        ::setenv(name.c_str(), value.c_str(), 1);
    }
    if (!saved_device.empty()) {
        ::setenv("VKISECT_DEVICE", saved_device.c_str(), 1);
    }
}

// The CLI's pipeline cache file (VKISECT_PIPELINE_CACHE): written back
// where the driver keeps more than the cache's header, never otherwise,
// and a file that cannot be written is a warning, not a failure.
TEST_F(Cli, PipelineCacheFileIsKeptWhereTheDriverUsesIt)
{
    const std::string a = file("a.csv", crossing_pair);
    const fs::path cache = dir_ / "cache" / "pipeline-cache.bin";
    bool driver_keeps_pipelines = false;
    {
        vkisect::ContextOptions o;
        o.pipeline_cache_file = cache.string();
        vkisect::Context context(o);
        std::vector<vkisect::Segment2D> s = {{0, 0, 2, 2}, {0, 2, 2, 0}};
        vkisect::make_gpu_seg2d(context)->hits(vkisect::Seg2DQuery::within(s));
        driver_keeps_pipelines = context.pipeline_cache_data().size() > sizeof(VkPipelineCacheHeaderVersionOne);
    }
    ::setenv("VKISECT_PIPELINE_CACHE", cache.string().c_str(), 1);
    Outcome r = run("seg2d " + a + " --backend gpu");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(fs::exists(cache), driver_keeps_pipelines) << r.err;
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
    Outcome again = run("seg2d " + a + " --backend gpu"); // from the file, where there is one
    EXPECT_EQ(again.status, 0) << again.err;
    EXPECT_EQ(again.out, r.out);
    ::setenv("VKISECT_PIPELINE_CACHE", "off", 1);
    EXPECT_EQ(run("seg2d " + a + " --backend gpu").out, r.out);
    ::unsetenv("VKISECT_PIPELINE_CACHE");
}

TEST_F(Cli, OutputFileOption)
{
    std::string a = file("a.csv", crossing_pair);
    std::string out = (dir_ / "out.csv").string();
    Outcome r = run("seg2d " + a + " --mode count -o " + out);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(slurp(out), "a,hits\n0,1\n1,0\n");
}

TEST_F(Cli, EmptyInputGivesEmptyWellFormedOutput)
{
    std::string empty = file("empty.csv", "");
    std::string header = file("header.csv", "x0,y0,x1,y1\n# nothing else\n");
    EXPECT_EQ(run("seg2d " + empty).out, "a,b,kind,t,u,x,y,t_end,u_end,x_end,y_end\n");
    EXPECT_EQ(run("seg2d " + header + " --mode count").out, "a,hits\n");
    Outcome pairs = run("seg2d " + header + " " + empty + " --mode pairs");
    EXPECT_EQ(pairs.status, 0) << pairs.err;
    EXPECT_EQ(pairs.out, "a,b,kind\n");
}

TEST_F(Cli, MalformedRowsNameFileAndLine)
{
    std::string columns = file("columns.csv", "x0,y0,x1,y1\n0,0,1,1\n0,0,1\n");
    Outcome r = run("seg2d " + columns);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(columns + ":3: expected 4 columns (x0,y0,x1,y1), found 3"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");

    std::string word = file("word.csv", "0,0,1,1\n0,zero,1,1\n");
    r = run("seg2d " + word + " --backend cpu");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(word + ":2: column 2: 'zero' is not a number"), std::string::npos) << r.err;

    std::string good = file("good.csv", crossing_pair);
    std::string nan = file("nan.csv", "0,0,1,1\n\n0,0,NaN,1\n");
    r = run("seg2d " + good + " " + nan);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(nan + ":3: column 3: 'NaN' is not a finite float"), std::string::npos) << r.err;

    std::string inf = file("inf.csv", "0,0,1,inf\n");
    r = run("seg2d " + inf);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(inf + ":1: column 4: 'inf' is not a finite float"), std::string::npos) << r.err;
}

TEST_F(Cli, MissingOrUnreadableFiles)
{
    std::string missing = (dir_ / "missing.csv").string();
    Outcome r = run("seg2d " + missing);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(missing + ": cannot open: No such file or directory"), std::string::npos) << r.err;

    r = run("seg2d " + dir_.string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(dir_.string() + ": is a directory"), std::string::npos) << r.err;

    std::string a = file("a.csv", crossing_pair);
    r = run("seg2d " + a + " -o " + (dir_ / "no" / "such" / "dir.csv").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("cannot open for writing"), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownOptionsAndValuesAreUsageErrors)
{
    std::string a = file("a.csv", crossing_pair);
    Outcome r = run("seg2d " + a + " --bogus");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;

    r = run("seg2d " + a + " --mode everything");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("everything"), std::string::npos) << r.err;

    r = run("");
    EXPECT_EQ(r.status, 2) << r.err;

    r = run("seg2d " + a + " --device no-such-device-name");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("no-such-device-name"), std::string::npos) << r.err;
}

TEST_F(Cli, InfoListsTheChosenDevice)
{
    Outcome r = run("info");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("<- chosen"), std::string::npos) << r.out;
    // Whether the chosen device can run exact 2D precision, as the library reports it.
    for (const vkisect::DeviceInfo& d : vkisect::Context::list_devices()) {
        if (d.chosen) {
            const std::string line = d.name + " [";
            const size_t at = r.out.find(line);
            ASSERT_NE(at, std::string::npos) << r.out;
            const std::string row = r.out.substr(at, r.out.find('\n', at) - at);
            EXPECT_EQ(row.find(", shaderFloat64") != std::string::npos, d.shader_float64) << row;
        }
    }
}

TEST_F(Cli, DemoRunsBothBackendsAndTheyAgree)
{
    Outcome r = run("demo --mode count");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("agree pair for pair"), std::string::npos) << r.err;
}

// A 4 x 4 square in z = 0 as one OBJ quad: triangles (0,0)-(4,0)-(4,4) and
// (0,0)-(4,4)-(0,4). Segment 0 pierces triangle 1's interior, segment 1 the
// shared diagonal (an edge of both), segment 2 misses.
const char* square_obj = "# a square\nv 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n";
const char* square_csv = "0,0,0,4,0,0,4,4,0\n0,0,0,4,4,0,0,4,0\n";
const char* three_segments = "x0,y0,z0,x1,y1,z1\n1,3,-1,1,3,1\n2,2,-1,2,2,3\n9,9,-1,9,9,1\n";
const char* segtri_header = "seg,tri,kind,feature,r,s,t,x,y,z,r_end,s_end,t_end,x_end,y_end,z_end\n";

TEST_F(Cli, SegTriOutputsForObjAndCsvMeshes)
{
    std::string segs = file("segs.csv", three_segments);
    const std::string hit0 = "0,1,inside,,0.5,0.25,0.5,1,3,0,0.5,0.25,0.5,1,3,0\n";
    const std::string hit1 = "1,0,edge,2,0.25,0,0.5,2,2,0,0.25,0,0.5,2,2,0\n";
    const std::string hit2 = "1,1,edge,0,0.25,0.5,0,2,2,0,0.25,0.5,0,2,2,0\n";
    for (const std::string& mesh : {file("square.obj", square_obj), file("square.csv", square_csv)}) {
        for (const char* backend : {"gpu", "cpu"}) {
          for (const char* accel : {"auto", "on", "off"}) {
            SCOPED_TRACE(mesh + " " + backend + " --accel " + accel);
            std::string common = "segtri " + segs + " " + mesh + " --backend " + backend + " --accel " + accel;
            Outcome hits = run(common);
            EXPECT_EQ(hits.status, 0) << hits.err;
            EXPECT_EQ(hits.out, segtri_header + hit0 + hit1 + hit2);
            // Segment 1 meets both triangles at r = 0.25: the smaller index wins.
            EXPECT_EQ(run(common + " --mode closest").out, segtri_header + hit0 + hit1);
            EXPECT_EQ(run(common + " --mode any").out, "seg,hit\n0,1\n1,1\n2,0\n");
            EXPECT_EQ(run(common + " --mode count").out, "seg,hits\n0,1\n1,2\n2,0\n");
            EXPECT_EQ(run(common + " --mode pairs").out,
                      "seg,tri,kind\n0,0,disjoint\n0,1,inside\n1,0,edge\n1,1,edge\n2,0,disjoint\n2,1,disjoint\n");
          }
        }
    }
}

// On a sphere of 3,540 triangles and 3,000 segments (auto picks the BVH):
// every mode's output is byte for byte the same with --accel on, off and
// auto on both backends; --timing reports the build on a line of its own.
TEST_F(Cli, SegTriAccelChoicesWriteTheSameOutput)
{
    const std::string common = "segtri " +
                               file("segs.csv", csv_of(vkisect::tools::sphere_workload_segments(3000, 7, 0.5f))) + " " +
                               file("tris.csv", csv_of(vkisect::tools::uv_sphere(60, 30, 0.5f, 0.5f, 0.5f, 0.35f)));
    for (const char* mode : {"hits", "closest", "any", "count"}) {
        Outcome want = run(common + " --mode " + mode + " --backend cpu --accel off");
        ASSERT_EQ(want.status, 0) << want.err;
        EXPECT_GT(std::count(want.out.begin(), want.out.end(), '\n'), 500) << mode;
        for (const char* backend : {"gpu", "cpu"}) {
            for (const char* accel : {"auto", "on", "off"}) {
                SCOPED_TRACE(std::string(mode) + " " + backend + " " + accel);
                Outcome got = run(common + " --mode " + mode + " --backend " + backend + " --accel " + accel + " --timing");
                EXPECT_EQ(got.status, 0) << got.err;
                EXPECT_TRUE(got.out == want.out) << "outputs differ";
                const bool built = got.err.find(" build: BVH of 3480 triangles") != std::string::npos;
                EXPECT_EQ(built, std::string(accel) != "off") << got.err;
                EXPECT_NE(got.err.find(std::string(" ") + mode + ": 1.044e+07 pairs in "), std::string::npos) << got.err;
            }
        }
    }
}

TEST_F(Cli, SegTriRaysAreUnbounded)
{
    std::string rays = file("rays.csv", "1,3,-1,1,3,-0.5\n1,3,-1,1,3,-2\n");
    std::string mesh = file("square.obj", square_obj);
    for (const char* backend : {"gpu", "cpu"}) {
        SCOPED_TRACE(backend);
        Outcome r = run("segtri " + rays + " " + mesh + " --rays --mode closest --backend " + backend);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.out, std::string(segtri_header) + "0,1,inside,,2,0.25,0.5,1,3,0,2,0.25,0.5,1,3,0\n");
        EXPECT_EQ(run("segtri " + rays + " " + mesh + " --mode count --backend " + backend).out, "seg,hits\n0,0\n1,0\n");
    }
}

TEST_F(Cli, SegTriBadInputsNameFileAndLine)
{
    std::string segs = file("segs.csv", three_segments);
    std::string range = file("range.obj", "v 0 0 0\nv 1 0 0\nf 1 2 5\n");
    Outcome r = run("segtri " + segs + " " + range);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(range + ":3: face vertex 3 refers to vertex 5, but the file defines 2 vertices"),
              std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");

    std::string short_face = file("short.obj", "v 0 0 0\nv 1 0 0\n\nf 1 2\n");
    r = run("segtri " + segs + " " + short_face + " --backend cpu");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(short_face + ":4: face has 2 vertices"), std::string::npos) << r.err;

    std::string nan_obj = file("nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    r = run("segtri " + segs + " " + nan_obj);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(nan_obj + ":1: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not a finite float"), std::string::npos) << r.err;

    std::string tris = file("tris.csv", "0,0,0,1,0,0,0,1,0\n0,0,0,1,0,0,0,1\n");
    r = run("segtri " + segs + " " + tris);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(tris + ":2: expected 9 columns"), std::string::npos) << r.err;

    std::string five = file("five.csv", "0,0,0,1,1\n");
    r = run("segtri " + five + " " + tris);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(five + ":1: expected 6 columns (x0,y0,z0,x1,y1,z1), found 5"), std::string::npos) << r.err;

    r = run("segtri " + segs + " " + file("m.obj", square_obj) + " --mode overlap");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("overlap"), std::string::npos) << r.err;
}

TEST_F(Cli, Demo3dRunsBothBackendsAndTheyAgree)
{
    Outcome r = run("demo --3d --mode closest");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("agree pair for pair"), std::string::npos) << r.err;
    r = run("demo --mode any");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("--mode any is a 3D mode: add --3d"), std::string::npos) << r.err;
    // closest is a 2D mode too.
    r = run("demo --mode closest");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("agree pair for pair"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("closest hits:"), std::string::npos) << r.err;
}

} // namespace
