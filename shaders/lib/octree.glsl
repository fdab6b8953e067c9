// The query of the redundant octree (src/points/octree.h, encoding in shared/octree_layout.h): the
// descent from the root to the leaf that holds a point, whose list names every sample whose support
// holds it (or, for tet_linear, every tet that may). No stack, no backtracking.
#ifndef VMLS_OCTREE_GLSL
#define VMLS_OCTREE_GLSL

#include "shared/octree_layout.h"

// The leaf of the redundant octree that holds world position x: its list's offset and count;
// count 0 outside the root cube. At most octreeInfo.y + 1 loop trips.
void octreeLeaf(vec3 x, out uint offset, out uint count) {
    vec3 lo = params.octreeRoot.xyz;
    float size = params.octreeRoot.w;
    offset = 0u;
    count = 0u;
    if (any(lessThan(x, lo)) || any(greaterThan(x, lo + size))) return;
    uvec2 node = texelFetch(octreeNodes, 0).xy;
    uint depth = params.octreeInfo.y;
    for (uint level = 0u; level < depth && (node.x & VMLS_OCTREE_LEAF) == 0u; ++level) {
        size *= 0.5;
        vec3 mid = lo + size;
        uvec3 o = uvec3(greaterThanEqual(x, mid));
        lo += size * vec3(o);
        node = texelFetch(octreeNodes, int(node.x + octreeOctant(o))).xy;
    }
    if ((node.x & VMLS_OCTREE_LEAF) == 0u) return;  // deeper than octreeInfo.y: a host bug
    offset = node.x & VMLS_OCTREE_OFFSET_MASK;
    count = node.y;
}

#endif
