// Flat node encoding of the redundant octree (src/points/octree.h builds it,
// shaders/lib/octree.glsl descends it): one RG32UI texel per node at VMLS_BINDING_OCTREE_NODES,
// the root at 0, and the leaves' blocks concatenated at VMLS_BINDING_OCTREE_REFS (R32UI).
//
// A leaf's block: its S^3 sub-cell masks, then its list of sample (or tet) indices. The leaf's
// cube is split into S x S x S sub-cells (S = octreeSubcells, RenderParams.octreeInfo.z); the
// mask of a sub-cell holds W = ceil(count / 32) words, bit k of word w set when entry 32 w + k of
// the list may hold a point of that sub-cell. So a query visits the entries of its sub-cell only:
// about the candidates of a leaf S times smaller, for W S^3 words per leaf instead of the lists
// of S^3 leaves.
#ifndef VMLS_OCTREE_LAYOUT_H
#define VMLS_OCTREE_LAYOUT_H

#include "shared/prelude.h"

// node.x of a leaf: VMLS_OCTREE_LEAF | the offset of its block in the references, node.y = the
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

/// Mask words per sub-cell of a leaf whose list has `count` entries.
VMLS_INLINE uint octreeMaskWords(uint count) { return (count + 31u) / 32u; }

/// The sub-cell (0 .. s^3 - 1) of a leaf holding a point at `unit` = (point - leaf's lowest
/// corner) / leaf's edge, s sub-cells per axis; clamped, so that a point on the leaf's upper
/// faces, or rounded just past them, falls in the last one.
VMLS_INLINE uint octreeSubcell(vec3 unit, uint s) {
    uvec3 c = uvec3(clamp(ivec3(floor(unit * float(s))), ivec3(0), ivec3(int(s) - 1)));
    return c.x + s * (c.y + s * c.z);
}

VMLS_SHARED_END

#endif
