// vkisect-view without a window: off-screen screenshots of small scenes with
// known intersections, checked pixel by pixel where the view transforms
// (tools/view/fit_to_view.hpp, orbit_camera.hpp) put each hit, segment and
// empty spot; closest hits only (2D rows of A cut at their first hit); the
// built-in scenes, the visibility scene against a direct closest() query;
// bad files, bad usage and a missing display. Run with the validation layer
// on: any message fails the viewer.
// (The window itself runs under Xvfb in test_view_window.cmake.)
#include "gpu_fixture.hpp"
#include "temp_dir_test.hpp"

#include "fit_to_view.hpp"
#include "orbit_camera.hpp"
#include "palette.hpp"
#include "view_scene.hpp"

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include <gtest/gtest.h>

#include <glm/vec4.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace vkisect::view {

// For gtest's messages.
std::ostream& operator<<(std::ostream& os, const Rgba8& c)
{
    return os << "(" << int(c.r) << ", " << int(c.g) << ", " << int(c.b) << ", " << int(c.a) << ")";
}

} // namespace vkisect::view

namespace {

using vkisect::Segment2D;
using vkisect::Segment3D;
using vkisect::Triangle3D;
using vkisect::view::Rgba8;
namespace palette = vkisect::view::palette;

struct Outcome {
    int status;
    std::string out;
    std::string err;
};

struct Image {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;

    Rgba8 at(int x, int y) const
    {
        const uint8_t* p = &rgba[(size_t(y) * width + x) * 4];
        return {p[0], p[1], p[2], p[3]};
    }
};

const int width = 400;
const int height = 300;
const std::string size_option = " --size 400x300";

class ViewScreenshot : public vkisect::test::TempDirTest {
protected:
    // The viewer with `args`; `env` goes before it (e.g. "env -u DISPLAY").
    Outcome run(const std::string& args, const std::string& env = "")
    {
        std::filesystem::path out = dir_ / "stdout.txt";
        std::filesystem::path err = dir_ / "stderr.txt";
        std::string command = env + " " + VKISECT_VIEW + " " + args + " >" + out.string() + " 2>" + err.string() +
                              " </dev/null";
        int raw = std::system(command.c_str());
        return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
    }

    // Runs the viewer for a screenshot (which must succeed, validation
    // silent) and reads the PNG back.
    Image screenshot(const std::string& args, Outcome* outcome = nullptr)
    {
        std::string png = (dir_ / "shot.png").string();
        Outcome r = run(args + " --screenshot " + png + size_option);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.err.find("validation"), std::string::npos) << r.err;
        if (outcome != nullptr) {
            *outcome = r;
        }
        Image image;
        int channels = 0;
        std::unique_ptr<stbi_uc, void (*)(void*)> data(stbi_load(png.c_str(), &image.width, &image.height, &channels, 4),
                                                       stbi_image_free);
        EXPECT_NE(data, nullptr) << png << ": " << stbi_failure_reason();
        if (data) {
            image.rgba.assign(data.get(), data.get() + size_t(image.width) * image.height * 4);
        }
        return image;
    }

    static std::string csv(const std::vector<Segment2D>& rows)
    {
        std::string text = "x0,y0,x1,y1\n";
        for (const Segment2D& s : rows) {
            text += std::to_string(s.x0) + "," + std::to_string(s.y0) + "," + std::to_string(s.x1) + "," +
                    std::to_string(s.y1) + "\n";
        }
        return text;
    }
};

// The pixel a world point of a 2D scene falls in.
struct Pixel {
    int x, y;
};
Pixel pixel_of(const vkisect::view::ViewTransform2D& t, double x, double y)
{
    return {int(std::floor(t.pixel_x(x))), int(std::floor(t.pixel_y(y)))};
}

// A: two segments crossed by B's first (two crosses), a T-junction (B's
// second ends on A's first), and collinear A2 and B2 sharing [5, 7] x {-1.5}.
const std::vector<Segment2D> scene_a = {{0, 0, 8, 0}, {0, 2, 8, 6}, {4, -1.5f, 7, -1.5f}};
const std::vector<Segment2D> scene_b = {{2, -2, 2, 4}, {6, 0, 6, 3}, {5, -1.5f, 8, -1.5f}};

