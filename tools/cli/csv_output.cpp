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

void write_hits(CsvWriter& out, std::span<const Hit2D> hits)
{
    out.text("a,b,kind,t,u,x,y,t_end,u_end,x_end,y_end").end_row();
    for (const Hit2D& h : hits) {
        out.number(uint64_t{h.a}).comma().number(uint64_t{h.b}).comma().text(to_string(h.kind));
        for (float v : {h.t, h.u, h.x, h.y, h.t_end, h.u_end, h.x_end, h.y_end}) {
            out.comma().number(v);
        }
        out.end_row();
    }
}

void write_counts(CsvWriter& out, std::span<const uint32_t> counts)
{
    out.text("a,hits").end_row();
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

} // namespace vkisect::tools
