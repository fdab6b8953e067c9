// CPU reference MLS on regular grids in double precision (Sec. 3, 5.1): the oracle of the GPU tests.
#pragma once

#include "reference/reconstruction.h"

namespace vmls {

/// f(x) and its gradient at world position x: neighbours within the support (index window), the
/// weight of params.weight, basis shifted to x, LDL^T solve with a relative pivot threshold and
/// the fallback quadratic -> linear -> constant where the neighbourhood does not determine it.
FieldSample mlsGrid(const RegularGrid& grid, const ReconstructionParams& params, const dvec3& x);

/// Relative LDL^T pivot threshold shared with the shaders (VMLS_PIVOT_RELATIVE).
double mlsPivotThreshold();

}  // namespace vmls
