// CPU reference MLS on regular grids in double precision (Sec. 3, 5.1): the oracle of the GPU tests.
#pragma once

#include "core/math.h"
#include "io/scene.h"
#include "volume/regular_grid.h"

namespace vmls {

/// Result of one MLS evaluation.
struct MlsSample {
    double value = 0.0;
    dvec3 gradient{0.0};  // world units: for the linear basis the approximate gradient of the
                          // local fit (Eq. 10) or the analytic gradient of f (Eq. 9); for the
                          // constant basis always the analytic (Shepard) gradient
    bool fallback = false;  // the linear basis was undetermined; constant basis used instead
};

/// MLS parameters of a regular grid.
struct MlsGridParams {
    Basis basis = Basis::Linear;
    double support = 2.4;  // radius in grid spacings, per axis
    Gradient gradient = Gradient::Approximate;
};

/// f(x) and its gradient at world position x: neighbours within the support (index window),
/// weight (1 - (d/h)^2)^4, basis shifted to x, LDL^T solve with a relative pivot threshold.
MlsSample mlsGrid(const RegularGrid& grid, const MlsGridParams& params, const dvec3& x);

/// Relative LDL^T pivot threshold shared with the shaders (VMLS_PIVOT_RELATIVE).
double mlsPivotThreshold();

}  // namespace vmls
