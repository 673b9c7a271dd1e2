// First-query latency: how long a program waits for its first result.
// Prints the time from the process's start (as the kernel recorded it) and
// from the context's creation to the first 2D and the first 3D result, each
// query's first run (shader compilation included) and its second run.
//
//   build/bin/first_query                               # Mesa shader cache as configured
//   MESA_SHADER_CACHE_DISABLE=true build/bin/first_query # cold compiles on lavapipe
#include <vkisect/vkisect.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// Milliseconds since this process started: /proc/self/stat field 22 (start
// time in clock ticks since boot) against /proc/uptime.
double ms_since_process_start()
{
    std::ifstream stat("/proc/self/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    std::istringstream fields(text.substr(text.rfind(')') + 2)); // after "pid (comm) "
    std::string field;
    for (int i = 3; i <= 22 && fields >> field; ++i) {
    }
    double start_s = std::stod(field) / double(sysconf(_SC_CLK_TCK));
    double uptime_s = 0;
    std::ifstream("/proc/uptime") >> uptime_s;
    return (uptime_s - start_s) * 1000.0;
}

} // namespace

int main()
{
    try {
        double at_main = ms_since_process_start();
        Clock::time_point t0 = Clock::now();
        vkisect::Context context;
        Clock::time_point t1 = Clock::now();
        std::vector<vkisect::Segment2D> a = {{0, 0, 2, 2}, {0, 2, 2, 0}};
        auto gpu2d = vkisect::make_gpu_seg2d(context);
        size_t hits = gpu2d->hits(vkisect::Seg2DQuery::within(a)).size();
        Clock::time_point t2 = Clock::now();
        double at_first_result = ms_since_process_start();
        gpu2d->hits(vkisect::Seg2DQuery::within(a));
        Clock::time_point t3 = Clock::now();
        std::vector<vkisect::Triangle3D> tri = {{0, 0, 0, 1, 0, 0, 0, 1, 0}};
        std::vector<vkisect::Segment3D> seg = {{0.25f, 0.25f, -1, 0.25f, 0.25f, 1}};
        auto gpu3d = vkisect::make_gpu_segtri(context);
        hits += gpu3d->closest({seg, tri}).size();
        Clock::time_point t4 = Clock::now();
        gpu3d->closest({seg, tri});
        Clock::time_point t5 = Clock::now();
        std::printf("device: %s\n", context.device().name.c_str());
        std::printf("process start to main:                  %8.1f ms (clock-tick resolution, %ld ticks/s)\n", at_main,
                    sysconf(_SC_CLK_TCK));
        std::printf("process start to first result (2D hits): %8.1f ms\n", at_first_result);
        std::printf("context creation:                        %8.1f ms\n", ms(t1 - t0));
        std::printf("context creation to first 2D result:     %8.1f ms (first query %.1f ms)\n", ms(t2 - t0),
                    ms(t2 - t1));
        std::printf("second 2D query:                         %8.1f ms\n", ms(t3 - t2));
        std::printf("first 3D query (closest):                %8.1f ms\n", ms(t4 - t3));
        std::printf("second 3D query:                         %8.1f ms\n", ms(t5 - t4));
        return hits == 2 ? 0 : 1;
    } catch (const vkisect::Error& e) {
        std::fprintf(stderr, "first_query: %s\n", e.what());
        return 1;
    }
}
