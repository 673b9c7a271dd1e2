// vkisect::version() is the project's version: VKISECT_EXPECTED_VERSION is
// CMake's PROJECT_VERSION, passed to this test by tests/CMakeLists.txt.
#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <string_view>

TEST(Version, IsTheProjectVersion)
{
    EXPECT_EQ(vkisect::version(), std::string_view(VKISECT_EXPECTED_VERSION));
}

TEST(Version, IsMajorMinorPatch)
{
    const std::string_view v = vkisect::version();
    size_t dots = 0;
    for (char c : v) {
        if (c == '.') {
            ++dots;
        } else {
            EXPECT_TRUE(c >= '0' && c <= '9') << v;
        }
    }
    EXPECT_EQ(dots, 2u) << v;
    EXPECT_NE(v.front(), '.');
    EXPECT_NE(v.back(), '.');
}
