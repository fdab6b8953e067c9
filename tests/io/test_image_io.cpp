// Image and stats output: EXR round trip bit-exact, PNG size and sRGB encoding, JSON text.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "io/image_io.h"
#include "io/stats_json.h"

namespace vmls {
namespace {

class ImageFiles : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = std::filesystem::temp_directory_path() /
                cat("vmls_test_image_", ::getpid(), "_", info->name());
        std::filesystem::create_directories(m_dir);
    }
    void TearDown() override { std::filesystem::remove_all(m_dir); }
    std::filesystem::path m_dir;
};

/// A small image with awkward values: denormals, negatives, large numbers, a top-left marker.
Image testImage(uint32_t width, uint32_t height) {
    Image image;
    image.width = width;
    image.height = height;
    image.pixels.resize(size_t(width) * height);
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            const float t = float(x * 31 + y * 17) / 97.0f;
            image.at(x, y) = vec4(std::sin(t), t * 1e-3f, -t, std::cos(t) * 0.5f + 0.5f);
        }
    image.at(0, 0) = vec4(std::numeric_limits<float>::denorm_min(), 3.0e38f, 1.0f / 3.0f, 1.0f);
    return image;
}

TEST_F(ImageFiles, ExrRoundTripIsBitExact) {
    const Image image = testImage(37, 23);
    const auto path = m_dir / "deep" / "er" / "a.exr";  // parent folders are created
    writeExr(path, image);
    const Image back = readExr(path);
    ASSERT_EQ(back.width, image.width);
    ASSERT_EQ(back.height, image.height);
    ASSERT_EQ(back.pixels.size(), image.pixels.size());
    EXPECT_EQ(std::memcmp(back.pixels.data(), image.pixels.data(),
                          image.pixels.size() * sizeof(vec4)),
              0);
    EXPECT_EQ(back.at(0, 0).y, 3.0e38f);
}

TEST_F(ImageFiles, ExrErrorsNameTheFile) {
    Image image = testImage(4, 4);
    const auto blocker = m_dir / "file";
    std::ofstream(blocker) << "x";
    try {
        writeExr(blocker / "a.exr", image);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find((blocker / "a.exr").string()), std::string::npos)
            << e.what();
    }
    try {
        readExr(blocker);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(blocker.string()), std::string::npos) << e.what();
    }
    EXPECT_THROW(readExr(m_dir / "missing.exr"), Error);
    image.pixels.pop_back();
    EXPECT_THROW(writeExr(m_dir / "bad.exr", image), Error);
}

TEST_F(ImageFiles, PngHasSizeAndSrgbOverBlack) {
    Image image;
    image.width = 5;
    image.height = 3;
    image.pixels.assign(15, vec4(0.0f));
    image.at(0, 0) = vec4(1.0f, 0.5f, 0.0f, 1.0f);
    image.at(4, 2) = vec4(0.25f, 2.0f, -1.0f, 0.5f);  // premultiplied, over black: rgb unchanged
    const auto path = m_dir / "p" / "a.png";
    writePng(path, image);

    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    ASSERT_TRUE(png_image_begin_read_from_file(&png, path.c_str())) << png.message;
    EXPECT_EQ(png.width, 5u);
    EXPECT_EQ(png.height, 3u);
    png.format = PNG_FORMAT_RGB;
    std::vector<unsigned char> rgb(PNG_IMAGE_SIZE(png));
    ASSERT_TRUE(png_image_finish_read(&png, nullptr, rgb.data(), 0, nullptr)) << png.message;
    EXPECT_EQ(rgb[0], 255);
    EXPECT_EQ(rgb[1], 188);  // sRGB(0.5) = 0.7354
    EXPECT_EQ(rgb[2], 0);
    const size_t last = 3 * 14;
    EXPECT_EQ(rgb[last + 0], 137);  // sRGB(0.25) = 0.5371
    EXPECT_EQ(rgb[last + 1], 255);  // clamped
    EXPECT_EQ(rgb[last + 2], 0);
}

TEST(Json, OrderedEscapedAndFinite) {
    JsonObject o;
    o.set("b", 1.5);
    o.set("a", int64_t(-3));
    o.set("u", uint64_t(18446744073709551615ull));
    o.set("i", 7);
    o.set("s", "q\"\\\n\t\x01 é");
    o.set("t", true);
    o.set("nan", std::nan(""));
    o.set("inf", -HUGE_VAL);
    o.set("b", 0.1);  // replaces in place
    JsonObject inner;
    inner.set("x", std::string("y"));
    o.set("inner", inner);
    o.set("empty", JsonObject{});
    EXPECT_EQ(o.str(),
              "{\n"
              "  \"b\": 0.1,\n"
              "  \"a\": -3,\n"
              "  \"u\": 18446744073709551615,\n"
              "  \"i\": 7,\n"
              "  \"s\": \"q\\\"\\\\\\n\\t\\u0001 é\",\n"
              "  \"t\": true,\n"
              "  \"nan\": null,\n"
              "  \"inf\": null,\n"
              "  \"inner\": {\n"
              "    \"x\": \"y\"\n"
              "  },\n"
              "  \"empty\": {}\n"
              "}\n");
}

TEST(Json, NestedTwoDeep) {
    JsonObject c;
    c.set("z", 1);
    JsonObject b;
    b.set("c", c);
    JsonObject a;
    a.set("b", b);
    EXPECT_EQ(a.str(), "{\n  \"b\": {\n    \"c\": {\n      \"z\": 1\n    }\n  }\n}\n");
}

TEST_F(ImageFiles, JsonWrite) {
    JsonObject o;
    o.set("ms", 12.25);
    const auto path = m_dir / "s" / "stats.json";
    o.write(path);
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), o.str());
    const auto blocker = m_dir / "f";
    std::ofstream(blocker) << "x";
    EXPECT_THROW(o.write(blocker / "stats.json"), Error);
}

}  // namespace
}  // namespace vmls