TEST_F(ViewScreenshot, HitsSegmentsOverlapsAndBackgroundWhereTheFitPutsThem)
{
    std::string a = file("a.csv", csv(scene_a));
    std::string b = file("b.csv", csv(scene_b));
    Outcome r;
    Image image = screenshot("seg2d " + a + " " + b + " --verbose", &r);
    ASSERT_EQ(image.width, width);
    ASSERT_EQ(image.height, height);
    EXPECT_NE(r.out.find("vkisect-view: 4 hits\n"), std::string::npos) << r.out;

    // The transform the viewer used is the documented fit, to the last digit.
    auto t = vkisect::view::fit_to_view(vkisect::view::bounds_of(scene_a, scene_b), width, height);
    char expected[256];
    std::snprintf(expected, sizeof expected, "view: pixel_x = %.17g + %.17g * x, pixel_y = %.17g - %.17g * y (400x300)",
                  t.offset_x, t.scale, t.offset_y, t.scale);
    EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;

    struct Expect {
        const char* what;
        double x, y;
        Rgba8 colour;
    };
    const Expect checks[] = {
        {"cross A0 x B0", 2, 0, palette::hit_cross},
        {"cross A1 x B0", 2, 3, palette::hit_cross},
        {"T-junction B1 on A0", 6, 0, palette::hit_touch},
        {"overlap A2 x B2 starts", 5, -1.5, palette::hit_overlap},
        {"overlap A2 x B2, inside the shared part", 6.2, -1.5, palette::overlap_band},
        {"A0 between its hits", 4, 0, palette::segments_a},
        {"A1 away from hits", 5, 4.5, palette::segments_a},
        {"B0 away from hits", 2, -1, palette::segments_b},
        {"B1 away from hits", 6, 2, palette::segments_b},
        {"A2 before the overlap", 4.4, -1.5, palette::segments_a},
        {"B2 after the overlap", 7.6, -1.5, palette::segments_b},
        {"far from every segment", 3.5, -0.75, palette::background},
        {"far from every segment", 7, 2, palette::background},
    };
    for (const Expect& e : checks) {
        Pixel p = pixel_of(t, e.x, e.y);
        EXPECT_EQ(image.at(p.x, p.y), e.colour) << e.what << " at (" << e.x << ", " << e.y << ") = pixel (" << p.x
                                                << ", " << p.y << ")";
    }
    EXPECT_EQ(image.at(1, 1), palette::background) << "the image's corner";

    // Overlaps are drawn thicker than segments: 2.6 pixels off the line is
    // on the overlap's band, but off the plain segment's line.
    Pixel band = pixel_of(t, 6.2, -1.5);
    Pixel line = pixel_of(t, 4.4, -1.5);
    double centre_y = t.pixel_y(-1.5);
    int above = int(std::floor(centre_y - 2.6));
    ASSERT_EQ(band.y, line.y);
    EXPECT_LT(centre_y - (above + 0.5), 3.5);
    EXPECT_EQ(image.at(band.x, above), palette::overlap_band);
    EXPECT_EQ(image.at(line.x, above), palette::background);
}

TEST_F(ViewScreenshot, RaysAreDrawnToTheViewsEdge)
{
    // A ray along y = 0 from the origin, crossing B's vertical segment at x = 2.
    std::vector<Segment2D> a = {{0, 0, 1, 0}};
    std::vector<Segment2D> b = {{2, -1, 2, 1}};
    Image image = screenshot("seg2d " + file("a.csv", csv(a)) + " " + file("b.csv", csv(b)) + " --rays");
    ASSERT_EQ(image.width, width);
    auto t = vkisect::view::fit_to_view(vkisect::view::bounds_of(a, b), width, height);
    Pixel hit = pixel_of(t, 2, 0);
    EXPECT_EQ(image.at(hit.x, hit.y), palette::hit_cross);
    Pixel on_ray = pixel_of(t, 1.5, 0);
    EXPECT_EQ(image.at(on_ray.x, on_ray.y), palette::segments_a);
    EXPECT_EQ(image.at(width - 1, on_ray.y), palette::segments_a) << "the ray reaches the image's right edge";
    EXPECT_EQ(image.at(0, on_ray.y), palette::background) << "nothing behind the ray's origin";
}

