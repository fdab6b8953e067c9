// Building the redundant octree over the samples' supports, and the host's query of it.
#include "points/octree.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/progress.h"
#include "points/ellipsoid_supports.h"

namespace vmls {
namespace {

class Builder {
public:
    Builder(const PointSet& points, const OctreeParams& params, RedundantOctree& tree)
        : m_points(points), m_params(params), m_tree(tree) {
        // Ellipsoids: the principal axes and semi-axes, for the separating-axis test and the
        // box around each support, and the geometric mean of the semi-axes (the radius of the
        // ball of equal volume) as the size below which subdividing stops. With the shortest
        // semi-axis instead, thin ellipsoids are referenced by many small leaves: on a 20:1 grid
        // 20x the bytes for lists 2x shorter.
        const size_t n = points.size();
        m_reach.resize(n);
        m_extents.resize(n);
        if (points.ellipsoidal()) {
            m_axes.resize(n);
            m_semi.resize(n);
            for (size_t i = 0; i < n; ++i) {
                dvec3 values;
                symmetricEigen(points.metrics[i], values, m_axes[i]);
                m_semi[i] = 1.0 / glm::sqrt(glm::max(values, dvec3(1e-300)));
                m_reach[i] = std::cbrt(m_semi[i].x * m_semi[i].y * m_semi[i].z);
                // M^-1 = sum_e semi_e^2 a_e a_e^T: the support reaches sqrt((M^-1)_jj) along j.
                dvec3 e2(0.0);
                for (int e = 0; e < 3; ++e) e2 += m_semi[i][e] * m_semi[i][e] * m_axes[i][e] * m_axes[i][e];
                m_extents[i] = glm::sqrt(e2);
            }
        } else {
            for (size_t i = 0; i < n; ++i) {
                m_reach[i] = points.radii[i];
                m_extents[i] = dvec3(points.radii[i]);
            }
        }
    }

    /// Half-extents of the box around each sample's support (world).
    const std::vector<dvec3>& extents() const { return m_extents; }

    void node(uint32_t index, const dvec3& lo, double size, std::vector<uint32_t> candidates,
              uint32_t depth) {
        double meanReach = 0.0;
        for (uint32_t i : candidates) meanReach += m_reach[i];
        if (!candidates.empty()) meanReach /= double(candidates.size());
        const bool leaf = candidates.size() <= m_params.leafSamples ||
                          depth >= m_params.maxDepth || size < meanReach;
        if (leaf) {
            m_tree.nodes[index] = {kOctreeLeaf | uint32_t(m_tree.refs.size()),
                                   uint32_t(candidates.size())};
            m_tree.refs.insert(m_tree.refs.end(), candidates.begin(), candidates.end());
            m_tree.stats.depth = std::max(m_tree.stats.depth, depth);
            ++m_tree.stats.leaves;
            m_tree.stats.maxLeafList = std::max(m_tree.stats.maxLeafList, uint32_t(candidates.size()));
            if (m_tree.refs.size() > VMLS_OCTREE_OFFSET_MASK)
                fail("the octree needs more than 2^31 references; raise leaf_samples");
            return;
        }
        const uint32_t first = uint32_t(m_tree.nodes.size());
        m_tree.nodes.resize(first + 8);
        m_tree.nodes[index] = {first, 0u};
        const double half = 0.5 * size;
        for (uint32_t octant = 0; octant < 8; ++octant) {
            const dvec3 clo = lo + half * dvec3(shared::octreeOctantUpper(octant));
            std::vector<uint32_t> inside;
            for (uint32_t i : candidates)
                if (overlaps(i, clo, half)) inside.push_back(i);
            node(first + octant, clo, half, std::move(inside), depth + 1);
        }
    }

private:
    const PointSet& m_points;
    const OctreeParams& m_params;
    RedundantOctree& m_tree;
    std::vector<dvec3> m_extents;  // supports' box half-extents
    std::vector<double> m_reach;
    std::vector<glm::dmat3> m_axes;  // ellipsoids: unit principal axes (columns)
    std::vector<dvec3> m_semi;       // and the semi-axes along them

