// The mesh and 3D segment readers: OBJ statements, face forms, index rules,
// fan triangulation, CSV rows, and every error path (file and line named).
#include "csv_input.hpp"
#include "mesh_input.hpp"
#include "temp_dir_test.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

namespace vkisect::tools {
namespace {

namespace fs = std::filesystem;

std::vector<Triangle3D> obj(const std::string& text) { return parse_obj(text, "m.obj"); }

// Triangles as rows of 9 floats, so that EXPECT_EQ prints them.
std::vector<std::vector<float>> rows(const std::vector<Triangle3D>& triangles)
{
    std::vector<std::vector<float>> r;
    for (const Triangle3D& t : triangles) {
        r.push_back({t.x0, t.y0, t.z0, t.x1, t.y1, t.z1, t.x2, t.y2, t.z2});
    }
    return r;
}

std::vector<std::vector<float>> rows(const std::vector<Segment3D>& segments)
{
    std::vector<std::vector<float>> r;
    for (const Segment3D& s : segments) {
        r.push_back({s.x0, s.y0, s.z0, s.x1, s.y1, s.z1});
    }
    return r;
}

// Runs `read` and checks that it throws InputError whose message starts with
// `prefix` ("m.obj:4: ") and contains every one of `words`.
template <class Read>
testing::AssertionResult throws_input_error(Read read, const std::string& prefix,
                                            std::initializer_list<const char*> words)
{
    std::string message;
    try {
        read();
        return testing::AssertionFailure() << "no InputError thrown";
    } catch (const InputError& e) {
        message = e.what();
    }
    if (message.rfind(prefix, 0) != 0) {
        return testing::AssertionFailure() << "message '" << message << "' does not start with '" << prefix << "'";
    }
    for (const char* w : words) {
        if (message.find(w) == std::string::npos) {
            return testing::AssertionFailure() << "message '" << message << "' does not contain '" << w << "'";
        }
    }
    return testing::AssertionSuccess() << message;
}

testing::AssertionResult obj_error(const std::string& text, const std::string& prefix,
                                   std::initializer_list<const char*> words)
{
    return throws_input_error([&] { obj(text); }, prefix, words);
}

// The unit square's corners and a fifth point, 1-based: 1 (0,0,0) 2 (1,0,0) 3 (1,1,0) 4 (0,1,0) 5 (0.5,2,0).
const char* square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 2 0\n";

TEST(ObjInput, EveryFaceForm)
{
    std::string text = std::string(square) + "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
                                             "f 1 2 3\n"
                                             "f 1/1 2/2 4/3\n"
                                             "f 1//1 3//1 4//1\n"
                                             "f 2/1/1 3/2/1 4/3/1\n"
                                             "f 1 2/2 3//1\n"          // forms may mix within a face
                                             "f 5/-1 4//-1 3/-2/-1\n"; // vt/vn may be negative
    EXPECT_EQ(rows(obj(text)), (std::vector<std::vector<float>>{
                                   {0, 0, 0, 1, 0, 0, 1, 1, 0},
                                   {0, 0, 0, 1, 0, 0, 0, 1, 0},
                                   {0, 0, 0, 1, 1, 0, 0, 1, 0},
                                   {1, 0, 0, 1, 1, 0, 0, 1, 0},
                                   {0, 0, 0, 1, 0, 0, 1, 1, 0},
                                   {0.5f, 2, 0, 0, 1, 0, 1, 1, 0},
                               }));
}

TEST(ObjInput, NegativeIndicesAreRelativeToTheirLine)
{
    std::string text = "v 1 0 0\nv 2 0 0\nv 3 0 0\n"
                       "f -3 -2 -1\n" // 1 2 3
                       "v 4 0 0\n"
                       "f -1 -4 -2\n"               // 4 1 3
                       "f -1/-1 -2//-1 -3/-1/-1\n"; // 4 3 2
    EXPECT_EQ(rows(obj(text)), (std::vector<std::vector<float>>{
                                   {1, 0, 0, 2, 0, 0, 3, 0, 0},
                                   {4, 0, 0, 1, 0, 0, 3, 0, 0},
                                   {4, 0, 0, 3, 0, 0, 2, 0, 0},
                               }));
}

TEST(ObjInput, PositiveIndicesMayReferToLaterVertices)
{
    std::string text = "f 1 2 3\n"
                       "v 1 0 0\nv 2 0 0\n"
                       "f 4 -1 1\n" // -1 is vertex 2, defined before this line; 4 comes later
                       "v 3 0 0\nv 4 0 0\n";
    EXPECT_EQ(rows(obj(text)), (std::vector<std::vector<float>>{
                                   {1, 0, 0, 2, 0, 0, 3, 0, 0},
                                   {4, 0, 0, 2, 0, 0, 1, 0, 0},
                               }));
}

TEST(ObjInput, PolygonsAreFanTriangulatedInFileOrder)
{
    EXPECT_EQ(rows(obj(std::string(square) + "f 1 2 3 4\n")), (std::vector<std::vector<float>>{
                                                                  {0, 0, 0, 1, 0, 0, 1, 1, 0},
                                                                  {0, 0, 0, 1, 1, 0, 0, 1, 0},
                                                              }));
    EXPECT_EQ(rows(obj(std::string(square) + "f 2 3 5 4 1\n")), (std::vector<std::vector<float>>{
                                                                    {1, 0, 0, 1, 1, 0, 0.5f, 2, 0},
                                                                    {1, 0, 0, 0.5f, 2, 0, 0, 1, 0},
                                                                    {1, 0, 0, 0, 1, 0, 0, 0, 0},
                                                                }));
    // Faces keep file order, and each face's fan its own order.
    EXPECT_EQ(rows(obj(std::string(square) + "f 3 4 1\nf 1 2 3 4\n")), (std::vector<std::vector<float>>{
                                                                           {1, 1, 0, 0, 1, 0, 0, 0, 0},
                                                                           {0, 0, 0, 1, 0, 0, 1, 1, 0},
                                                                           {0, 0, 0, 1, 1, 0, 0, 1, 0},
                                                                       }));
}

TEST(ObjInput, OtherStatementsCommentsAndBlankLinesAreIgnored)
{
    std::string text = "# exported by hand\n"
                       "mtllib scene.mtl\n"
                       "o thing\n"
                       "g group one\n"
                       "s 1\n"
                       "usemtl red\n"
                       "\n"
                       "   \n"
                       "v 0 0 0 1.0   # w is ignored\n"
                       "v 1 0 0\n"
                       "vt 0.5 0.5\n"
                       "vn 0 0 1\n"
                       "vp 0.1 0.2\n"
                       "v 0 1 0#no space before the comment\n"
                       "l 1 2\n"
                       "p 1\n"
                       "curv2 1 2\n" // unknown statements too
                       "  f 1 2 3 # a comment after a face\n"
                       "#f 1 1 1\n"
                       "    # f 2 2 2\n";
    EXPECT_EQ(rows(obj(text)), (std::vector<std::vector<float>>{{0, 0, 0, 1, 0, 0, 0, 1, 0}}));
}

TEST(ObjInput, CrlfTabsAndNumberForms)
{
    std::string text = "# c\r\nv\t+1e0\t-2.5 .25\r\nv 0.1 1e-40 -0\r\n\r\nv 16777217 3E2 7 2\r\n"
                       "f\t1/1/1\t2//2 3\r\n"
                       "f 1 2 3"; // no final line end
    std::vector<Triangle3D> t = obj(text);
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(rows(t)[0], (std::vector<float>{1, -2.5f, 0.25f, 0.1f, 1e-40f, -0.0f, 16777216.0f, 300, 7}));
    EXPECT_TRUE(std::signbit(t[0].z1));
    EXPECT_EQ(rows(t)[1], rows(t)[0]);
}

TEST(ObjInput, BackslashContinuesALine)
{
    std::string text = "v 0 0 \\\n0\n"
                       "v 1 0 0\r\n"
                       "v 0 1 0\n"
                       "f 1 \\\r\n 2 \\\n\t3 \\\n"
                       "# a comment ending in a backslash continues nothing \\\n"
                       "f 3 2 1\n";
    EXPECT_EQ(rows(obj(text)), (std::vector<std::vector<float>>{
                                   {0, 0, 0, 1, 0, 0, 0, 1, 0},
                                   {0, 1, 0, 1, 0, 0, 0, 0, 0},
                               }));
    // A '\' on the last line ends the statement.
    EXPECT_EQ(obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 \\").size(), 1u);
    // Errors name the line where the statement starts; later lines keep their numbers.
    EXPECT_TRUE(obj_error("v 0 0 0\nv 1 \\\n0 \\\n0 0 0\n", "m.obj:2: ", {"vertex has 5 coordinates"}));
    EXPECT_TRUE(obj_error("v 0 0 \\\n0\nv 1 0 0\nv 2 \\\n 0\n", "m.obj:4: ", {"vertex has 2 coordinates"}));
}

TEST(ObjInput, EmptyFileIsAnEmptyMeshButAFileWithoutFacesIsAnError)
{
    EXPECT_TRUE(obj("").empty());
    EXPECT_TRUE(obj("# only comments\n\n  \t\r\n# and blank lines\n").empty());
    EXPECT_TRUE(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "m.obj: ", {"no triangles", "3 vertices", "no faces"}));
    EXPECT_TRUE(obj_error("o nothing\n", "m.obj: ", {"no triangles"}));
}

TEST(ObjInput, IndexOutOfRange)
{
    std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    EXPECT_TRUE(obj_error(three + "f 1 2 12\n",
                          "m.obj:4: ", {"face vertex 3 refers to vertex 12", "the file defines 3 vertices"}));
    // Forward references are checked against the whole file's count, in file order.
    EXPECT_TRUE(obj_error("f 1 2 3\n" + three + "f 1 2 3 4 5\nv 1 1 1\nf 1 2 6 4\n",
                          "m.obj:5: ", {"face vertex 5 refers to vertex 5", "the file defines 4 vertices"}));
    EXPECT_TRUE(obj_error("v 0 0 0\nf 1 1 2\n", "m.obj:2: ", {"refers to vertex 2", "defines 1 vertex"}));
    // Negative references count the vertices defined before the line.
    EXPECT_TRUE(obj_error(three + "f 1 -4 2\n", "m.obj:4: ",
                          {"face vertex 2 refers to vertex -4", "only 3 vertices are defined before this line"}));
    EXPECT_TRUE(obj_error("v 0 0 0\nf -1 -1 -2\nv 1 0 0\n",
                          "m.obj:2: ", {"face vertex 3 refers to vertex -2", "only 1 vertex is defined"}));
    EXPECT_TRUE(
        obj_error("f -1 -2 -3\n" + three, "m.obj:1: ", {"face vertex 1 refers to vertex -1", "only 0 vertices"}));
    EXPECT_TRUE(
        obj_error(three + "f 1 2 -9223372036854775808\n", "m.obj:4: ", {"refers to vertex -9223372036854775808"}));
}

TEST(ObjInput, IndexZero)
{
    std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    EXPECT_TRUE(obj_error(three + "f 0 1 2\n", "m.obj:4: ", {"face vertex 1", "index 0", "start at 1"}));
    EXPECT_TRUE(obj_error(three + "\nf 1 2 0//1\n", "m.obj:5: ", {"face vertex 3", "index 0"}));
    EXPECT_TRUE(obj_error(three + "f 1 -0 2\n", "m.obj:4: ", {"face vertex 2", "index 0"}));
}

TEST(ObjInput, FaceWithFewerThanThreeVertices)
{
    std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    EXPECT_TRUE(obj_error(three + "f 1 2\n", "m.obj:4: ", {"face has 2 vertices", "at least 3"}));
    EXPECT_TRUE(obj_error(three + "f 1 2 3\r\nf 3   # f 1 2\r\n", "m.obj:5: ", {"face has 1 vertex,", "at least 3"}));
    EXPECT_TRUE(obj_error("f\n", "m.obj:1: ", {"face has 0 vertices"}));
}

TEST(ObjInput, VertexWithTheWrongNumberOfCoordinates)
{
    EXPECT_TRUE(obj_error("v 1 2\n", "m.obj:1: ", {"vertex has 2 coordinates", "expected 3 or 4"}));
    EXPECT_TRUE(obj_error("# c\nv 1 2 3 4 5\n", "m.obj:2: ", {"vertex has 5 coordinates", "expected 3 or 4"}));
    EXPECT_TRUE(obj_error("v 1 2 3\nv\n", "m.obj:2: ", {"vertex has 0 coordinates"}));
    EXPECT_TRUE(obj_error("v 1\n", "m.obj:1: ", {"vertex has 1 coordinate,"}));
}

TEST(ObjInput, NonFiniteCoordinates)
{
    const char* not_finite = "is not a finite float (NaN, Inf or out of range)";
    EXPECT_TRUE(obj_error("v nan 0 0\n", "m.obj:1: ", {"vertex coordinate 1", "'nan'", not_finite}));
    EXPECT_TRUE(obj_error("v 0 0 0\nv 0 -inf 0\n", "m.obj:2: ", {"vertex coordinate 2", "'-inf'", not_finite}));
    EXPECT_TRUE(obj_error("v 0 0 1e39\n", "m.obj:1: ", {"vertex coordinate 3", "'1e39'", not_finite}));
    EXPECT_TRUE(obj_error("v 0 0 -3.5e38\n", "m.obj:1: ", {"vertex coordinate 3", not_finite}));
    EXPECT_TRUE(obj_error("v 0 0 0 Infinity\n", "m.obj:1: ", {"vertex coordinate 4", "'Infinity'", not_finite}));
}

TEST(ObjInput, MalformedNumbers)
{
    EXPECT_TRUE(obj_error("v 1 2 3x\n", "m.obj:1: ", {"vertex coordinate 3", "'3x'", "is not a number"}));
    EXPECT_TRUE(obj_error("v 1 abc 3\n", "m.obj:1: ", {"vertex coordinate 2", "'abc'", "is not a number"}));
    EXPECT_TRUE(obj_error("v 1,2,3 4 5\n", "m.obj:1: ", {"vertex coordinate 1", "'1,2,3'", "is not a number"}));
    EXPECT_TRUE(obj_error("v 1 2 3 w\n", "m.obj:1: ", {"vertex coordinate 4", "'w'", "is not a number"}));
    EXPECT_TRUE(obj_error("v 1 2 ++3\n", "m.obj:1: ", {"vertex coordinate 3", "'++3'"}));
}

TEST(ObjInput, MalformedReferences)
{
    std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (const char* bad : {"a", "3/", "3//", "/3", "//3", "3/x", "3/1/x", "3/1/", "3/1/2/4", "3///4", "1.5", "3/1.0",
                            "+3", "3e0", "0x3", "99999999999999999999"}) {
        SCOPED_TRACE(bad);
        EXPECT_TRUE(obj_error(three + "f 1 2 " + bad + "\n", "m.obj:4: ",
                              {"face vertex 3", (std::string("'") + bad + "'").c_str(), "is not a vertex reference"}));
    }
}

using MeshFiles = vkisect::test::TempDirTest;

const char* quad_obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
const std::vector<std::vector<float>> quad_triangles = {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}};

TEST_F(MeshFiles, ObjExtensionInAnyCaseIsReadAsObj)
{
    EXPECT_EQ(rows(read_triangles(file("quad.obj", quad_obj))), quad_triangles);
    EXPECT_EQ(rows(read_triangles(file("QUAD.OBJ", quad_obj))), quad_triangles);
    EXPECT_EQ(rows(read_triangles(file("quad.Obj", quad_obj))), quad_triangles);
    EXPECT_EQ(rows(read_obj(file("quad.mesh", quad_obj))), quad_triangles);
    EXPECT_TRUE(read_triangles(file("empty.obj", "")).empty());
    std::string bad = file("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
    EXPECT_TRUE(throws_input_error([&] { read_triangles(bad); },
                                   bad + ":3: ", {"face vertex 3 refers to vertex 3", "defines 2 vertices"}));
}

TEST_F(MeshFiles, OtherExtensionsAreReadAsCsv)
{
    std::string good = file("tris.csv", "x0,y0,z0,x1,y1,z1,x2,y2,z2\r\n"
                                        "# comment\n"
                                        "0,0,0, 1,0,0, 0,1,0\n"
                                        "\n"
                                        "1.5,-2,+3,4,5,6,7,8,9e1\n");
    EXPECT_EQ(rows(read_triangles(good)),
              (std::vector<std::vector<float>>{{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1.5f, -2, 3, 4, 5, 6, 7, 8, 90}}));
    EXPECT_TRUE(read_triangles(file("header_only.csv", "x0,y0,z0,x1,y1,z1,x2,y2,z2\n")).empty());
    // An OBJ text under another extension is CSV, and so an error.
    std::string obj_text = file("quad.txt", quad_obj);
    EXPECT_TRUE(throws_input_error([&] { read_triangles(obj_text); }, obj_text + ":2: ", {"expected 9 columns"}));
    // A name that merely contains "obj" is CSV too.
    std::string objcsv = file("obj.csv", "0,0,0,1,0,0,0,1,0\n");
    EXPECT_EQ(read_triangles(objcsv).size(), 1u);
}

TEST_F(MeshFiles, CsvTriangleErrorsNameTheLine)
{
    std::string short_row = file("short.csv", "x0,y0,z0,x1,y1,z1,x2,y2,z2\n0,0,0,1,0,0,0,1,0\n0,0,0,1,0,0,0,1\n");
    try {
        read_triangles(short_row);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), short_row + ":3: expected 9 columns (x0,y0,z0,x1,y1,z1,x2,y2,z2), found 8");
    }
    std::string long_row = file("long.csv", "0,0,0,1,0,0,0,1,0,7\n");
    EXPECT_TRUE(
        throws_input_error([&] { read_triangles(long_row); }, long_row + ":1: ", {"expected 9 columns", "found 10"}));
    std::string nan_row = file("nan.csv", "0,0,0,1,0,0,0,1,0\n\n0,0,0,1,0,nan,0,1,0\n");
    EXPECT_TRUE(throws_input_error([&] { read_triangles(nan_row); },
                                   nan_row + ":3: ", {"column 6", "'nan'", "not a finite float"}));
    std::string word = file("word.csv", "0,0,0,1,0,0,0,1,zero\n");
    EXPECT_TRUE(
        throws_input_error([&] { read_triangles(word); }, word + ":1: ", {"column 9", "'zero' is not a number"}));
}

