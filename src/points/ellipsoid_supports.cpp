#include "points/ellipsoid_supports.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace vmls {

void symmetricEigen(const glm::dmat3& a, dvec3& values, glm::dmat3& vectors) {
    // m[r][c] row-major copy; v accumulates the rotations (columns = eigenvectors).
    double m[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m[r][c] = 0.5 * (a[c][r] + a[r][c]);
    for (int sweep = 0; sweep < 64; ++sweep) {
        const double off = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
        const double diag = m[0][0] * m[0][0] + m[1][1] * m[1][1] + m[2][2] * m[2][2];
        if (off <= 1e-30 * diag || off == 0.0) break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                if (m[p][q] == 0.0) continue;
                // The rotation that zeroes m[p][q] (Golub & Van Loan, the symmetric Schur step).
                const double theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                const double t = (theta >= 0.0 ? 1.0 : -1.0) /
                                 (std::abs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 3; ++k) {
                    const double mkp = m[k][p], mkq = m[k][q];
                    m[k][p] = c * mkp - s * mkq;
                    m[k][q] = s * mkp + c * mkq;
                }
                for (int k = 0; k < 3; ++k) {
                    const double mpk = m[p][k], mqk = m[q][k];
                    m[p][k] = c * mpk - s * mqk;
                    m[q][k] = s * mpk + c * mqk;
                }
                for (int k = 0; k < 3; ++k) {
                    const double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
    }
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int x, int y) { return m[x][x] < m[y][y]; });
    for (int e = 0; e < 3; ++e) {
        values[e] = m[order[e]][order[e]];
        for (int k = 0; k < 3; ++k) vectors[e][k] = v[k][order[e]];
    }
}

SupportStats assignEllipsoids(PointSet& points, const std::vector<std::vector<uint32_t>>& rings,
                              const EllipsoidParams& params) {
    const size_t n = points.size();
    const uint32_t k = params.neighbours;
    if (k < 1) fail("neighbours = ", k, " must be >= 1");
    if (!(params.support > 0.0)) fail("support = ", params.support, " must be > 0");
    if (!(params.maxAnisotropy >= 1.0))
        fail("the anisotropy limit ", params.maxAnisotropy, " must be >= 1");
    if (rings.size() != n) fail("internal: ", rings.size(), " one-rings for ", n, " samples");
    points.metrics.assign(n, glm::dmat3(0.0));
    points.radii.assign(n, 0.0);
    SupportStats stats;
    stats.minRadius = std::numeric_limits<double>::max();
    stats.maxAspect = 1.0;
    double sumMinor = 0.0, sumAspect = 0.0, sumRadius = 0.0;
    const double minRatio = 1.0 / (params.maxAnisotropy * params.maxAnisotropy);
    // Breadth-first neighbourhood of each sample; mark[] holds the sample it was last visited for.
    std::vector<uint32_t> mark(n, UINT32_MAX), frontier, next, found;
    std::vector<double> delta2;
    for (size_t i = 0; i < n; ++i) {
        const dvec3& xi = points.positions[i];
        glm::dmat3 cov(0.0);
        size_t used = 0;
        for (uint32_t j : rings[i]) {
            const dvec3 d = points.positions[j] - xi;
            if (glm::dot(d, d) == 0.0) continue;
            cov += glm::outerProduct(d, d);
            ++used;
        }
        if (used == 0)
            fail("sample ", i, " at (", xi.x, ", ", xi.y, ", ", xi.z,
                 ") has no neighbour apart from itself: no ellipsoid can be fitted");
        cov /= double(used);
        dvec3 lambda;
        glm::dmat3 axes;
        symmetricEigen(cov, lambda, axes);
        const double floor = lambda.z * minRatio;
        bool clamped = false;
        for (int e = 0; e < 3; ++e)
            if (!(lambda[e] >= floor)) lambda[e] = floor, clamped = true;
        stats.aspectClamped += clamped;
        // G = C^-1 = V diag(1 / lambda) V^T.
        glm::dmat3 g(0.0);
        for (int e = 0; e < 3; ++e) g += glm::outerProduct(axes[e], axes[e]) / lambda[e];

        // The k-th nearest neighbour in the metric of G, up to 4 rings out.
        found.clear();
        frontier.assign(1, uint32_t(i));
        mark[i] = uint32_t(i);
        for (int depth = 0; depth < 4 && (depth < 2 || found.size() < k); ++depth) {
            next.clear();
            for (uint32_t a : frontier)
                for (uint32_t b : rings[a])
                    if (mark[b] != uint32_t(i)) {
                        mark[b] = uint32_t(i);
                        next.push_back(b);
                        found.push_back(b);
                    }
            frontier.swap(next);
        }
        delta2.clear();
        for (uint32_t j : found) {
            const dvec3 d = points.positions[j] - xi;
            const double q = glm::dot(d, g * d);
            if (q > 0.0) delta2.push_back(q);
        }
        if (delta2.size() < k)
            fail("sample ", i, " at (", xi.x, ", ", xi.y, ", ", xi.z, ") has only ", delta2.size(),
                 " distinct neighbours within 4 rings, fewer than neighbours = ", k);
        std::nth_element(delta2.begin(), delta2.begin() + (k - 1), delta2.end());
        const double scale = params.support * std::sqrt(delta2[k - 1]);
        points.metrics[i] = g / (scale * scale);
        // Semi-axes: scale * sqrt(lambda).
        const double major = scale * std::sqrt(lambda.z), minor = scale * std::sqrt(lambda.x);
        points.radii[i] = major;
        sumRadius += major;
        sumMinor += minor;
        sumAspect += major / minor;
        stats.minRadius = std::min(stats.minRadius, major);
        stats.maxRadius = std::max(stats.maxRadius, major);
        stats.maxAspect = std::max(stats.maxAspect, major / minor);
    }
    stats.meanRadius = sumRadius / double(n);
    stats.meanMinorAxis = sumMinor / double(n);
    stats.meanAspect = sumAspect / double(n);
    stats.medianNearest = setMedianNearestUnit(points);  // the length unit, as for balls
    return stats;
}

}  // namespace vmls
