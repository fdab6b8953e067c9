// The redundant octree of Guennebaud et al. 2008 (MLS paper Sec. 5.2) for neighbour search: a
// sample is referenced by every leaf its support (ball or ellipsoid) overlaps, so the samples
// whose support holds a point x are all in the one leaf that holds x. A query descends from the root to that
// leaf and reads its contiguous list: no stack, no backtracking. Flat index-only encoding, the
// same on the host and in the shaders: declared in shaders/shared/octree_layout.h, descended by
// leafList here and by shaders/lib/octree.glsl.
#pragma once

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
};

struct OctreeStats {
    uint32_t depth = 0;  // deepest leaf
    uint32_t nodes = 0, leaves = 0;
    double meanLeafList = 0.0;  // references per leaf, over leaves that hold a point of the box
    uint32_t maxLeafList = 0;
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

    /// The reference list of the leaf that holds x (empty outside the root cube).
    std::span<const uint32_t> leafList(const dvec3& x) const;

    /// Flat encoding (shaders/shared/octree_layout.h): node.x = first child (8 consecutive, in
    /// the order of shared::octreeOctant) for an inner node; for a leaf kOctreeLeaf | offset into
    /// refs, node.y = its count.
    std::vector<glm::uvec2> nodes;
    std::vector<uint32_t> refs;
    dvec3 lo{0.0};      // root cube's lowest corner
    double size = 0.0;  // root cube's edge
    OctreeStats stats;
};

}  // namespace vmls
