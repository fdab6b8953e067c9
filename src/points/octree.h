// The redundant octree of Guennebaud et al. 2008 (MLS paper Sec. 5.2) for neighbour search: a
// sample is referenced by every leaf its support (ball or ellipsoid) overlaps, so the samples
// whose support holds a point x are all in the one leaf that holds x. A query descends from the
// root to that leaf and reads its contiguous list: no stack, no backtracking. Each leaf also holds
// a bit mask of its list per sub-cell (S x S x S of them), so that a query visits only the entries
// that may reach its sub-cell: close to the true neighbour count at a fraction of the memory of
// deeper leaves. Flat index-only encoding, the same on the host and in the shaders: declared in
// shaders/shared/octree_layout.h, walked by forEachCandidate here and by shaders/lib/octree.glsl.
#pragma once

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "core/math.h"
#include "points/point_set.h"
#include "shared/octree_layout.h"

namespace vmls {

struct OctreeParams {
    uint32_t leafSamples = 24;  // stop subdividing at this many references or fewer
    uint32_t maxDepth = 10;     // and at this depth (root = 0)
    // and at a node smaller than the mean support radius of its samples (edge < radius;
    // ellipsoids: the geometric mean of the semi-axes)
    uint32_t subcells = 4;  // sub-cells per axis of a leaf, each with a mask of the list (1..8)
    // and fewer (halved) where the masks would take the references past this many words: one
    // 128 MiB texel buffer of lavapipe
    size_t maxReferences = size_t(1) << 25;
    // rootSize > 0: this root cube instead of the one around the supports (a brick of a
    // data-parallel render takes the whole data's, so that its leaves are the whole tree's)
    dvec3 rootLo{0.0};
    double rootSize = 0.0;
};

struct OctreeStats {
    uint32_t depth = 0;  // deepest leaf
    uint32_t nodes = 0, leaves = 0;
    double meanLeafList = 0.0;  // references per leaf, over leaves that hold a point of the box
    uint32_t maxLeafList = 0;
    // Entries per sub-cell mask, over the sub-cells of leaves with a non-empty list, weighted by
    // their volume: the candidates a query visits, on average over the space the data covers.
    double meanSubcellList = 0.0;
    size_t maskWords = 0;
    double referencesPerSample = 0.0;
    size_t bytes = 0;  // nodes + references
    double buildMs = 0.0;
};

/// Bit of a node's x that marks a leaf (the rest is the offset of its list in refs).
constexpr uint32_t kOctreeLeaf = VMLS_OCTREE_LEAF;

class RedundantOctree {
public:
    /// Builds over the points' supports (balls or ellipsoids); the root is the cube around them.
    static RedundantOctree build(const PointSet& points, const OctreeParams& params = {});

    /// The reference list of the leaf that holds x, all of it (empty outside the root cube).
    std::span<const uint32_t> leafList(const dvec3& x) const;

    /// Calls f(index) for every entry of the leaf that holds x whose mask bit for x's sub-cell is
    /// set, in list order: a superset of the samples whose support holds x, the ones the GPU
    /// visits (shaders/lib/octree.glsl). None outside the root cube.
    template <class F>
    void forEachCandidate(const dvec3& x, F&& f) const {
        const Leaf leaf = leafAt(x);
        if (leaf.count == 0) return;
        const uint32_t words = shared::octreeMaskWords(leaf.count);
        const uint32_t sub = shared::octreeSubcell(vec3((x - leaf.lo) / leaf.size), subcells);
        const uint32_t* mask = refs.data() + leaf.block + sub * words;
        const uint32_t* list = refs.data() + leaf.block + subcells * subcells * subcells * words;
        for (uint32_t w = 0; w < words; ++w)
            for (uint32_t bits = mask[w]; bits != 0; bits &= bits - 1)
                f(list[32 * w + uint32_t(std::countr_zero(bits))]);
    }

    /// Flat encoding (shaders/shared/octree_layout.h): node.x = first child (8 consecutive, in
    /// the order of shared::octreeOctant) for an inner node; for a leaf kOctreeLeaf | offset of
    /// its block (masks, then list) in refs, node.y = its list's count.
    std::vector<glm::uvec2> nodes;
    std::vector<uint32_t> refs;
    dvec3 lo{0.0};      // root cube's lowest corner
    double size = 0.0;  // root cube's edge
    uint32_t subcells = 1;  // per axis of a leaf
    OctreeStats stats;

private:
    struct Leaf {
        uint32_t block = 0, count = 0;  // offset of its block in refs, its list's length
        dvec3 lo{0.0};                  // its cube
        double size = 0.0;
    };
    Leaf leafAt(const dvec3& x) const;
};

}  // namespace vmls