    /// Does sample i's support overlap the cube [lo, lo + size]? Inflated by a relative 1e-5 of
    /// the cube so that a float query that rounds across a splitting plane still finds every
    /// sample whose support holds it. Balls: exact. Ellipsoids: conservative, by separating
    /// axes (the cube's 3 and the ellipsoid's 3 principal axes; an overlap is kept unless one of
    /// them separates).
    bool overlaps(uint32_t i, const dvec3& lo, double size) const {
        const dvec3& p = m_points.positions[i];
        const double pad = 1e-5 * size;
        if (!m_points.ellipsoidal()) {
            const dvec3 nearest = glm::clamp(p, lo, lo + size);
            const dvec3 d = p - nearest;
            const double r = m_points.radii[i] + pad;
            return glm::dot(d, d) <= r * r;
        }
        const double half = 0.5 * size;
        const dvec3 centre = lo + half;
        const dvec3 d = p - centre;
        if (glm::any(glm::greaterThan(glm::abs(d), m_extents[i] + half + pad))) return false;
        for (int e = 0; e < 3; ++e) {
            const dvec3& n = m_axes[i][e];
            const double cubeReach = half * (std::abs(n.x) + std::abs(n.y) + std::abs(n.z));
            if (std::abs(glm::dot(n, d)) > m_semi[i][e] + cubeReach + pad) return false;
        }
        return true;
    }
};

}  // namespace

RedundantOctree RedundantOctree::build(const PointSet& points, const OctreeParams& params) {
    if (points.size() == 0) fail("the octree needs at least one sample");
    if (points.radii.size() != points.size()) fail("internal: samples without support radii");
    if (points.ellipsoidal() && points.metrics.size() != points.size())
        fail("internal: ", points.metrics.size(), " support metrics for ", points.size(), " samples");
    const double start = nowMs();
    RedundantOctree tree;
    Builder builder(points, params, tree);
    const std::vector<dvec3>& extents = builder.extents();
    // The root cube covers every support (queries may lie beyond the outermost samples).
    Box box{dvec3(std::numeric_limits<double>::max()), dvec3(std::numeric_limits<double>::lowest())};
    for (size_t i = 0; i < points.size(); ++i) {
        box.lo = glm::min(box.lo, points.positions[i] - extents[i]);
        box.hi = glm::max(box.hi, points.positions[i] + extents[i]);
    }
    const dvec3 extent = box.hi - box.lo;
    tree.size = std::max(std::max(extent.x, extent.y), extent.z);
    if (!(tree.size > 0.0)) tree.size = 1.0;
    tree.size *= 1.0 + 1e-6;  // the box's upper faces inside the root cube
    tree.lo = 0.5 * (box.lo + box.hi) - 0.5 * tree.size;
    std::vector<uint32_t> all(points.size());
    for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    tree.nodes.resize(1);
    builder.node(0, tree.lo, tree.size, std::move(all), 0);
    tree.stats.nodes = uint32_t(tree.nodes.size());
    tree.stats.meanLeafList = double(tree.refs.size()) / double(tree.stats.leaves);
    tree.stats.referencesPerSample = double(tree.refs.size()) / double(points.size());
    tree.stats.bytes = tree.nodes.size() * sizeof(glm::uvec2) + tree.refs.size() * sizeof(uint32_t);
    tree.stats.buildMs = nowMs() - start;
    return tree;
}

std::span<const uint32_t> RedundantOctree::leafList(const dvec3& x) const {
    dvec3 lo = this->lo;
    double size = this->size;
    if (glm::any(glm::lessThan(x, lo)) || glm::any(glm::greaterThan(x, lo + size))) return {};
    uint32_t n = 0;
    while (!(nodes[n].x & kOctreeLeaf)) {
        size *= 0.5;
        const dvec3 mid = lo + size;
        const glm::uvec3 upper(glm::greaterThanEqual(x, mid));
        lo += size * dvec3(upper);
        const uint32_t octant = shared::octreeOctant(upper);
        n = nodes[n].x + octant;
    }
    const uint32_t offset = nodes[n].x & VMLS_OCTREE_OFFSET_MASK;
    return {refs.data() + offset, nodes[n].y};
}

}  // namespace vmls
