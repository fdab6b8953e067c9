#include "points/octree.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/progress.h"

namespace vmls {
namespace {

class Builder {
public:
    Builder(const PointSet& points, const OctreeParams& params, RedundantOctree& tree)
        : m_points(points), m_params(params), m_tree(tree) {}

    void node(uint32_t index, const dvec3& lo, double size, std::vector<uint32_t> candidates,
              uint32_t depth) {
        double meanRadius = 0.0;
        for (uint32_t i : candidates) meanRadius += m_points.radii[i];
        if (!candidates.empty()) meanRadius /= double(candidates.size());
        const bool leaf = candidates.size() <= m_params.leafSamples ||
                          depth >= m_params.maxDepth || size < meanRadius;
        if (leaf) {
            m_tree.nodes[index] = {kOctreeLeaf | uint32_t(m_tree.refs.size()),
                                   uint32_t(candidates.size())};
            m_tree.refs.insert(m_tree.refs.end(), candidates.begin(), candidates.end());
            m_tree.stats.depth = std::max(m_tree.stats.depth, depth);
            ++m_tree.stats.leaves;
            m_tree.stats.maxLeafList = std::max(m_tree.stats.maxLeafList, uint32_t(candidates.size()));
            if (m_tree.refs.size() > 0x7fffffffu)
                fail("the octree needs more than 2^31 references; raise leaf_samples");
            return;
        }
        const uint32_t first = uint32_t(m_tree.nodes.size());
        m_tree.nodes.resize(first + 8);
        m_tree.nodes[index] = {first, 0u};
        const double half = 0.5 * size;
        for (uint32_t octant = 0; octant < 8; ++octant) {
            const dvec3 clo = lo + half * dvec3(octant & 1u, (octant >> 1) & 1u, (octant >> 2) & 1u);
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

    /// Does sample i's support ball overlap the cube [lo, lo + size]? Inflated by a relative
    /// 1e-5 of the cube so that a float query that rounds across a splitting plane still finds
    /// every sample whose support holds it.
    bool overlaps(uint32_t i, const dvec3& lo, double size) const {
        const dvec3& p = m_points.positions[i];
        const dvec3 nearest = glm::clamp(p, lo, lo + size);
        const dvec3 d = p - nearest;
        const double r = m_points.radii[i] + 1e-5 * size;
        return glm::dot(d, d) <= r * r;
    }
};

}  // namespace

RedundantOctree RedundantOctree::build(const PointSet& points, const OctreeParams& params) {
    if (points.size() == 0) fail("the octree needs at least one sample");
    if (points.radii.size() != points.size()) fail("internal: samples without support radii");
    const double start = nowMs();
    RedundantOctree tree;
    // The root cube covers every support ball (queries may lie beyond the outermost samples).
    Box box{dvec3(std::numeric_limits<double>::max()), dvec3(std::numeric_limits<double>::lowest())};
    for (size_t i = 0; i < points.size(); ++i) {
        box.lo = glm::min(box.lo, points.positions[i] - points.radii[i]);
        box.hi = glm::max(box.hi, points.positions[i] + points.radii[i]);
    }
    const dvec3 extent = box.hi - box.lo;
    tree.size = std::max(std::max(extent.x, extent.y), extent.z);
    if (!(tree.size > 0.0)) tree.size = 1.0;
    tree.size *= 1.0 + 1e-6;  // the box's upper faces inside the root cube
    tree.lo = 0.5 * (box.lo + box.hi) - 0.5 * tree.size;
    std::vector<uint32_t> all(points.size());
    for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    tree.nodes.resize(1);
    Builder(points, params, tree).node(0, tree.lo, tree.size, std::move(all), 0);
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
        const uint32_t octant = (x.x >= mid.x ? 1u : 0u) | (x.y >= mid.y ? 2u : 0u) |
                                (x.z >= mid.z ? 4u : 0u);
        lo += size * dvec3(octant & 1u, (octant >> 1) & 1u, (octant >> 2) & 1u);
        n = nodes[n].x + octant;
    }
    const uint32_t offset = nodes[n].x & ~kOctreeLeaf;
    return {refs.data() + offset, nodes[n].y};
}

}  // namespace vmls
