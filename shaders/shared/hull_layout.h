// GPU layout of the hull kernel (Sec. 5: every interval of a ray inside the possibly nonconvex hull
// of irregular data): binding numbers, limits, flags and the structs in buffers. The bindings
// continue after raycast_layout.h's 0..6 so one descriptor set can hold both.
#ifndef VMLS_HULL_LAYOUT_H
#define VMLS_HULL_LAYOUT_H

#include "shared/prelude.h"

// Descriptor set 0.
#define VMLS_BINDING_HULL_NODES 7      // uniform texel buffer RGBA32UI: 2 texels per BVH node
#define VMLS_BINDING_HULL_TRIANGLES 8  // uniform texel buffer RGBA32F: 3 texels (v0, v1, v2)
#define VMLS_BINDING_HULL_RAYS 9       // storage buffer HullRay[]: input rays (or echoed rays)
#define VMLS_BINDING_HULL_OUT 10       // storage buffer HullRayIntervals[]

// Limits of one ray. Hits are kept sorted, the nearest VMLS_HULL_MAX_HITS of them; intervals
// beyond those (or beyond VMLS_HULL_MAX_INTERVALS) are lost and the ray is flagged.
#define VMLS_HULL_MAX_HITS 32
#define VMLS_HULL_MAX_INTERVALS 16
// Traversal stack entries; the builder keeps the BVH depth (root to leaf) at or below it.
#define VMLS_HULL_STACK 32
#define VMLS_HULL_LEAF_SIZE 4

// HullRayIntervals.info.y flags.
#define VMLS_HULL_FLAG_HIT_OVERFLOW 1u       // more hits than VMLS_HULL_MAX_HITS: far ones lost
#define VMLS_HULL_FLAG_INTERVAL_OVERFLOW 2u  // more intervals than VMLS_HULL_MAX_INTERVALS
#define VMLS_HULL_FLAG_TRUNCATED 4u          // the loop-trip budget ran out: traversal incomplete
#define VMLS_HULL_FLAG_STACK_OVERFLOW 8u     // the BVH was deeper than VMLS_HULL_STACK

// HullPush.mode.x.
#define VMLS_HULL_MODE_CAMERA 0u  // pinhole rays of RenderParams (lib/camera.glsl)
#define VMLS_HULL_MODE_RAYS 1u    // rays from the HullRay buffer

#ifdef __cplusplus
namespace vmls::shared {
using vec2 = glm::vec2;
}
#endif

VMLS_SHARED_BEGIN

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
    uvec4 rays;  // x = first image row (camera) or first ray (rays), y = rows or rays in the
                 // tile, z = image width (camera), w = 1 to write the camera rays to HullRay
    uvec4 mode;  // x = VMLS_HULL_MODE_*, y = loop-trip budget of one invocation, zw unused
};
VMLS_ASSERT_SIZE(HullPush, 32);

VMLS_SHARED_END

#endif
