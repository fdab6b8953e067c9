// Heat-map PNGs: size, image-area colours at the map's ends, the missed-ray grey, the colour bar
// and its labels, read back with libpng; writes /tmp/heatmap_test.png for a look by eye.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <fstream>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "io/heatmap.h"

namespace vmls {
namespace {

struct Picture {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<unsigned char> rgb;

    Rgb8 at(uint32_t x, uint32_t y) const {
        const size_t n = 3 * (size_t(y) * width + x);
        return {rgb[n], rgb[n + 1], rgb[n + 2]};
    }
};

Picture readPng(const std::filesystem::path& path) {
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    Picture picture;
    if (!png_image_begin_read_from_file(&png, path.c_str())) {
        ADD_FAILURE() << png.message;
        return picture;
    }
    png.format = PNG_FORMAT_RGB;
    picture.rgb.resize(PNG_IMAGE_SIZE(png));
    if (!png_image_finish_read(&png, nullptr, picture.rgb.data(), 0, nullptr)) {
        ADD_FAILURE() << png.message;
        return picture;
    }
    picture.width = png.width;
    picture.height = png.height;
    return picture;
}

class Heatmap : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = std::filesystem::temp_directory_path() /
                cat("vmls_test_heatmap_", ::getpid(), "_", info->name());
        std::filesystem::create_directories(m_dir);
    }
    void TearDown() override { std::filesystem::remove_all(m_dir); }
    std::filesystem::path m_dir;
};

constexpr Rgb8 kViridisBottom = {68, 1, 84};
constexpr Rgb8 kViridisTop = {253, 231, 37};

double luminance(Rgb8 c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

TEST(HeatmapColour, IsViridisWithRisingLuminance) {
    EXPECT_EQ(heatmapColour(0.0), kViridisBottom);
    EXPECT_EQ(heatmapColour(1.0), kViridisTop);
    EXPECT_EQ(heatmapColour(-1.0), kViridisBottom);
    EXPECT_EQ(heatmapColour(2.0), kViridisTop);
    EXPECT_EQ(heatmapColour(128.0 / 255.0), (Rgb8{33, 145, 140}));  // viridis entry 128
    double previous = -1.0;
    for (int k = 0; k <= 64; ++k) {
        const Rgb8 c = heatmapColour(k / 64.0);
        EXPECT_GT(luminance(c), previous) << "t = " << k / 64.0;
        previous = luminance(c);
        EXPECT_NE(c, kHeatmapMissed);
    }
}

TEST_F(Heatmap, ImageBarLabelsAndTitle) {
    // count = 3x: column 0 missed every ray, column 63 holds the maximum 189.
    const uint32_t width = 64, height = 48;
    std::vector<uint32_t> counts(size_t(width) * height);
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) counts[size_t(y) * width + x] = 3 * x;
    const std::string title = "MLS evaluations/ray - test: count = 3x (0..189)";
    const auto path = m_dir / "sub" / "heat.png";
    writeHeatmapPng(path, width, height, counts, title);
    writeHeatmapPng("/tmp/heatmap_test.png", width, height, counts, title);

    const HeatmapLayout layout = heatmapLayout(width, height, 189, title);
    EXPECT_EQ(layout.scale, 2u);  // 64 px is below 128: doubled
    const Picture png = readPng(path);
    ASSERT_EQ(png.width, layout.width);
    ASSERT_EQ(png.height, layout.height);
    EXPECT_GE(png.width, width * layout.scale + layout.barWidth);
    EXPECT_GE(png.height, height * layout.scale);

    const auto imagePixel = [&](uint32_t x, uint32_t y) {
        return png.at(layout.imageX + x * layout.scale + layout.scale / 2,
                      layout.imageY + y * layout.scale + layout.scale / 2);
    };
    for (uint32_t y : {0u, 20u, height - 1}) {
        EXPECT_EQ(imagePixel(width - 1, y), kViridisTop);
        EXPECT_EQ(imagePixel(0, y), kHeatmapMissed);
        EXPECT_NE(imagePixel(1, y), kHeatmapMissed);  // count 3 of 189: low end, not grey
        EXPECT_EQ(imagePixel(32, y), heatmapColour(96.0 / 189.0));
    }
    // Every block is solid: the pixel at a block's corner matches its centre.
    EXPECT_EQ(png.at(layout.imageX + 63 * layout.scale, layout.imageY), kViridisTop);

    const uint32_t barColumn = layout.barX + layout.barWidth / 2;
    const Rgb8 barTop = png.at(barColumn, layout.barY);
    const Rgb8 barBottom = png.at(barColumn, layout.barY + layout.barHeight - 1);
    EXPECT_NE(barTop, barBottom);
    EXPECT_EQ(barTop, kViridisTop);
    EXPECT_EQ(barBottom, kViridisBottom);

    // Labels (black ink) right of the bar, title above the image.
    const auto inkIn = [&](uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1) {
        int ink = 0;
        for (uint32_t y = y0; y < y1; ++y)
            for (uint32_t x = x0; x < x1; ++x) ink += png.at(x, y) == Rgb8{0, 0, 0};
        return ink;
    };
    const uint32_t labelsX = layout.barX + layout.barWidth + 2 * layout.textScale;
    EXPECT_GT(inkIn(labelsX, 0, png.width, png.height), 100);
    EXPECT_GT(inkIn(0, 0, png.width, layout.imageY), 200);
}

TEST_F(Heatmap, AllMissedAndTinyImages) {
    const auto path = m_dir / "zero.png";
    writeHeatmapPng(path, 3, 2, std::vector<uint32_t>(6, 0), "");
    const HeatmapLayout zero = heatmapLayout(3, 2, 0, "");
    EXPECT_EQ(zero.scale, 43u);  // ceil(128 / 3)
    const Picture png = readPng(path);
    ASSERT_EQ(png.width, zero.width);
    EXPECT_EQ(png.at(zero.imageX + 2 * zero.scale, zero.imageY + zero.scale), kHeatmapMissed);

    writeHeatmapPng(path, 1, 1, {7}, "one ray");
    const HeatmapLayout one = heatmapLayout(1, 1, 7, "one ray");
    EXPECT_EQ(one.scale, 128u);
    const Picture single = readPng(path);
    ASSERT_EQ(single.height, one.height);
    EXPECT_EQ(single.at(one.imageX + 127, one.imageY + 127), kViridisTop);
}

TEST_F(Heatmap, ErrorsNameTheFile) {
    const auto blocker = m_dir / "file";
    std::ofstream(blocker) << "x";
    const auto bad = blocker / "heat.png";
    try {
        writeHeatmapPng(bad, 2, 2, {1, 2, 3, 4}, "t");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
    try {
        writeHeatmapPng(m_dir / "short.png", 2, 2, {1, 2, 3}, "t");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("short.png"), std::string::npos) << e.what();
    }
    EXPECT_THROW(writeHeatmapPng(m_dir / "empty.png", 0, 4, {}, "t"), Error);
}

}  // namespace
}  // namespace vmls
