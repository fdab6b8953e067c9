// The query of the redundant octree (src/points/octree.h, encoding in shared/octree_layout.h): the
// descent from the root to the leaf that holds a point, and the walk over the entries of its list
// that the mask of the point's sub-cell names: every sample whose support holds the point (or,
// for tet_linear, every tet that may). No stack, no backtracking, no nested loop.
#ifndef VMLS_OCTREE_GLSL
#define VMLS_OCTREE_GLSL

#include "shared/octree_layout.h"

// The walk over one query's candidates: octreeCursor finds the leaf and the sub-cell, and each
// octreeNext yields the next candidate in list order (or kOctreeNone, to be passed over),
// visiting each mask word once.
struct OctreeCursor {
    uint masks;  // offset of the sub-cell's mask words in the references
    uint list;   // offset of the leaf's list
    uint words;  // mask words of the sub-cell
    uint word;   // the word being walked
    uint bits;   // its candidates not yet visited
};

// The last leaf this invocation descended to: consecutive evaluations along a ray mostly fall in
// the same leaf, and a point inside its cube [lo, lo + size) is one the descent would take there.
vec3 gLeafLo = vec3(0.0);
float gLeafSize = 0.0;  // 0: none yet
uvec2 gLeafNode = uvec2(0u);

// The cursor of world position x: none outside the root cube. At most octreeInfo.y + 1 loop trips.
OctreeCursor octreeCursor(vec3 x) {
    OctreeCursor c = OctreeCursor(0u, 0u, 0u, 0u, 0u);
    vec3 lo = gLeafLo;
    float size = gLeafSize;
    uvec2 node = gLeafNode;
    if (!(all(greaterThanEqual(x, lo)) && all(lessThan(x, lo + size)))) {
        lo = params.octreeRoot.xyz;
        size = params.octreeRoot.w;
        if (any(lessThan(x, lo)) || any(greaterThan(x, lo + size))) return c;
        node = texelFetch(octreeNodes, 0).xy;
        uint depth = params.octreeInfo.y;
        for (uint level = 0u; level < depth && (node.x & VMLS_OCTREE_LEAF) == 0u; ++level) {
            size *= 0.5;
            vec3 mid = lo + size;
            uvec3 o = uvec3(greaterThanEqual(x, mid));
            lo += size * vec3(o);
            node = texelFetch(octreeNodes, int(node.x + octreeOctant(o))).xy;
        }
        if ((node.x & VMLS_OCTREE_LEAF) == 0u) return c;  // deeper than octreeInfo.y: a host bug
        gLeafLo = lo;
        gLeafSize = size;
        gLeafNode = node;
    }
    if (node.y == 0u) return c;
    uint s = params.octreeInfo.z;
    uint block = node.x & VMLS_OCTREE_OFFSET_MASK;
    c.words = octreeMaskWords(node.y);
    c.masks = block + octreeSubcell((x - lo) / size, s) * c.words;
    c.list = block + s * s * s * c.words;
    c.bits = texelFetch(octreeRefs, int(c.masks)).r;
    return c;
}

// What octreeNext yields for a mask word with no candidate: the caller goes on to the next call.
const uint kOctreeNone = 0xffffffffu;

// The next candidate of the walk (an index into the samples, or the tets; kOctreeNone after a
// mask word without one), false past the last. No loop inside: on lavapipe a loop nested in the
// walk's loop costs its control on every candidate (its removal made bucky_tets 1.15x faster).
// Loop trips of the caller over a whole walk: at most the candidates plus the mask words.
bool octreeNext(inout OctreeCursor c, out uint entry) {
    if (c.bits == 0u) {
        if (c.word + 1u >= c.words) {
            entry = 0u;
            return false;
        }
        c.word += 1u;
        c.bits = texelFetch(octreeRefs, int(c.masks + c.word)).r;
        if (c.bits == 0u) {
            entry = kOctreeNone;
            return true;
        }
    }
    uint k = uint(findLSB(c.bits));
    c.bits &= c.bits - 1u;
    entry = texelFetch(octreeRefs, int(c.list + 32u * c.word + k)).r;
    return true;
}

#endif
