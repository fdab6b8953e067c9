// GPU layout of the hull kernel (Sec. 5: every interval of a ray inside the possibly nonconvex hull
// of irregular data): binding numbers, limits, flags and the structs in buffers. The bindings
// continue after raycast_layout.h's 0..6 so one descriptor set can hold both.
#ifndef VMLS_HULL_LAYOUT_H
#define VMLS_HULL_LAYOUT_H

#include "shared/prelude.h"

// Descriptor set 0.
#define VMLS_BINDING_HULL_NODES 7      // uniform texel buffer RGBA32UI: VMLS_HULL_NODE_TEXELS per
                                       // BVH node (hullNodeTexel0, 1)
#define VMLS_BINDING_HULL_TRIANGLES 8  // uniform texel buffer RGBA32F: VMLS_HULL_TRIANGLE_TEXELS
                                       // per triangle in leaf order, xyz of v0, v1, v2 (w unused)
#define VMLS_BINDING_HULL_RAYS 9       // storage buffer HullRay[]: input rays (or echoed rays)
#define VMLS_BINDING_HULL_OUT 10       // storage buffer HullRayIntervals[]
#define VMLS_BINDING_HULL_BINS 11      // uniform texel buffer R32UI: the triangles of each screen
                                       // tile of a camera (HullTileBins below)

// Limits of one ray. Hits are kept sorted, the nearest VMLS_HULL_MAX_HITS of them; intervals
// beyond those (or beyond VMLS_HULL_MAX_INTERVALS) are lost and the ray is flagged.
#define VMLS_HULL_MAX_HITS 32
#define VMLS_HULL_MAX_INTERVALS 16
#define VMLS_HULL_LEAF_SIZE 4
// Loop trips an invocation keeps free for what follows a traversal step (pairing, writing) and
// for the last step (a leaf of up to VMLS_HULL_LEAF_SIZE triangles, each inserted with up to
// VMLS_HULL_MAX_HITS shifts): a walk stops where its trips plus these would pass the budget.
#define VMLS_HULL_TRIP_RESERVE \
    (VMLS_HULL_LEAF_SIZE * (VMLS_HULL_MAX_HITS + 1) + 2 * VMLS_HULL_MAX_HITS + 16)

// The flattened BVH (Hull::gpuData packs it, lib/hull.glsl traverses it) in depth-first order:
// node 0 is the root, an inner node's first child is the next node, and every node holds its miss
// link, the node that follows its subtree (0 past the last). A walk without a stack goes to the
// next node where a box is hit and follows the miss link where it is missed or a leaf is done. A
// leaf's triangles are entries first .. first + count - 1 of the triangle texels. Box corners are
// relative to the hull's origin, rounded outwards to float.
#define VMLS_HULL_NODE_TEXELS 2u
#define VMLS_HULL_TRIANGLE_TEXELS 3u

// A camera's triangles by screen tile (src/hull/hull_bins.h builds them per view): the image is
// cut into tiles of VMLS_HULL_BIN_TILE x VMLS_HULL_BIN_TILE pixels, row-major, and tile k holds
// texels 2k (first) and 2k + 1 (count) at VMLS_BINDING_HULL_BINS; its list, texels first ..
// first + count - 1, names in leaf order (ascending) every triangle that the ray of one of its
// pixels may cross. A tile whose list would be longer than the walk is worth gets the count
// VMLS_HULL_BIN_WALK: its rays walk the BVH. A tile is one camera workgroup, so its rays read the
// same list.
#define VMLS_HULL_BIN_TILE 8u
#define VMLS_HULL_BIN_WALK 0xffffffffu

// HullRayIntervals.info.y flags.
#define VMLS_HULL_FLAG_HIT_OVERFLOW 1u       // more hits than VMLS_HULL_MAX_HITS: far ones lost
#define VMLS_HULL_FLAG_INTERVAL_OVERFLOW 2u  // more intervals than VMLS_HULL_MAX_INTERVALS
#define VMLS_HULL_FLAG_TRUNCATED 4u          // the loop-trip budget ran out: traversal incomplete