TEST_F(MeshFiles, Segments3d)
{
    std::string good = file("segs.csv", "x0,y0,z0,x1,y1,z1\r\n0,0,-1,0,0,1\r\n# c\n1.5, 2, 3, 4, 5, +6e-1\n");
    EXPECT_EQ(rows(read_segments3d(good)),
              (std::vector<std::vector<float>>{{0, 0, -1, 0, 0, 1}, {1.5f, 2, 3, 4, 5, 0.6f}}));
    EXPECT_TRUE(read_segments3d(file("empty.csv", "")).empty());
    std::string four = file("four.csv", "0,0,0,1,1,1\n0,0,1,1\n");
    try {
        read_segments3d(four);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), four + ":2: expected 6 columns (x0,y0,z0,x1,y1,z1), found 4");
    }
    std::string inf_row = file("inf.csv", "0,0,0,1,1,inf\n");
    EXPECT_TRUE(
        throws_input_error([&] { read_segments3d(inf_row); }, inf_row + ":1: ", {"column 6", "not a finite float"}));
    std::string word = file("word.csv", "0,0,0,1,1,1\n0,0,0,1,x,1\n");
    EXPECT_TRUE(throws_input_error([&] { read_segments3d(word); }, word + ":2: ", {"column 5", "'x' is not a number"}));
}

TEST_F(MeshFiles, MissingFilesAndDirectoriesAreNamed)
{
    for (const char* missing : {"/nonexistent/mesh.obj", "/nonexistent/mesh.OBJ", "/nonexistent/mesh.csv"}) {
        SCOPED_TRACE(missing);
        EXPECT_TRUE(throws_input_error([&] { read_triangles(missing); }, std::string(missing) + ": ",
                                       {"cannot open", "No such file or directory"}));
    }
    EXPECT_TRUE(
        throws_input_error([] { read_obj("/nonexistent/mesh.txt"); }, "/nonexistent/mesh.txt: ", {"cannot open"}));
    EXPECT_TRUE(throws_input_error([] { read_segments3d("/nonexistent/segs.csv"); },
                                   "/nonexistent/segs.csv: ", {"cannot open"}));
    fs::create_directories(dir_ / "dir.obj");
    std::string dir = (dir_ / "dir.obj").string();
    EXPECT_TRUE(throws_input_error([&] { read_triangles(dir); }, dir + ": ", {"is a directory, not an OBJ file"}));
}

} // namespace
} // namespace vkisect::tools