// Rays from the origin: right, crossing B0 at x = 2 and then B1 at x = 4;
// up, crossing B2 at y = 3; left, meeting nothing; down, touching B3's
// endpoint (0, -2).
const std::vector<Segment2D> rays_out = {{0, 0, 1, 0}, {0, 0, 0, 1}, {0, 0, -1, 0}, {0, 0, 0, -1}};
const std::vector<Segment2D> walls = {{2, -1, 2, 1}, {4, -1, 4, 1}, {-1, 3, 1, 3}, {0, -2, 1, -2}};

TEST_F(ViewScreenshot, ClosestHitsOnlyEndEachRayAtItsFirstHit)
{
    std::string a = file("a.csv", csv(rays_out));
    std::string b = file("b.csv", csv(walls));
    auto t = vkisect::view::fit_to_view(vkisect::view::bounds_of(rays_out, walls), width, height);
    struct Expect {
        const char* what;
        double x, y;
        Rgba8 closest_only, every_hit;
    };
    const Expect checks[] = {
        {"right ray before its first hit", 1, 0, palette::segments_a, palette::segments_a},
        {"right ray's closest hit", 2, 0, palette::hit_cross, palette::hit_cross},
        {"right ray between its hits", 3, 0, palette::background, palette::segments_a},
        {"right ray's second hit", 4, 0, palette::segments_b, palette::hit_cross},
        {"up ray before its hit", 0, 1.5, palette::segments_a, palette::segments_a},
        {"up ray's closest hit", 0, 3, palette::hit_cross, palette::hit_cross},
        {"up ray past its hit", 0, 3.2, palette::background, palette::segments_a},
        {"down ray before its hit", 0, -1, palette::segments_a, palette::segments_a},
        {"down ray's closest hit, a touch", 0, -2, palette::hit_touch, palette::hit_touch},
        {"left ray, no hit", -1.5, 0, palette::segments_a, palette::segments_a},
    };
    for (bool closest : {true, false}) {
        SCOPED_TRACE(closest ? "--closest" : "every hit");
        Outcome r;
        Image image = screenshot("seg2d " + a + " " + b + " --rays" + (closest ? " --closest" : ""), &r);
        ASSERT_EQ(image.width, width);
        EXPECT_NE(r.out.find("vkisect-view: 4 hits\n"), std::string::npos) << r.out;
        EXPECT_EQ(r.out.find("closest hits (of") != std::string::npos, closest) << r.out;
        if (closest) {
            EXPECT_NE(r.out.find("vkisect-view: 3 closest hits (of 4 rays)\n"), std::string::npos) << r.out;
        }
        for (const Expect& e : checks) {
            Pixel p = pixel_of(t, e.x, e.y);
            EXPECT_EQ(image.at(p.x, p.y), closest ? e.closest_only : e.every_hit)
                << e.what << " at (" << e.x << ", " << e.y << ") = pixel (" << p.x << ", " << p.y << ")";
        }
        Pixel left = pixel_of(t, -1, 0);
        EXPECT_EQ(image.at(0, left.y), palette::segments_a) << "the ray without a hit reaches the image's left edge";
    }

    // Clicking: the right ray's closest hit is printed; with closest hits
    // only, nothing is drawn between its hits to pick.
    Outcome r;
    screenshot("seg2d " + a + " " + b + " --rays --closest --click " + std::to_string(t.pixel_x(1)) + "," +
                   std::to_string(t.pixel_y(0)),
               &r);
    EXPECT_NE(r.out.find("A 0 (0, 0)-(1, 0) (ray): 2 hits, the closest B 0 at t = 2\n"
                         "  A 0 x B 0: cross at (2, 0), t = 2, u = 0.5\n"
                         "  A 0 x B 1: cross at (4, 0), t = 4, u = 0.5\n"),
              std::string::npos)
        << r.out;
    std::string between = std::to_string(t.pixel_x(3)) + "," + std::to_string(t.pixel_y(0));
    screenshot("seg2d " + a + " " + b + " --rays --closest --click " + between, &r);
    EXPECT_NE(r.out.find("vkisect-view: no segment within 6 pixels"), std::string::npos) << r.out;
    screenshot("seg2d " + a + " " + b + " --rays --click " + between, &r);
    EXPECT_NE(r.out.find("A 0 (0, 0)-(1, 0) (ray): 2 hits\n"), std::string::npos) << r.out;
}

