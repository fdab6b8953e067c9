// The error measures of tests/support/error_measure.h: the worst of finite errors as std::max
// gives it, and a test that compares a worst error with a tolerance fails as soon as one error is
// NaN or infinite (negative controls, where the std::max idiom passed).
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "support/error_measure.h"

namespace vmls::testing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The pattern of the converted tests: the worst of the errors against a tolerance.
void expectWorstWithin(const std::vector<double>& errors, double tolerance) {
    WorstError worst;
    for (double e : errors) worst.add(e);
    EXPECT_LE(worst.value(), tolerance) << "over " << worst.count() << " errors";
}

// The same through relativeError and the vector measures, as the GPU tests accumulate them.
void expectReproduced(const std::vector<dvec3>& got, const dvec3& want, double tolerance) {
    WorstError worst;
    for (const dvec3& g : got) worst.add(relativeError(g, want));
    EXPECT_LE(worst.value(), tolerance);
}

// The idiom the tests had: std::max drops a NaN that comes after the first error.
double stdMaxOf(const std::vector<double>& errors) {
    double worst = 0.0;
    for (double e : errors) worst = std::max(worst, e);
    return worst;
}

}  // namespace

TEST(WorstError, IsTheLargestOfFiniteErrors) {
    WorstError empty;
    EXPECT_EQ(empty.value(), 0.0);
    EXPECT_EQ(empty.count(), 0u);
    WorstError w;
    EXPECT_TRUE(w.add(0.1));
    EXPECT_TRUE(w.add(0.3));
    EXPECT_FALSE(w.add(0.2));
    EXPECT_FALSE(w.add(0.3)) << "an equal error is not a new worst (the first one is kept)";
    EXPECT_EQ(w.value(), 0.3);
    EXPECT_EQ(w.count(), 4u);
    EXPECT_EQ(w.nonFinite(), 0u);
    const std::vector<double> errors{1e-9, 4e-7, 0.0, 3e-7};
    EXPECT_EQ(worstOf({1e-9, 4e-7, 0.0, 3e-7}), stdMaxOf(errors));
    EXPECT_EQ(worstIndex(errors), 1u);
    EXPECT_EQ(worstIndex({}), 0u);
}

TEST(WorstError, OneNaNAnywhereMakesItNaN) {
    for (const std::vector<double>& errors : std::vector<std::vector<double>>{
             {kNaN, 1e-9, 2e-9}, {1e-9, kNaN, 2e-9}, {1e-9, 2e-9, kNaN}, {kInf, kNaN, 1.0}}) {
        WorstError w;
        for (double e : errors) w.add(e);
        EXPECT_TRUE(std::isnan(w.value()));
        EXPECT_TRUE(std::isnan(worstOf({errors[0], errors[1], errors[2]})));
        EXPECT_TRUE(std::isnan(errors[worstIndex(errors)]));
    }
    // What the tests did before: a NaN after the first error vanished.
    EXPECT_EQ(stdMaxOf({1e-9, kNaN, 2e-9}), 2e-9);
    WorstError w;
    w.add(1.0);
    EXPECT_TRUE(w.add(kNaN)) << "the first NaN is the worst";
    EXPECT_FALSE(w.add(kNaN));
    EXPECT_FALSE(w.add(kInf)) << "NaN outranks infinity";
    EXPECT_EQ(w.nonFinite(), 3u);
    EXPECT_EQ(w.count(), 4u);
}

TEST(WorstError, InfinityMakesItInfinite) {
    WorstError w;
    w.add(1e-9);
    EXPECT_TRUE(w.add(kInf));
    EXPECT_FALSE(w.add(1e300));
    EXPECT_FALSE(w.add(-kInf));
    EXPECT_EQ(w.value(), kInf);
    EXPECT_EQ(w.nonFinite(), 2u);
    EXPECT_EQ(worstIndex({1.0, kInf, 2.0, kInf}), 1u);
}

TEST(ErrorMeasure, RelativeErrorAndMaxAbsDiffKeepNaN) {
    EXPECT_EQ(relativeError(1.5, 1.0), 0.5);
    EXPECT_EQ(relativeError(0.25, 0.0, 0.5), 0.5) << "the floor where the reference vanishes";
    EXPECT_EQ(relativeError(dvec3(3.0, 4.0, 1.0), dvec3(0.0, 0.0, 1.0), 10.0), 0.5);
    EXPECT_TRUE(std::isnan(relativeError(1.0, kNaN, 1.0)));
    EXPECT_TRUE(std::isnan(relativeError(dvec3(1.0), dvec3(kNaN, 0.0, 0.0), 1.0)));
    EXPECT_TRUE(std::isnan(relativeError(kNaN, 1.0)));
    EXPECT_EQ(maxAbsDiff(dvec4(1.0, 2.0, 3.0, 4.0), dvec4(1.5, 2.0, 2.0, 4.0)), 1.0);
    // std::max({x, y, z, w}) passes over a NaN after x.
    EXPECT_TRUE(std::isnan(maxAbsDiff(dvec4(0.0), dvec4(0.0, 0.0, 0.0, kNaN))));
    EXPECT_EQ(maxAbsDiff(dvec4(0.0), dvec4(0.0, kInf, 0.0, 0.0)), kInf);
}

// Negative controls: the comparison the converted tests make fails when fed NaN or +inf.
TEST(ErrorMeasureNegativeControl, ToleranceCheckFailsOnNaN) {
    expectWorstWithin({1e-9, 2e-9}, 1e-6);  // the positive control passes
    EXPECT_NONFATAL_FAILURE(expectWorstWithin({1e-9, kNaN, 2e-9}, 1e-6), "actual: nan vs");
    EXPECT_NONFATAL_FAILURE(expectWorstWithin({kNaN}, 1e-6), "actual: nan vs");
    EXPECT_NONFATAL_FAILURE(expectWorstWithin({1e-9, 2e-9, kNaN}, 1e-6), "actual: nan vs");
}

TEST(ErrorMeasureNegativeControl, ToleranceCheckFailsOnInfinity) {
    EXPECT_NONFATAL_FAILURE(expectWorstWithin({1e-9, kInf, 2e-9}, 1e-6), "actual: inf vs");
    EXPECT_NONFATAL_FAILURE(expectWorstWithin({1e-9, -kInf}, 1e-6), "actual: inf vs");
}

TEST(ErrorMeasureNegativeControl, GradientCheckFailsOnANaNComponent) {
    const dvec3 a(0.5, -0.25, 0.125);
    expectReproduced({a, a * (1.0 + 1e-7)}, a, 2e-5);
    EXPECT_NONFATAL_FAILURE(expectReproduced({a, dvec3(0.5, kNaN, 0.125), a}, a, 2e-5),
                            "actual: nan vs");
    EXPECT_NONFATAL_FAILURE(expectReproduced({a, dvec3(kInf, -0.25, 0.125)}, a, 2e-5),
                            "actual: inf vs");
}

}  // namespace vmls::testing
