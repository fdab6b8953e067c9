// CPU reference MLS on regular grids in double precision (Sec. 3, 5.1): the oracle of the GPU tests.
#pragma once

#include "points/octree.h"
#include "points/point_set.h"
#include "reference/reconstruction.h"

namespace vmls {

/// f(x) and its gradient at world position x: neighbours within the support (index window), the
/// weight of params.weight, basis shifted to x, LDL^T solve with a relative pivot threshold and
/// the fallback quadratic -> linear -> constant where the neighbourhood does not determine it.
/// `lebesgue`, if given, receives the Lebesgue function at x: sum |phi_i| of the shape functions
/// (f = sum phi_i f_i), which bounds the overshoot; 0 where no sample reaches x.
FieldSample mlsGrid(const RegularGrid& grid, const ReconstructionParams& params, const dvec3& x,
                    double* lebesgue = nullptr);

/// MLS over scattered samples (tet-mesh vertices or points) with per-sample support radii
/// (Sec. 3.1.2): the candidates are the octree leaf's list of the leaf holding x. Lengths in the
/// point set's unit; gradient in world units. `lebesgue` as mlsGrid's.
FieldSample mlsPoints(const PointSet& points, const RedundantOctree& octree,
                      const ReconstructionParams& params, const dvec3& x,
                      double* lebesgue = nullptr);

/// The same over every sample (the oracle of the octree tests).
FieldSample mlsPointsBruteForce(const PointSet& points, const ReconstructionParams& params,
                                const dvec3& x);

}  // namespace vmls
