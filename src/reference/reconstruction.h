// One evaluation of the reconstructed field of a regular grid, whatever the method: MLS (Sec. 3)
// or the reference methods it is compared with (trilinear, cubic B-spline). CPU, double precision.
#pragma once

#include "core/math.h"
#include "io/scene.h"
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

/// Parameters of the reconstruction of a regular grid.
struct ReconstructionParams {
    Basis basis = Basis::Linear;
    double support = 2.4;  // MLS: radius in grid spacings, per axis
    Gradient gradient = Gradient::Approximate;
    Method method = Method::Mls;
    Weight weight = Weight::Wendland;
    bool gpuWorldFrame = false;  // GPU positions in world coordinates (see renderOrigin)
    double pivot = 1e-2;  // relative LDL^T pivot threshold: D_k <= pivot A_kk is undetermined
                          // (VMLS_PIVOT_RELATIVE; docs/stability.md justifies it)
};

/// The parameters of a scene's [reconstruction] table.
ReconstructionParams reconstructionParams(const ReconstructionDesc& desc);

/// f(x) and its gradient at world position x with params.method.
FieldSample reconstruct(const RegularGrid& grid, const ReconstructionParams& params, const dvec3& x);

/// Trilinear interpolation of the samples and of their central-difference gradients (one-sided
/// on the faces, by the linear extension of the grid).
FieldSample trilinearGrid(const RegularGrid& grid, const dvec3& x);

/// Cubic B-spline convolution sum_ijk f_ijk B(x-i) B(y-j) B(z-k) and its exact gradient, with the
/// grid extended linearly by one sample beyond each face (so linear fields are reproduced).
FieldSample bsplineGrid(const RegularGrid& grid, const dvec3& x);

/// A short description for `vmls info` and reports ("mls linear, support 2.4, approximate gradient").
/// `irregular`: support is the factor c of meshes and points, not a radius in spacings.
std::string describe(const ReconstructionParams& params, bool irregular = false);

}  // namespace vmls