TEST_F(ViewScreenshot, VisibilitySceneMatchesTheClosestQuery)
{
    // The scene the viewer builds, and its closest hits from the library's
    // GPU backend directly.
    vkisect::view::ViewScene scene = vkisect::view::visibility_scene();
    ASSERT_EQ(scene.a.size(), 720u);
    ASSERT_TRUE(scene.rays);
    ASSERT_FALSE(scene.self);
    std::vector<vkisect::Hit2D> closest = vkisect::make_gpu_seg2d(vkisect::test::shared_context())
                                              ->closest(vkisect::Seg2DQuery::between(scene.a, scene.b, true));
    EXPECT_TRUE(vkisect::test::shared_context().validation_messages().empty());
    ASSERT_GT(closest.size(), 600u) << "most rays meet a wall";
    ASSERT_LT(closest.size(), 720u) << "some leave through the door or the window";

    Outcome r;
    Image image = screenshot("--visibility", &r);
    ASSERT_EQ(image.width, width);
    EXPECT_NE(r.out.find("built-in visibility scene: 720 rays"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("vkisect-view: " + std::to_string(closest.size()) + " closest hits (of 720 rays)\n"),
              std::string::npos)
        << r.out;

    // Outside the room (the outline [0, 12] x [0, 9], 3 pixels off it) only
    // the rays without a closest hit are drawn: every other ray ends on a
    // wall inside.
    auto t = vkisect::view::fit_to_view(vkisect::view::bounds_of(scene.a, scene.b), width, height);
    std::vector<bool> hits_wall(scene.a.size(), false);
    for (const vkisect::Hit2D& h : closest) {
        hits_wall[h.a] = true;
    }
    auto near_escaping_ray = [&](double px, double py) {
        for (size_t i = 0; i < scene.a.size(); ++i) {
            if (hits_wall[i]) {
                continue;
            }
            const Segment2D& s = scene.a[i];
            double ox = t.pixel_x(s.x0), oy = t.pixel_y(s.y0);
            double dx = t.pixel_x(s.x1) - ox, dy = t.pixel_y(s.y1) - oy;
            double along = ((px - ox) * dx + (py - oy) * dy) / (dx * dx + dy * dy);
            double cx = ox + std::max(along, 0.0) * dx - px, cy = oy + std::max(along, 0.0) * dy - py;
            if (std::hypot(cx, cy) <= 1.5) {
                return true;
            }
        }
        return false;
    };
    const double margin = 3;
    size_t outside_on_rays = 0, stray = 0, markers = 0;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            Rgba8 c = image.at(x, y);
            markers += c == palette::hit_cross ? 1 : 0;
            double px = x + 0.5, py = y + 0.5;
            bool outside = px < t.pixel_x(0) - margin || px > t.pixel_x(12) + margin || py > t.pixel_y(0) + margin ||
                           py < t.pixel_y(9) - margin;
            if (outside && c == palette::segments_a) {
                if (near_escaping_ray(px, py)) {
                    ++outside_on_rays;
                } else if (++stray <= 5) {
                    ADD_FAILURE() << "a ray drawn outside the room at pixel (" << x << ", " << y << ")";
                }
            }
        }
    }
    EXPECT_EQ(stray, 0u);
    EXPECT_GT(outside_on_rays, 100u) << "the rays through the door and the window reach the image's edge";
    EXPECT_GT(markers, 100u) << "the closest hits' markers";
    Pixel origin = pixel_of(t, scene.a[0].x0, scene.a[0].y0);
    EXPECT_EQ(image.at(origin.x, origin.y), palette::segments_a) << "the viewpoint";
}

