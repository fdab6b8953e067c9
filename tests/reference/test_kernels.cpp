// The reference reconstructions (trilinear, cubic B-spline) on the CPU against what they must
// reproduce exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/error_measure.h"
#include "support/test_grids.h"
#include "reference/reconstruction.h"

using namespace vmls;
using vmls::testing::gridOf;
using vmls::testing::randomPoints;
using vmls::testing::WorstError;

namespace {

RegularGrid noiseGrid(uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    return gridOf({7, 6, 5}, {0.5, -1.0, 2.0}, {0.5, 0.25, 1.0}, [&](dvec3) { return u(rng); });
}

// Coefficients exactly representable so that float samples hold the exact linear field.
const dvec3 kSlope(0.5, -0.25, 0.125);
constexpr double kOffset = 2.0;

}  // namespace

TEST(Trilinear, ExactAtGridPoints) {
    RegularGrid g = noiseGrid(3);
    WorstError worst;
    for (uint32_t k = 0; k < g.dims.z; ++k)
        for (uint32_t j = 0; j < g.dims.y; ++j)
            for (uint32_t i = 0; i < g.dims.x; ++i)
                worst.add(std::abs(trilinearGrid(g, g.position(i, j, k)).value -
                                   double(g.values[g.index(i, j, k)])));
    EXPECT_LE(worst.value(), 1e-12);
}

TEST(Trilinear, LinearAlongEdgesAndCentralDifferencesAtGridPoints) {
    RegularGrid g = noiseGrid(4);
    WorstError worstEdge, worstGrad;
    for (uint32_t k = 1; k + 1 < g.dims.z; ++k)
        for (uint32_t j = 1; j + 1 < g.dims.y; ++j)
            for (uint32_t i = 1; i + 1 < g.dims.x; ++i) {
                // Along the x edge from (i,j,k) to (i+1,j,k) the value is the linear blend.
                for (double s : {0.1, 0.37, 0.5, 0.83}) {
                    dvec3 x = g.position(i, j, k) + dvec3(s * g.spacing.x, 0.0, 0.0);
                    double lin = (1.0 - s) * g.values[g.index(i, j, k)] +
                                 s * g.values[g.index(i + 1, j, k)];
                    worstEdge.add(std::abs(trilinearGrid(g, x).value - lin));
                }
                // At an interior grid point the gradient is the central difference.
                auto f = [&](uint32_t a, uint32_t b, uint32_t c) {
                    return double(g.values[g.index(a, b, c)]);
                };
                dvec3 central((f(i + 1, j, k) - f(i - 1, j, k)) / (2.0 * g.spacing.x),
                              (f(i, j + 1, k) - f(i, j - 1, k)) / (2.0 * g.spacing.y),
                              (f(i, j, k + 1) - f(i, j, k - 1)) / (2.0 * g.spacing.z));
                worstGrad.add(
                    glm::length(trilinearGrid(g, g.position(i, j, k)).gradient - central));
            }
    EXPECT_LE(worstEdge.value(), 1e-12);
    EXPECT_LE(worstGrad.value(), 1e-12);
}

TEST(Trilinear, ReproducesLinearFieldsUpToTheFaces) {
    RegularGrid g = gridOf({9, 7, 6}, {-1.0, 0.5, 2.0}, {0.25, 0.25, 0.5},
                           [](dvec3 p) { return kOffset + glm::dot(kSlope, p); });
    WorstError worst, worstGrad;
    for (const dvec3& x : randomPoints(g.box(), 5000, 9)) {
        FieldSample s = trilinearGrid(g, x);
        worst.add(std::abs(s.value - (kOffset + glm::dot(kSlope, x))));
        worstGrad.add(glm::length(s.gradient - kSlope));
    }
    // Includes the one-sided differences on the faces (the linear extension of the grid).
    EXPECT_LE(worst.value(), 1e-12);
    EXPECT_LE(worstGrad.value(), 1e-12);
}

TEST(Bspline, ReproducesLinearFieldsUpToTheFaces) {
    RegularGrid g = gridOf({9, 7, 6}, {-1.0, 0.5, 2.0}, {0.25, 0.25, 0.5},
                           [](dvec3 p) { return kOffset + glm::dot(kSlope, p); });
    WorstError worst, worstGrad;
    for (const dvec3& x : randomPoints(g.box(), 5000, 10)) {
        FieldSample s = bsplineGrid(g, x);
        worst.add(std::abs(s.value - (kOffset + glm::dot(kSlope, x))));
        worstGrad.add(glm::length(s.gradient - kSlope));
    }
    std::printf("B-spline on a linear field: max value error %.3g, gradient %.3g\n", worst.value(),
                worstGrad.value());
    EXPECT_LE(worst.value(), 1e-12);
    EXPECT_LE(worstGrad.value(), 1e-12);
}

TEST(Bspline, GradientMatchesFiniteDifferencesAndIsSmooth) {
    RegularGrid g = noiseGrid(5);
    Box box = g.box();
    box.lo += 1e-3;
    box.hi -= 1e-3;
    WorstError worst;
    const double e = 1e-6;
    for (const dvec3& x : randomPoints(box, 2000, 11)) {
        FieldSample s = bsplineGrid(g, x);
        for (int a = 0; a < 3; ++a) {
            dvec3 d(0.0);
            d[a] = e;
            double fd = (bsplineGrid(g, x + d).value - bsplineGrid(g, x - d).value) / (2.0 * e);
            worst.add(std::abs(fd - s.gradient[a]));
        }
    }
    std::printf("B-spline gradient vs central finite differences: max %.3g\n", worst.value());
    EXPECT_LE(worst.value(), 1e-6);
    // C2: value and gradient continuous across a cell face (x = 1.5, between cells 1 and 2).
    const dvec3 y(g.origin.x + 2.0 * g.spacing.x, 0.1, 3.3);
    FieldSample lo = bsplineGrid(g, y - dvec3(1e-9, 0, 0)), hi = bsplineGrid(g, y + dvec3(1e-9, 0, 0));
    EXPECT_NEAR(lo.value, hi.value, 1e-8);
    EXPECT_LE(glm::length(lo.gradient - hi.gradient), 1e-7);
}

TEST(Bspline, IsAConvolutionNotAnInterpolation) {
    // A single unit sample in the middle: the B-spline gives B(0)^3 = (2/3)^3 there.
    RegularGrid g = gridOf({7, 7, 7}, dvec3(0.0), dvec3(1.0), [](dvec3 p) {
        return p == dvec3(3.0) ? 1.0 : 0.0;
    });
    EXPECT_NEAR(bsplineGrid(g, dvec3(3.0)).value, 8.0 / 27.0, 1e-12);
    EXPECT_NEAR(bsplineGrid(g, dvec3(3.0, 3.0, 4.0)).value, 4.0 / 9.0 / 6.0, 1e-12);
}

TEST(Reconstruct, DispatchesOnTheMethod) {
    RegularGrid g = noiseGrid(6);
    const dvec3 x(1.3, -0.6, 3.1);
    ReconstructionParams p;
    p.method = Method::Trilinear;
    EXPECT_EQ(reconstruct(g, p, x).value, trilinearGrid(g, x).value);
    p.method = Method::Bspline;
    EXPECT_EQ(reconstruct(g, p, x).value, bsplineGrid(g, x).value);
    EXPECT_NE(trilinearGrid(g, x).value, bsplineGrid(g, x).value);
}
