// Flat node encoding of the redundant octree (src/points/octree.h builds it,
// shaders/lib/octree.glsl descends it): one RG32UI texel per node at VMLS_BINDING_OCTREE_NODES,
// the root at 0, and the leaves' lists of sample (or tet) indices concatenated at
// VMLS_BINDING_OCTREE_REFS.
#ifndef VMLS_OCTREE_LAYOUT_H
#define VMLS_OCTREE_LAYOUT_H

#include "shared/prelude.h"

// node.x of a leaf: VMLS_OCTREE_LEAF | the offset of its list in the references, node.y = the
// list's length. node.x of an inner node: the index of its first child (the 8 children are
// consecutive, in the order of octreeOctant), node.y = 0.
#define VMLS_OCTREE_LEAF 0x80000000u
#define VMLS_OCTREE_OFFSET_MASK 0x7fffffffu

VMLS_SHARED_BEGIN

/// The child of a node holding a point, from whether the point lies in the upper half of the node
/// along x, y and z (each 0 or 1): its offset from the first child.
VMLS_INLINE uint octreeOctant(uvec3 upper) { return upper.x | (upper.y << 1u) | (upper.z << 2u); }

/// The inverse of octreeOctant: which halves of its parent a child covers (each 0 or 1).
VMLS_INLINE uvec3 octreeOctantUpper(uint octant) {
    return uvec3(octant & 1u, (octant >> 1u) & 1u, (octant >> 2u) & 1u);
}

VMLS_SHARED_END

#endif