TEST_F(ViewScreenshot, ClickPrintsTheSegmentsHits)
{
    std::string a = file("a.csv", csv(scene_a));
    std::string b = file("b.csv", csv(scene_b));
    auto t = vkisect::view::fit_to_view(vkisect::view::bounds_of(scene_a, scene_b), width, height);
    Outcome r;
    // Halfway between B0's two crosses.
    screenshot("seg2d " + a + " " + b + " --click " + std::to_string(t.pixel_x(2)) + "," + std::to_string(t.pixel_y(1.5)),
               &r);
    EXPECT_NE(r.out.find("B 0 (2, -2)-(2, 4): 2 hits\n"
                         "  A 0 x B 0: cross at (2, 0), t = 0.25, u = 0.333333\n"
                         "  A 1 x B 0: cross at (2, 3), t = 0.25, u = 0.833333\n"),
              std::string::npos)
        << r.out;
    // Nothing there.
    screenshot("seg2d " + a + " " + b + " --click 2,2", &r);
    EXPECT_NE(r.out.find("vkisect-view: no segment within 6 pixels of (2, 2)"), std::string::npos) << r.out;
}

TEST_F(ViewScreenshot, ClosestAndOtherHitsIn3D)
{
    // A segment through a triangle in z = 0 (its closest hit) that ends on a
    // second triangle in z = -2 beside the first as the camera sees it.
    std::vector<Segment3D> segments = {{1, 1, 1, 7, 1, -2}};
    std::vector<Triangle3D> triangles = {{0, 0, 0, 6, 0, 0, 0, 6, 0}, {5, -2, -2, 11, -2, -2, 5, 4, -2}};
    std::string segs_csv = "x0,y0,z0,x1,y1,z1\n1,1,1,7,1,-2\n";
    std::string mesh_obj = "v 0 0 0\nv 6 0 0\nv 0 6 0\nv 5 -2 -2\nv 11 -2 -2\nv 5 4 -2\nf 1 2 3\nf 4 5 6\n";
    Outcome r;
    Image image = screenshot("segtri " + file("segs.csv", segs_csv) + " " + file("mesh.obj", mesh_obj), &r);
    ASSERT_EQ(image.width, width);
    EXPECT_NE(r.out.find("vkisect-view: 2 hits\n"), std::string::npos) << r.out;

    vkisect::view::OrbitCamera camera;
    camera.fit(vkisect::view::bounding_sphere(segments, triangles));
    glm::mat4 m = camera.world_to_clip(width, height);
    auto pixel = [&](float x, float y, float z) {
        glm::vec4 c = m * glm::vec4(x, y, z, 1);
        return Pixel{int(std::floor((c.x / c.w + 1) * 0.5 * width)), int(std::floor((c.y / c.w + 1) * 0.5 * height))};
    };
    Pixel closest = pixel(3, 1, 0);   // r = 1/3, on the first triangle
    Pixel farther = pixel(7, 1, -2);  // r = 1, on the second
    EXPECT_EQ(image.at(closest.x, closest.y), palette::closest_hit);
    EXPECT_EQ(image.at(farther.x, farther.y), palette::hit_3d);
    Pixel face = pixel(1, 4, 0); // on the first triangle, away from the segment and its edges
    Rgba8 lit = image.at(face.x, face.y);
    EXPECT_NE(lit, palette::background);
    EXPECT_TRUE(lit.r <= palette::mesh.r && lit.g <= palette::mesh.g && lit.b <= palette::mesh.b &&
                lit.r >= palette::mesh.r * 0.34 && lit.b > lit.r)
        << "the mesh's colour, lit: " << lit;
    EXPECT_EQ(image.at(1, 1), palette::background);
}

