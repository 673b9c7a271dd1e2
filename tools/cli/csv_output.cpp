#include "csv_output.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

namespace vkisect::tools {

CsvWriter::~CsvWriter()
{
    if (!buffer_.empty()) {
        std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
    }
}

CsvWriter& CsvWriter::text(std::string_view s)
{
    buffer_.append(s);
    return *this;
}

CsvWriter& CsvWriter::number(float v)
{
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    buffer_.append(buf, end);
    return *this;
}

CsvWriter& CsvWriter::number(uint64_t v)
{
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    buffer_.append(buf, end);
    return *this;
}

CsvWriter& CsvWriter::end_row()
{
    buffer_.push_back('\n');
    if (buffer_.size() > (1u << 20)) {
        flush();
    }
    return *this;
}

void CsvWriter::flush()
{
    if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
        buffer_.clear();
        throw std::runtime_error(name_ + ": write failed: " + std::strerror(errno));
    }
    buffer_.clear();
    if (std::fflush(file_) != 0) {
        throw std::runtime_error(name_ + ": write failed: " + std::strerror(errno));
    }
}

void write_hits(CsvWriter& out, std::span<const Hit2D> hits, bool header)
{
    if (header) {
        out.text("a,b,kind,t,u,x,y,t_end,u_end,x_end,y_end").end_row();
    }
    for (const Hit2D& h : hits) {
        out.number(uint64_t{h.a}).comma().number(uint64_t{h.b}).comma().text(to_string(h.kind));
        for (float v : {h.t, h.u, h.x, h.y, h.t_end, h.u_end, h.x_end, h.y_end}) {
            out.comma().number(v);
        }
        out.end_row();
    }
}

void write_counts(CsvWriter& out, std::span<const uint32_t> counts, std::string_view header)
{
    out.text(header).end_row();
    for (size_t i = 0; i < counts.size(); ++i) {
        out.number(uint64_t{i}).comma().number(uint64_t{counts[i]}).end_row();
    }
}

void write_pairs(CsvWriter& out, std::span<const Kind2D> kinds, const Seg2DQuery& query)
{
    out.text("a,b,kind").end_row();
    const uint64_t n_a = query.a.size();
    const uint64_t n_b = query.self ? n_a : query.b.size();
    size_t k = 0;
    for (uint64_t i = 0; i < n_a; ++i) {
        for (uint64_t j = query.self ? i + 1 : 0; j < n_b; ++j) {
            out.number(i).comma().number(j).comma().text(to_string(kinds[k++])).end_row();
        }
    }
}

void write_segtri_hits(CsvWriter& out, std::span<const SegTriHit> hits, bool header)
{
    if (header) {
        out.text("seg,tri,kind,feature,r,s,t,x,y,z,r_end,s_end,t_end,x_end,y_end,z_end").end_row();
    }
    for (const SegTriHit& h : hits) {
        out.number(uint64_t{h.seg}).comma().number(uint64_t{h.tri}).comma().text(to_string(h.kind)).comma();
        if (h.feature != no_feature) {
            out.number(uint64_t{h.feature});
        }
        for (float v : {h.r, h.s, h.t, h.x, h.y, h.z, h.r_end, h.s_end, h.t_end, h.x_end, h.y_end, h.z_end}) {
            out.comma().number(v);
        }
        out.end_row();
    }
}

void write_segtri_pairs(CsvWriter& out, std::span<const SegTriKind> kinds, uint64_t n_triangles)
{
    out.text("seg,tri,kind").end_row();
    for (size_t k = 0; k < kinds.size(); ++k) {
        out.number(uint64_t{k / n_triangles}).comma().number(uint64_t{k % n_triangles}).comma().text(to_string(kinds[k]));
        out.end_row();
    }
}

} // namespace vkisect::tools