// HullPush.mode.x.
#define VMLS_HULL_MODE_CAMERA 0u  // pinhole rays of RenderParams (lib/camera.glsl)
#define VMLS_HULL_MODE_RAYS 1u    // rays from the HullRay buffer
// HullPush.mode.z: what the kernel writes to HullRayIntervals.intervals.
#define VMLS_HULL_OUTPUT_INTERVALS 0u  // the intervals inside the hull
#define VMLS_HULL_OUTPUT_HITS 1u       // the crossings within HullPush.clipLo..clipHi, unpaired:
                                       // (t, 1 = entering) in ray order (a brick's part of the
                                       // hull, which alone cannot tell inside from outside)

VMLS_SHARED_BEGIN

// Bits of a leaf's second texel that hold its triangle count (at most VMLS_HULL_LEAF_SIZE); the
// first triangle above them, so a hull has fewer than 2^29 triangles.
#define VMLS_HULL_COUNT_BITS 3u

/// The first texel of a BVH node: the float bits of its box's lowest corner, and its miss link.
VMLS_INLINE uvec4 hullNodeTexel0(vec3 lo, uint miss) { return uvec4(floatBitsToUint(lo), miss); }
/// The second texel: the float bits of its box's highest corner, and a leaf's first triangle and
/// triangle count (0 for an inner node).
VMLS_INLINE uvec4 hullNodeTexel1(vec3 hi, uint first, uint count) {
    return uvec4(floatBitsToUint(hi), (first << VMLS_HULL_COUNT_BITS) | count);
}
VMLS_INLINE vec3 hullNodeLo(uvec4 texel0) { return uintBitsToFloat(uvec3(texel0)); }
VMLS_INLINE uint hullNodeMiss(uvec4 texel0) { return texel0.w; }
VMLS_INLINE vec3 hullNodeHi(uvec4 texel1) { return uintBitsToFloat(uvec3(texel1)); }
VMLS_INLINE uint hullNodeFirst(uvec4 texel1) { return texel1.w >> VMLS_HULL_COUNT_BITS; }
VMLS_INLINE uint hullNodeCount(uvec4 texel1) {
    return texel1.w & ((1u << VMLS_HULL_COUNT_BITS) - 1u);
}

/// One ray: origin and direction (need not be normalized; t is in units of |dir|).
struct HullRay {
    vec4 origin;  // xyz world, w unused
    vec4 dir;     // xyz world, w unused
};
VMLS_ASSERT_SIZE(HullRay, 32);

/// The intervals of one ray inside the hull, in ray order, t >= 0.
struct HullRayIntervals {
    uvec4 info;  // x = interval count, y = VMLS_HULL_FLAG_*, z = loop trips, w = hits found
    vec2 intervals[VMLS_HULL_MAX_INTERVALS];  // (t_in, t_out)
};
VMLS_ASSERT_SIZE(HullRayIntervals, 16 + 8 * VMLS_HULL_MAX_INTERVALS);

/// Push constants of one dispatch (a tile of rays).
struct HullPush {
    uvec4 rays;  // x = first image row of the dispatch (camera) or first ray (rays), y = its
                 // rows or rays, z = image width (camera), w = 1 to write the camera rays to
                 // HullRay
    uvec4 mode;  // x = VMLS_HULL_MODE_*, y = loop-trip budget of one invocation, z =
                 // VMLS_HULL_OUTPUT_*, w unused
    vec4 clipLo;  // VMLS_HULL_OUTPUT_HITS: the box whose crossings are kept (relative to the
    vec4 clipHi;  // hull's origin; w unused)
    uvec4 rect;   // camera: x = the dispatch's first column, y = its columns (rays.x and rays.y
                  // give its rows), z = 1 to read the tile lists at VMLS_BINDING_HULL_BINS (0:
                  // every ray walks the BVH), w = the first row of the output (the tile of rays)
};
VMLS_ASSERT_SIZE(HullPush, 80);

VMLS_SHARED_END

#endif
