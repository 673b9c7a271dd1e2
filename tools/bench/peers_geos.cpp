// The GEOS peer: a 2D set noded by GEOS's C API. Without GEOS (CMake did not
// find it), the definitions at the end only report that: have_geos() is
// false and geos_node throws.
#include "peers.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#ifdef VKISECT_BENCH_HAVE_GEOS
#include <geos_c.h>
#endif

namespace vkisect::bench {

#ifdef VKISECT_BENCH_HAVE_GEOS

namespace {

double seconds_since(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A GEOS context that keeps its last error message, for the exceptions.
class GeosContext {
public:
    GeosContext() : handle_(GEOS_init_r())
    {
        if (handle_ == nullptr) {
            throw std::runtime_error("GEOS: GEOS_init_r failed");
        }
        GEOSContext_setErrorMessageHandler_r(handle_, &GeosContext::keep, &error_);
    }
    ~GeosContext() { GEOS_finish_r(handle_); }
    GeosContext(const GeosContext&) = delete;
    GeosContext& operator=(const GeosContext&) = delete;

    GEOSContextHandle_t handle() const { return handle_; }

    [[noreturn]] void fail(const char* what) const
    {
        throw std::runtime_error(std::string("GEOS: ") + what + " failed" + (error_.empty() ? "" : ": " + error_));
    }

private:
    static void keep(const char* message, void* user) { *static_cast<std::string*>(user) = message; }

    GEOSContextHandle_t handle_;
    std::string error_;
};

// Owns one GEOS geometry (GEOSGeom_destroy_r).
class GeosGeometry {
public:
    GeosGeometry(const GeosContext& context, GEOSGeometry* g) : context_(context), g_(g) {}
    ~GeosGeometry()
    {
        if (g_ != nullptr) {
            GEOSGeom_destroy_r(context_.handle(), g_);
        }
    }
    GeosGeometry(const GeosGeometry&) = delete;
    GeosGeometry& operator=(const GeosGeometry&) = delete;
    GEOSGeometry* get() const { return g_; }

private:
    const GeosContext& context_;
    GEOSGeometry* g_;
};

} // namespace

bool have_geos() { return true; }

GeosNoding geos_node(std::span<const Segment2D> segments)
{
    GeosContext context;
    const GEOSContextHandle_t h = context.handle();
    GeosNoding result;
    result.input_lines = segments.size();

    auto start = std::chrono::steady_clock::now();
    std::vector<GEOSGeometry*> lines;
    lines.reserve(segments.size());
    try {
        for (const Segment2D& s : segments) {
            const double xy[4] = {s.x0, s.y0, s.x1, s.y1}; // float to double: exact
            GEOSCoordSequence* sequence = GEOSCoordSeq_copyFromBuffer_r(h, xy, 2, 0, 0);
            if (sequence == nullptr) {
                context.fail("GEOSCoordSeq_copyFromBuffer_r");
            }
            GEOSGeometry* line = GEOSGeom_createLineString_r(h, sequence); // owns the sequence
            if (line == nullptr) {
                context.fail("GEOSGeom_createLineString_r");
            }
            lines.push_back(line);
        }
    } catch (...) {
        for (GEOSGeometry* line : lines) {
            GEOSGeom_destroy_r(h, line);
        }
        throw;
    }
    // The collection owns its members from here on (not the array).
    GeosGeometry multi(context, GEOSGeom_createCollection_r(h, GEOS_MULTILINESTRING, lines.data(),
                                                            static_cast<unsigned>(lines.size())));
    if (multi.get() == nullptr) {
        for (GEOSGeometry* line : lines) {
            GEOSGeom_destroy_r(h, line);
        }
        context.fail("GEOSGeom_createCollection_r");
    }
    result.seconds.build = seconds_since(start);

    start = std::chrono::steady_clock::now();
    GeosGeometry noded(context, GEOSNode_r(h, multi.get()));
    result.seconds.query = seconds_since(start);
    if (noded.get() == nullptr) {
        context.fail("GEOSNode_r");
    }
    const int n = GEOSGetNumGeometries_r(h, noded.get());
    if (n < 0) {
        context.fail("GEOSGetNumGeometries_r");
    }
    result.output_lines = static_cast<size_t>(n);
    return result;
}

#else

bool have_geos() { return false; }

GeosNoding geos_node(std::span<const Segment2D>) { throw std::runtime_error("built without GEOS"); }

#endif

} // namespace vkisect::bench
