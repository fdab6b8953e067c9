// Anisotropic MLS supports (Sec. 3.1.2, Eq. 7): per sample a transform H_i from the covariance of
// its one-ring (its mesh or grid neighbours), so that on a stretched grid the support stretches
// with the samples: w_i(x) = theta(|H_i (x - x_i)|).
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"
#include "points/point_set.h"

namespace vmls {

struct EllipsoidParams {
    double support = 1.2;       // c: the support reaches c x the k-th neighbour's distance
    uint32_t neighbours = 12;   // k, counted in the sample's own metric
    double maxAnisotropy = 100.0;  // longest / shortest semi-axis at most (degenerate rings)
};

/// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations: values ascending,
/// vectors the matching unit eigenvectors as columns.
void symmetricEigen(const glm::dmat3& a, dvec3& values, glm::dmat3& vectors);

/// Sets points.metrics (and radii = the longest semi-axis, unit = the median nearest-neighbour
/// distance). For sample i: C_i = mean over its one-ring of (x_j - x_i)(x_j - x_i)^T, eigenvalues
/// clamped to >= max / maxAnisotropy^2; G_i = C_i^-1; M_i = G_i / (c delta_k)^2, delta_k the k-th
/// smallest sqrt(d^T G_i d) over its neighbours up to 4 rings out. rings[i] lists sample i's
/// one-ring (indices into points). Throws Error for a sample without neighbours or with fewer
/// than k within 4 rings.
SupportStats assignEllipsoids(PointSet& points, const std::vector<std::vector<uint32_t>>& rings,
                              const EllipsoidParams& params);

}  // namespace vmls
