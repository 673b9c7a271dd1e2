// The CSV reader's rules and its error messages (file and line named).
#include "csv_input.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace vkisect::tools {
namespace {

std::vector<float> parse(const std::string& text) { return parse_number_rows(text, "in.csv", 4, "x0,y0,x1,y1"); }

std::string error_of(const std::string& text)
{
    try {
        parse(text);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(CsvInput, HeaderCommentsBlankLinesAndCrlf)
{
    std::vector<float> v = parse("x0,y0,x1,y1\r\n# a comment\r\n\r\n  1, 2 ,3,4\r\n   # indented comment\n+5,-6,7e-1,.5\n");
    EXPECT_EQ(v, (std::vector<float>{1, 2, 3, 4, 5, -6, 0.7f, 0.5f}));
}

TEST(CsvInput, NumbersParseToTheNearestFloat)
{
    std::vector<float> v = parse("0.1,16777217,1e-40,-0\n");
    EXPECT_EQ(v[0], 0.1f);
    EXPECT_EQ(v[1], 16777216.0f);
    EXPECT_EQ(v[2], 1e-40f);
    EXPECT_TRUE(std::signbit(v[3]));
}

TEST(CsvInput, EmptyAndHeaderOnlyInputsAreEmpty)
{
    EXPECT_TRUE(parse("").empty());
    EXPECT_TRUE(parse("x0,y0,x1,y1\n").empty());
    EXPECT_TRUE(parse("# nothing\n\n").empty());
}

TEST(CsvInput, ErrorsNameFileLineAndColumn)
{
    EXPECT_EQ(error_of("x0,y0,x1,y1\n1,2,3,4\n1,2,3\n"), "in.csv:3: expected 4 columns (x0,y0,x1,y1), found 3");
    EXPECT_EQ(error_of("1,2,3,4,5\n"), "in.csv:1: expected 4 columns (x0,y0,x1,y1), found 5");
    EXPECT_EQ(error_of("1,2,3,4\n1,abc,3,4\n"), "in.csv:2: column 2: 'abc' is not a number");
    EXPECT_EQ(error_of("1,2,3,4\n1,2,,4\n"), "in.csv:2: column 3: '' is not a number");
    EXPECT_EQ(error_of("1,2,3,4\n1,2,3,4x\n"), "in.csv:2: column 4: '4x' is not a number");
    EXPECT_EQ(error_of("# c\n\n1,2,nan,4\n"), "in.csv:3: column 3: 'nan' is not a finite float (NaN, Inf or out of range)");
    EXPECT_EQ(error_of("1,2,3,-inf\n"), "in.csv:1: column 4: '-inf' is not a finite float (NaN, Inf or out of range)");
    EXPECT_EQ(error_of("1e39,2,3,4\n"), "in.csv:1: column 1: '1e39' is not a finite float (NaN, Inf or out of range)");
    // A header is only the first data line; a later non-numeric line is an error.
    EXPECT_EQ(error_of("1,2,3,4\nx0,y0,x1,y1\n"), "in.csv:2: column 1: 'x0' is not a number");
}

TEST(CsvInput, MissingFileAndDirectoryAreNamed)
{
    try {
        read_segments2d("/nonexistent/segments.csv");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "/nonexistent/segments.csv: cannot open: No such file or directory");
    }
    try {
        read_segments2d("/tmp");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "/tmp: is a directory, not a CSV file");
    }
}

} // namespace
} // namespace vkisect::tools
