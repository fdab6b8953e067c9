// One evaluation of the reconstructed field of a regular grid, whatever the method: MLS (Sec. 3)
// or the reference methods it is compared with (trilinear, cubic B-spline). CPU, double precision.
#pragma once

#include <string>

#include "core/math.h"
#include "base/reconstruction_params.h"
#include "volume/regular_grid.h"

namespace vmls {

/// Result of one evaluation.
struct FieldSample {
    double value = 0.0;
    dvec3 gradient{0.0};  // world units. MLS linear/quadratic: the approximate gradient of the
                          // local fit (Eq. 10) or the analytic gradient of f (Eq. 9); MLS
                          // constant: always the analytic (Shepard) gradient; trilinear: the
                          // interpolated central differences; B-spline: the exact derivative
    bool fallback = false;  // MLS: the basis was undetermined and a smaller one was used
};

/// f(x) and its gradient at world position x with params.method.
FieldSample reconstruct(const RegularGrid& grid, const ReconstructionParams& params, const dvec3& x);

/// Trilinear interpolation of the samples and of their central-difference gradients (one-sided
/// on the faces, by the linear extension of the grid).
FieldSample trilinearGrid(const RegularGrid& grid, const dvec3& x);

/// The trilinear value at a point, as a function (to sample a grid at new points: vmls mesh box).
inline auto trilinearValue(const RegularGrid& grid) {
    return [&grid](const dvec3& x) { return trilinearGrid(grid, x).value; };
}

/// Cubic B-spline convolution sum_ijk f_ijk B(x-i) B(y-j) B(z-k) and its exact gradient, with the
/// grid extended linearly by one sample beyond each face (so linear fields are reproduced).
FieldSample bsplineGrid(const RegularGrid& grid, const dvec3& x);

/// A short description for `vmls info` and reports ("mls linear, support 2.4, approximate gradient").
/// `irregular`: support is the factor c of meshes and points, not a radius in spacings.
std::string describe(const ReconstructionParams& params, bool irregular = false);

}  // namespace vmls
