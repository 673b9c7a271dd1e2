// CSV output of the CLI. Floats are written in the shortest form that reads
// back to the same float (std::to_chars).
#pragma once

#include <vkisect/seg2d.hpp>
#include <vkisect/segtri.hpp>

#include <cstdio>
#include <span>
#include <string>

namespace vkisect::tools {

// Buffered writer to a FILE*; throws std::runtime_error naming `name` on a write error.
class CsvWriter {
public:
    CsvWriter(std::FILE* file, std::string name) : file_(file), name_(std::move(name)) {}
    ~CsvWriter();
    CsvWriter& text(std::string_view s);
    CsvWriter& number(float v);
    CsvWriter& number(uint64_t v);
    CsvWriter& comma() { return text(","); }
    CsvWriter& end_row();
    void flush();

private:
    std::FILE* file_;
    std::string name_;
    std::string buffer_;
};

// hits: a,b,kind,t,u,x,y,t_end,u_end,x_end,y_end (the header row where `header`)
void write_hits(CsvWriter& out, std::span<const Hit2D> hits, bool header = true);
// One number per row of A: `header` is "a,hits" (2D count), "seg,hits" (3D
// count) or "seg,hit" (3D any).
void write_counts(CsvWriter& out, std::span<const uint32_t> counts, std::string_view header);
// pairs: a,b,kind for every pair, in the order of Seg2DBackend::pairs()
void write_pairs(CsvWriter& out, std::span<const Kind2D> kinds, const Seg2DQuery& query);

// 3D hits and closest: seg,tri,kind,feature,r,s,t,x,y,z,r_end,s_end,t_end,x_end,y_end,z_end
// (feature: the edge or vertex index, empty for other kinds; the header row where `header`)
void write_segtri_hits(CsvWriter& out, std::span<const SegTriHit> hits, bool header = true);
// 3D pairs: seg,tri,kind for every pair, row-major
void write_segtri_pairs(CsvWriter& out, std::span<const SegTriKind> kinds, uint64_t n_triangles);

} // namespace vkisect::tools
