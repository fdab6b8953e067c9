// Image comparison: exact error measures on hand-computed differences, strict threshold, size and
// NaN errors, difference pictures.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "io/image_compare.h"

namespace vmls {
namespace {

Image filled(uint32_t width, uint32_t height, vec4 value) {
    Image image;
    image.width = width;
    image.height = height;
    image.pixels.assign(size_t(width) * height, value);
    return image;
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

TEST(CompareImages, IdenticalImagesDifferByZero) {
    Image a = filled(7, 5, vec4(0.25f, 0.5f, 0.75f, 1.0f));
    a.at(3, 2) = vec4(1e-30f, -2.0f, 1e30f, 0.0f);
    const ImageDiff diff = compareImages(a, a);
    EXPECT_EQ(diff.rmse, 0.0);
    EXPECT_EQ(diff.maxAbs, 0.0);
    EXPECT_EQ(diff.alphaRmse, 0.0);
    EXPECT_EQ(diff.pixelsOver, 0u);
    EXPECT_EQ(diff.fractionOver, 0.0);
    EXPECT_EQ(diff.pixels, 35u);
}

TEST(CompareImages, KnownDifferenceGivesExactMeasures) {
    const Image a = filled(2, 2, vec4(0.5f, 0.5f, 0.5f, 1.0f));
    Image b = a;
    b.at(1, 0).r = 0.75f;   // +0.25
    b.at(1, 0).a = 0.5f;    // alpha -0.5
    b.at(0, 1).g = 0.0f;    // -0.5
    b.at(1, 1).b = 0.625f;  // exactly the threshold below: not over
    const double threshold = 0.125;
    const ImageDiff diff = compareImages(a, b, threshold);
    // Squares 0.0625 + 0.25 + 0.015625 over 4 pixels x 3 channels.
    EXPECT_DOUBLE_EQ(diff.rmse, std::sqrt(0.328125 / 12.0));
    EXPECT_EQ(diff.maxAbs, 0.5);
    EXPECT_DOUBLE_EQ(diff.alphaRmse, std::sqrt(0.25 / 4.0));
    EXPECT_EQ(diff.pixelsOver, 2u);
    EXPECT_EQ(diff.fractionOver, 0.5);
    EXPECT_EQ(diff.pixels, 4u);
    // A pixel over in several channels still counts once; a lower threshold takes the edge pixel.
    b.at(1, 0).g = 0.0f;
    EXPECT_EQ(compareImages(a, b, threshold).pixelsOver, 2u);
    EXPECT_EQ(compareImages(a, b, std::nextafter(threshold, 0.0)).pixelsOver, 3u);
    // Comparison is symmetric.
    const ImageDiff back = compareImages(b, a, threshold);
    EXPECT_EQ(back.rmse, compareImages(a, b, threshold).rmse);
    EXPECT_EQ(back.pixelsOver, 2u);
}

TEST(CompareImages, DefaultThresholdIsOneEightBitStep) {
    const Image a = filled(4, 1, vec4(0.0f));
    Image b = a;
    b.at(0, 0).r = 0.5f / 255.0f;
    b.at(1, 0).g = 2.0f / 255.0f;
    b.at(2, 0).b = -1.5f / 255.0f;
    const ImageDiff diff = compareImages(a, b);
    EXPECT_EQ(diff.pixelsOver, 2u);
    EXPECT_EQ(diff.fractionOver, 0.5);
    EXPECT_EQ(diff.alphaRmse, 0.0);  // alpha does not count towards pixelsOver or rmse
}

TEST(CompareImages, SizeMismatchNamesBothSizes) {
    const Image a = filled(3, 2, vec4(0.0f));
    const Image b = filled(2, 3, vec4(0.0f));
    try {
        compareImages(a, b);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_TRUE(contains(e.what(), "3 x 2")) << e.what();
        EXPECT_TRUE(contains(e.what(), "2 x 3")) << e.what();
    }
    EXPECT_THROW(differenceImage(a, b, 1.0), Error);
    Image broken = a;
    broken.pixels.pop_back();
    EXPECT_THROW(compareImages(a, broken), Error);
}

TEST(CompareImages, NanNamesThePixel) {
    const Image a = filled(4, 3, vec4(0.5f));
    Image b = a;
    b.at(2, 1).g = std::numeric_limits<float>::quiet_NaN();
    for (const bool swap : {false, true}) {
        try {
            swap ? compareImages(b, a) : compareImages(a, b);
            FAIL() << "no error";
        } catch (const Error& e) {
            EXPECT_TRUE(contains(e.what(), "(2, 1)")) << e.what();
            EXPECT_TRUE(contains(e.what(), swap ? "image a" : "image b")) << e.what();
        }
    }
    b.at(2, 1) = vec4(0.5f, 0.5f, 0.5f, std::numeric_limits<float>::quiet_NaN());
    EXPECT_THROW(compareImages(a, b), Error);  // NaN alpha too
}

TEST(DifferenceImage, AbsoluteDifferenceTimesGainAlphaOne) {
    Image a = filled(2, 1, vec4(0.5f, 0.25f, 0.0f, 0.5f));
    Image b = filled(2, 1, vec4(0.25f, 0.5f, 0.0f, 1.0f));
    b.at(1, 0) = a.at(1, 0);
    const Image d = differenceImage(a, b, 4.0);
    ASSERT_EQ(d.width, 2u);
    ASSERT_EQ(d.height, 1u);
    ASSERT_EQ(d.pixels.size(), 2u);
    EXPECT_EQ(d.at(0, 0), vec4(1.0f, 1.0f, 0.0f, 1.0f));
    EXPECT_EQ(d.at(1, 0), vec4(0.0f, 0.0f, 0.0f, 1.0f));
}

}  // namespace
}  // namespace vmls
