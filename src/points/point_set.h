// Scattered samples with per-sample MLS support radii (Sec. 3.1.2, 6): the vertices of a
// tetrahedral mesh, scattered points, or a regular grid's samples. Nearest neighbours by k-d tree.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"

namespace vmls {

struct PointSet {
    std::vector<dvec3> positions;  // world
    std::vector<float> values;
    std::vector<double> radii;     // support radius h_i per sample, world units (ellipsoids: the
                                   // longest semi-axis, the bounding ball)
    std::vector<glm::dmat3> metrics;  // ellipsoidal supports (Sec. 3.1.2, Eq. 7): M_i = H_i^T H_i
                                      // (world^-2), the support is q_i(x) < 1 with q_i(x) =
                                      // |H_i (x - x_i)|^2; empty: balls of radii h_i
    double unit = 1.0;             // length unit along rays: the median nearest-neighbour distance

    size_t size() const { return positions.size(); }
    bool ellipsoidal() const { return !metrics.empty(); }
    Box box() const;
    /// q_i(x): |x - x_i|^2 / h_i^2 for balls, (x - x_i)^T M_i (x - x_i) for ellipsoids; the
    /// support holds x when q < 1.
    double supportQ(size_t i, const dvec3& x) const {
        const dvec3 d = x - positions[i];
        if (metrics.empty()) return glm::dot(d, d) / (radii[i] * radii[i]);
        return glm::dot(d, metrics[i] * d);
    }
};

/// A static k-d tree over positions for k-nearest-neighbour queries.
class KdTree {
public:
    explicit KdTree(const std::vector<dvec3>& positions);

    /// The squared distances to the k nearest samples of x, ascending, skipping sample `skip`
    /// (the query's own index, or UINT32_MAX); fewer when the set is smaller.
    std::vector<double> nearestSquared(const dvec3& x, uint32_t k, uint32_t skip) const;

private:
    struct Node {
        double split;
        uint32_t axis;     // 3 for a leaf
        uint32_t first;    // leaf: first index into m_order; inner: left child
        uint32_t count;    // leaf: number of samples; inner: right child
    };
    const std::vector<dvec3>& m_positions;
    std::vector<uint32_t> m_order;
    std::vector<Node> m_nodes;
    uint32_t build(uint32_t first, uint32_t count, int depth);
};

/// Statistics of the supports, for vmls info.
struct SupportStats {
    double medianNearest = 0.0;  // world
    double minRadius = 0.0, meanRadius = 0.0, maxRadius = 0.0;  // ellipsoids: longest semi-axis
    // Ellipsoids: the shortest semi-axis (world) and the ratio longest / shortest.
    double meanMinorAxis = 0.0, meanAspect = 1.0, maxAspect = 1.0;
    size_t aspectClamped = 0;  // ellipsoids whose anisotropy was limited
};

/// h_i = c * (distance to the k-th nearest other sample), and unit = the median distance to the
/// nearest other sample. Throws Error when fewer than k + 1 samples exist or a sample coincides
/// with its k-th neighbour (duplicates).
SupportStats assignSupports(PointSet& points, double c, uint32_t k);

/// Sets points.unit to the median of `nearest` (each sample's distance to its nearest other
/// sample; found by k-d tree when empty) and returns it. Throws Error when it is 0.
double setMedianNearestUnit(PointSet& points, std::vector<double> nearest = {});

}  // namespace vmls
