// Building the redundant octree over the samples' supports, and the host's query of it.
#include "points/octree.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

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

    /// The padding of the overlap tests beyond the relative one: float queries in coordinates
    /// of the root cube's size.
    void setRootSize(double size) { m_absolutePad = 1e-6 * size; }

    /// The sub-cells per axis: the requested ones, fewer where their masks would take the
    /// references past maxReferences (the lists alone may, then the GPU refuses them clearly).
    uint32_t subcells() const {
        uint32_t s = m_params.subcells;
        while (s > 1 && m_lists.size() + size_t(s * s * s) * m_maskWords > m_params.maxReferences)
            s = s / 2;
        return s;
    }

    /// Places every leaf's block (masks zeroed, then its list) in the references, with s
    /// sub-cells per axis.
    void layOut(uint32_t s) {
        m_tree.subcells = s;
        m_tree.stats.maskWords = size_t(s * s * s) * m_maskWords;
        const size_t total = m_lists.size() + m_tree.stats.maskWords;
        if (total > VMLS_OCTREE_OFFSET_MASK)
            fail("the octree needs more than 2^31 references; raise leaf_samples");
        m_tree.refs.assign(total, 0u);
        size_t block = 0;
        for (LeafJob& leaf : m_leaves) {
            leaf.block = block;
            m_tree.nodes[leaf.node] = {kOctreeLeaf | uint32_t(block), leaf.count};
            block += size_t(s * s * s) * shared::octreeMaskWords(leaf.count);
            std::copy_n(m_lists.begin() + ptrdiff_t(leaf.list), leaf.count,
                        m_tree.refs.begin() + ptrdiff_t(block));
            block += leaf.count;
        }
        m_lists = {};
    }

    /// Sets the sub-cell masks of every leaf (bit k of a sub-cell's mask when entry k of the
    /// list reaches into it), the leaves shared among threads; returns the mean entries per
    /// sub-cell, weighted by volume, over the leaves with a non-empty list.
    double fillMasks() {
        const uint32_t s = m_tree.subcells;
        std::atomic<size_t> next{0};
        std::vector<double> visitVolume(std::max(1u, std::thread::hardware_concurrency()), 0.0);
        auto work = [&](size_t thread) {
            for (size_t j = next++; j < m_leaves.size(); j = next++) {
                const LeafJob& leaf = m_leaves[j];
                if (leaf.count == 0) continue;
                const uint32_t words = shared::octreeMaskWords(leaf.count);
                uint32_t* masks = m_tree.refs.data() + leaf.block;
                const uint32_t* list = masks + size_t(s * s * s) * words;
                const double sub = leaf.size / double(s);
                size_t visits = 0;
                for (uint32_t k = 0; k < leaf.count; ++k) {
                    // Only the sub-cells the support's box reaches, each tested exactly.
                    const uint32_t i = list[k];
                    const dvec3 reach = m_extents[i] + 1e-5 * sub + m_absolutePad;
                    const dvec3 p = m_points.positions[i] - leaf.lo;
                    const glm::ivec3 c0 = glm::clamp(glm::ivec3(glm::floor((p - reach) / sub)), 0, int(s) - 1);
                    const glm::ivec3 c1 = glm::clamp(glm::ivec3(glm::floor((p + reach) / sub)), 0, int(s) - 1);
                    for (int z = c0.z; z <= c1.z; ++z)
                        for (int y = c0.y; y <= c1.y; ++y)
                            for (int x = c0.x; x <= c1.x; ++x) {
                                if (!overlaps(i, leaf.lo + sub * dvec3(x, y, z), sub)) continue;
                                const uint32_t c = uint32_t(x) + s * (uint32_t(y) + s * uint32_t(z));
                                masks[size_t(c) * words + k / 32] |= 1u << (k % 32);
                                ++visits;
                            }
                }
                visitVolume[thread] += leaf.size * leaf.size * leaf.size * double(visits) / double(s * s * s);
            }
        };
        std::vector<std::thread> threads;
        for (size_t t = 1; t < visitVolume.size(); ++t) threads.emplace_back(work, t);
        work(0);
        for (std::thread& t : threads) t.join();
        double occupied = 0.0, visited = 0.0;
        for (const LeafJob& leaf : m_leaves)
            if (leaf.count > 0) occupied += leaf.size * leaf.size * leaf.size;
        for (double v : visitVolume) visited += v;
        return occupied > 0.0 ? visited / occupied : 0.0;
    }

    void node(uint32_t index, const dvec3& lo, double size, std::vector<uint32_t> candidates,
              uint32_t depth) {
        double meanReach = 0.0;
        for (uint32_t i : candidates) meanReach += m_reach[i];
        if (!candidates.empty()) meanReach /= double(candidates.size());
        const bool leaf = candidates.size() <= m_params.leafSamples ||
                          depth >= m_params.maxDepth || size < meanReach;
        if (leaf) {
            // The list now; layOut places it after its masks once the sub-cells are chosen.
            const uint32_t count = uint32_t(candidates.size());
            m_leaves.push_back({index, m_lists.size(), 0, count, lo, size});
            m_lists.insert(m_lists.end(), candidates.begin(), candidates.end());
            m_maskWords += shared::octreeMaskWords(count);
            m_tree.stats.depth = std::max(m_tree.stats.depth, depth);
            ++m_tree.stats.leaves;
            m_tree.stats.maxLeafList = std::max(m_tree.stats.maxLeafList, count);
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
    double m_absolutePad = 0.0;
    struct LeafJob {
        uint32_t node;  // its index in the nodes
        size_t list;    // its list's offset in m_lists
        size_t block;   // its block's offset in the references (layOut)
        uint32_t count;
        dvec3 lo;
        double size;
    };
    std::vector<LeafJob> m_leaves;
    std::vector<uint32_t> m_lists;  // the leaves' lists, concatenated
    size_t m_maskWords = 0;         // per sub-cell, over all leaves

    /// Does sample i's support overlap the cube [lo, lo + size]? Inflated by a relative 1e-5 of
    /// the cube and 1e-6 of the root's edge, so that a float query that rounds across a
    /// splitting plane (of a node or of a sub-cell) still finds every sample whose support
    /// holds it. Balls: exact. Ellipsoids: conservative, by separating
    /// axes (the cube's 3 and the ellipsoid's 3 principal axes; an overlap is kept unless one of
    /// them separates).
    bool overlaps(uint32_t i, const dvec3& lo, double size) const {
        const dvec3& p = m_points.positions[i];
        const double pad = 1e-5 * size + m_absolutePad;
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
    if (params.rootSize > 0.0) {
        if (glm::any(glm::lessThan(box.lo, params.rootLo)) ||
            glm::any(glm::greaterThan(box.hi, params.rootLo + dvec3(params.rootSize))))
            fail("internal: the given octree root cube does not hold every support");
        tree.lo = params.rootLo;
        tree.size = params.rootSize;
    }
    if (params.subcells < 1 || params.subcells > 8)
        fail("octree sub-cells per axis must be 1 to 8, not ", params.subcells);
    builder.setRootSize(tree.size);
    std::vector<uint32_t> all(points.size());
    for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    tree.nodes.resize(1);
    builder.node(0, tree.lo, tree.size, std::move(all), 0);
    builder.layOut(builder.subcells());
    tree.stats.nodes = uint32_t(tree.nodes.size());
    tree.stats.meanLeafList = double(tree.refs.size() - tree.stats.maskWords) / double(tree.stats.leaves);
    tree.stats.meanSubcellList = builder.fillMasks();
    tree.stats.referencesPerSample = double(tree.refs.size() - tree.stats.maskWords) / double(points.size());
    tree.stats.bytes = tree.nodes.size() * sizeof(glm::uvec2) + tree.refs.size() * sizeof(uint32_t);
    tree.stats.buildMs = nowMs() - start;
    return tree;
}

RedundantOctree::Leaf RedundantOctree::leafAt(const dvec3& x) const {
    Leaf leaf;
    leaf.lo = this->lo;
    leaf.size = this->size;
    if (glm::any(glm::lessThan(x, leaf.lo)) || glm::any(glm::greaterThan(x, leaf.lo + leaf.size)))
        return leaf;
    uint32_t n = 0;
    while (!(nodes[n].x & kOctreeLeaf)) {
        leaf.size *= 0.5;
        const dvec3 mid = leaf.lo + leaf.size;
        const glm::uvec3 upper(glm::greaterThanEqual(x, mid));
        leaf.lo += leaf.size * dvec3(upper);
        n = nodes[n].x + shared::octreeOctant(upper);
    }
    leaf.block = nodes[n].x & VMLS_OCTREE_OFFSET_MASK;
    leaf.count = nodes[n].y;
    return leaf;
}

std::span<const uint32_t> RedundantOctree::leafList(const dvec3& x) const {
    const Leaf leaf = leafAt(x);
    if (leaf.count == 0) return {};
    const size_t masks = size_t(subcells * subcells * subcells) * shared::octreeMaskWords(leaf.count);
    return {refs.data() + leaf.block + masks, leaf.count};
}

}  // namespace vmls
