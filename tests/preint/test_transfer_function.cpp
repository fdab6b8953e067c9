// Tests of mergeIsoPeaks: isosurfaces merged into the transfer function as triangular peaks.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "preint/transfer_function.h"

namespace vmls {
namespace {

/// The message of the Error that merging throws ("" when none is thrown).
std::string errorOf(const std::vector<TransferPoint>& points, const std::vector<IsoPeak>& isos,
                    dvec2 range) {
    try {
        mergeIsoPeaks(points, isos, range);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

void expectNear(const dvec4& actual, const dvec4& expected, const std::string& where) {
    for (int c = 0; c < 4; ++c)
        EXPECT_NEAR(actual[c], expected[c], 1e-12) << where << ", component " << c;
}

void expectAscending(const std::vector<TransferPoint>& points) {
    for (size_t i = 1; i < points.size(); ++i)
        EXPECT_LT(points[i - 1].s, points[i].s) << "points " << i - 1 << " and " << i;
}

// Base: colour and tau both linear in s over [0, 10] with points every 2, so base values inside
// a peak's window are known analytically: (s/10, 1 - s/10, 0.5, s).
std::vector<TransferPoint> linearBase() {
    std::vector<TransferPoint> points;
    for (int i = 0; i <= 5; ++i) {
        const double s = 2.0 * i;
        points.push_back({s, dvec3(s / 10, 1 - s / 10, 0.5), s});
    }
    return points;
}
dvec4 linearBaseAt(double s) { return {s / 10, 1 - s / 10, 0.5, s}; }

TEST(IsoPeaks, PeakShapeOverBase) {
    const IsoPeak iso{5.0, dvec3(1.0, 0.0, 0.25), 40.0, 1.5};
    const auto points = mergeIsoPeaks(linearBase(), {iso}, dvec2(0, 10));
    expectAscending(points);
    const TransferFunction tf(points, dvec2(0, 10));
    const dvec4 peak(iso.color, iso.tau);
    expectNear(tf.eval(5.0), peak, "at the value");
    // The base points 4 and 6 lie inside [3.5, 6.5] and are dropped; the edges take base values.
    for (double s : {3.5, 6.5, 0.0, 1.0, 2.0, 3.0, 7.0, 8.0, 9.5, 10.0, 12.0})
        expectNear(tf.eval(s), s > 10 ? linearBaseAt(10) : linearBaseAt(s), cat("s = ", s));
    for (double f : {0.1, 0.5, 0.9}) {
        const double left = 3.5 + f * 1.5;
        expectNear(tf.eval(left), linearBaseAt(3.5) + f * (peak - linearBaseAt(3.5)),
                   cat("left flank s = ", left));
        const double right = 5.0 + f * 1.5;
        expectNear(tf.eval(right), peak + f * (linearBaseAt(6.5) - peak),
                   cat("right flank s = ", right));
    }
    for (const TransferPoint& p : points) EXPECT_FALSE(p.s == 4.0 || p.s == 6.0) << p.s;
}

TEST(IsoPeaks, DefaultWidthIsOnePercentOfRange) {
    const auto points = mergeIsoPeaks({}, {IsoPeak{50.0, dvec3(1.0), 2.0, 0.0}}, dvec2(0, 200));
    // The transparent base's ends 0 and 200, then the window 50 - 2 to 50 + 2.
    ASSERT_EQ(points.size(), 5u);
    EXPECT_DOUBLE_EQ(points[1].s, 48.0);
    EXPECT_DOUBLE_EQ(points[2].s, 50.0);
    EXPECT_DOUBLE_EQ(points[3].s, 52.0);
    EXPECT_EQ(points[2].tau, 2.0);
    EXPECT_EQ(points[1].tau, 0.0);
    EXPECT_EQ(points[3].tau, 0.0);
}

TEST(IsoPeaks, EmptyBaseWithIsosIsTransparent) {
    const auto points = mergeIsoPeaks(
        {}, {IsoPeak{0.3, dvec3(1, 0.5, 0), 8.0, 0.05}, IsoPeak{0.7, dvec3(0, 0, 1), 4.0, 0.1}},
        dvec2(0, 1));
    expectAscending(points);
    const TransferFunction tf(points, dvec2(0, 1));
    for (double s : {0.0, 0.1, 0.25, 0.35, 0.5, 0.6, 0.8, 1.0})
        expectNear(tf.eval(s), dvec4(0.0), cat("s = ", s));
    expectNear(tf.eval(0.3), dvec4(1, 0.5, 0, 8), "first peak");
    expectNear(tf.eval(0.7), dvec4(0, 0, 1, 4), "second peak");
    expectNear(tf.eval(0.275), dvec4(0.5, 0.25, 0, 4), "half way up the first peak");
}

TEST(IsoPeaks, NoIsosKeepsTheBase) {
    const auto ramp = mergeIsoPeaks({}, {}, dvec2(-1, 3));
    ASSERT_EQ(ramp.size(), 2u);
    EXPECT_EQ(ramp[0].s, -1.0);
    EXPECT_EQ(ramp[0].tau, 0.0);
    EXPECT_EQ(ramp[1].s, 3.0);
    EXPECT_EQ(ramp[1].tau, 1.0);
    EXPECT_EQ(ramp[1].color, dvec3(1.0));
    EXPECT_EQ(mergeIsoPeaks(linearBase(), {}, dvec2(0, 10)).size(), linearBase().size());
}

TEST(IsoPeaks, EdgesOnBasePointsAndTouchingPeaksAreNotDuplicated) {
    // Windows [2, 4] and [4, 6]: edges 2 and 6 are base points, 4 is shared by both peaks.
    const auto points = mergeIsoPeaks(
        linearBase(), {IsoPeak{5.0, dvec3(1.0), 3.0, 1.0}, IsoPeak{3.0, dvec3(0.0), 7.0, 1.0}},
        dvec2(0, 10));
    expectAscending(points);
    std::vector<double> s;
    for (const TransferPoint& p : points) s.push_back(p.s);
    EXPECT_EQ(s, (std::vector<double>{0, 2, 3, 4, 5, 6, 8, 10}));
    const TransferFunction tf(points, dvec2(0, 10));
    expectNear(tf.eval(4.0), linearBaseAt(4.0), "shared edge");
    expectNear(tf.eval(3.0), dvec4(0, 0, 0, 7), "first peak");
    expectNear(tf.eval(5.0), dvec4(1, 1, 1, 3), "second peak");
}

TEST(IsoPeaks, StepAtAWindowEdgeStaysAStep) {
    const std::vector<TransferPoint> base{{0.0, dvec3(0.0), 0.0},
                                          {0.5, dvec3(0.0), 0.0},
                                          {0.5, dvec3(1.0), 2.0},
                                          {1.0, dvec3(1.0), 2.0}};
    const auto points = mergeIsoPeaks(base, {IsoPeak{0.6, dvec3(0, 1, 0), 10.0, 0.1}}, dvec2(0, 1));
    ASSERT_EQ(points.size(), 6u);
    const TransferFunction tf(points, dvec2(0, 1));
    expectNear(tf.eval(0.49), dvec4(0.0), "left of the step");
    expectNear(tf.eval(0.6), dvec4(0, 1, 0, 10), "peak");
    expectNear(tf.eval(0.55), dvec4(0.5, 1, 0.5, 6), "left flank, from the step's right value");
}

TEST(IsoPeaks, PeakAtTheRangeEnds) {
    const auto points = mergeIsoPeaks(
        {}, {IsoPeak{0.0, dvec3(1.0), 1.0, 0.0}, IsoPeak{1.0, dvec3(1.0), 1.0, 0.0}}, dvec2(0, 1));
    const TransferFunction tf(points, dvec2(0, 1));
    expectNear(tf.eval(0.0), dvec4(1.0), "lo");
    expectNear(tf.eval(1.0), dvec4(1.0), "hi");
    expectNear(tf.eval(0.5), dvec4(0.0), "between");
}

TEST(IsoPeaks, OverlappingPeaksThrow) {
    const std::string message = errorOf(
        {}, {IsoPeak{0.5, dvec3(1.0), 1.0, 0.1}, IsoPeak{0.3, dvec3(1.0), 1.0, 0.15}},
        dvec2(0, 1));
    EXPECT_NE(message.find("[[transfer.iso]]"), std::string::npos) << message;
    EXPECT_NE(message.find("0.3"), std::string::npos) << message;
    EXPECT_NE(message.find("0.5"), std::string::npos) << message;
    EXPECT_NE(message.find("overlap"), std::string::npos) << message;
    // With the default width (1% of 100 = 1) 10 and 11.5 overlap, 10 and 12 only touch.
    EXPECT_NE(errorOf({}, {IsoPeak{10, dvec3(1), 1, 0}, IsoPeak{11.5, dvec3(1), 1, 0}},
                      dvec2(0, 100)),
              "");
    EXPECT_EQ(errorOf({}, {IsoPeak{10, dvec3(1), 1, 0}, IsoPeak{12, dvec3(1), 1, 0}},
                      dvec2(0, 100)),
              "");
}

TEST(IsoPeaks, PeakOutsideRangeThrows) {
    for (double value : {-0.01, 1.5}) {
        const std::string message = errorOf({}, {IsoPeak{value, dvec3(1.0), 1.0, 0.0}}, dvec2(0, 1));
        EXPECT_NE(message.find("[[transfer.iso]]"), std::string::npos) << message;
        EXPECT_NE(message.find(cat("value = ", value)), std::string::npos) << message;
        EXPECT_NE(message.find("outside"), std::string::npos) << message;
    }
}

TEST(IsoPeaks, BadInputThrows) {
    EXPECT_NE(errorOf({}, {IsoPeak{0.5, dvec3(1.0), -1.0, 0.1}}, dvec2(0, 1)), "");
    EXPECT_NE(errorOf({}, {IsoPeak{0.5, dvec3(1.0), 1.0, -0.1}}, dvec2(0, 1)), "");
    EXPECT_NE(errorOf({}, {IsoPeak{0.5, dvec3(1.0), 1.0, 0.1}}, dvec2(1, 0)), "");
    EXPECT_NE(errorOf({{0.5, dvec3(1.0), -2.0}}, {IsoPeak{0.5, dvec3(1.0), 1.0, 0.1}}, dvec2(0, 1)),
              "");
}

TEST(Transfer, DefaultRamp) {
    const auto points = transferPoints(TransferParams{}, dvec2(-1, 3));
    ASSERT_EQ(points.size(), 2u);
    EXPECT_EQ(points[0].s, -1.0);
    EXPECT_EQ(points[0].color, dvec3(1.0));
    EXPECT_EQ(points[0].tau, 0.0);
    EXPECT_EQ(points[1].s, 3.0);
    EXPECT_EQ(points[1].color, dvec3(1.0));
    EXPECT_EQ(points[1].tau, 1.0);
    TransferParams given;
    given.points = {TransferPoint{0.5, dvec3(0.2), 4.0}};
    EXPECT_EQ(transferPoints(given, dvec2(0, 1)).size(), 1u);
}

}  // namespace
}  // namespace vmls