TEST_F(ViewScreenshot, GrowsTheHitsBufferWhenTheFirstGuessIsShort)
{
    // 100 x 100 segments: room for 32 hits per segment at first (6400), then
    // for the 9900 found (the vertical ones at x = 0.5 .. 99.5, the
    // horizontal ones from x = 0 to 99).
    std::vector<Segment2D> rows, columns;
    for (int i = 0; i < 100; ++i) {
        rows.push_back({0, float(i), 99, float(i)});
        columns.push_back({i + 0.5f, -1, i + 0.5f, 100});
    }
    Outcome r;
    screenshot("seg2d " + file("a.csv", csv(rows)) + " " + file("b.csv", csv(columns)), &r);
    EXPECT_NE(r.out.find("vkisect-view: 9900 hits, more than the hits buffer's room for 6400: computing again with "
                         "room for all\nvkisect-view: 9900 hits\n"),
              std::string::npos)
        << r.out;
}

TEST_F(ViewScreenshot, BuiltInScenes)
{
    for (const char* which : {"", "--3d"}) {
        SCOPED_TRACE(which);
        Outcome r;
        Image image = screenshot(which, &r);
        ASSERT_EQ(image.width, width);
        EXPECT_NE(r.out.find("built-in scene"), std::string::npos) << r.out;
        size_t drawn = 0;
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                drawn += image.at(x, y) != palette::background ? 1 : 0;
            }
        }
        EXPECT_GT(drawn, size_t(width * height / 50)) << "most of the image is empty";
    }
}

TEST_F(ViewScreenshot, BadFilesNameTheFileAndLine)
{
    std::string bad_csv = file("bad.csv", "x0,y0,x1,y1\n0,0,1,1\n1,2,x,3\n");
    Outcome r = run("seg2d " + bad_csv + " --screenshot " + (dir_ / "x.png").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("vkisect-view: " + bad_csv + ":3: "), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "x.png"));

    std::string segs = file("segs.csv", "0,0,-1,0,0,1\n");
    std::string bad_obj = file("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
    r = run("segtri " + segs + " " + bad_obj + " --screenshot " + (dir_ / "x.png").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("vkisect-view: " + bad_obj + ":3: "), std::string::npos) << r.err;

    r = run("seg2d " + (dir_ / "missing.csv").string() + " --screenshot " + (dir_ / "x.png").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("missing.csv: cannot open"), std::string::npos) << r.err;
}

TEST_F(ViewScreenshot, BadUsage)
{
    std::string png = " --screenshot " + (dir_ / "x.png").string();
    for (const char* args : {" --size 0x10", " --size 640", " --region 1,1,0,2", " --click 3", " --frames 3",
                             " --visibility --3d", " --visibility seg2d a.csv"}) {
        SCOPED_TRACE(args);
        Outcome r = run(std::string(args) + png);
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_NE(r.err.find("vkisect-view: "), std::string::npos) << r.err;
    }
    Outcome r = run("--3d seg2d a.csv" + png);
    EXPECT_EQ(r.status, 2) << r.err;
    r = run("--no-such-option");
    EXPECT_EQ(r.status, 2) << r.err;
}

TEST_F(ViewScreenshot, HelpListsTheKeys)
{
    Outcome r = run("--help");
    EXPECT_EQ(r.status, 0);
    for (const char* text : {"--screenshot", "--size", "--visibility", "--closest", "seg2d", "segtri",
                             "keys: 1-4 toggle layers", "H every hit or closest hits only", "R recompute",
                             "Q or Esc quit", "click a segment"}) {
        EXPECT_NE(r.out.find(text), std::string::npos) << text << " in\n" << r.out;
    }
}

TEST_F(ViewScreenshot, WindowWithoutADisplayFailsClearly)
{
    Outcome r = run("--frames 3", "env -u DISPLAY -u WAYLAND_DISPLAY");
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("vkisect-view: no display ("), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("set DISPLAY, or use --screenshot"), std::string::npos) << r.err;
}

} // namespace
