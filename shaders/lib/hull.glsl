// The hull of irregular data on the GPU (Sec. 5): stackless BVH traversal by miss links and the
// watertight ray-triangle test of Woop, Benthin and Wald (2013) in float, collecting the nearest
// VMLS_HULL_MAX_HITS crossings sorted by t, then pairing them into the intervals inside the hull.
// The same algorithm as src/hull/hull.cpp (there in double); see src/hull/README.md.
#ifndef VMLS_HULL_GLSL
#define VMLS_HULL_GLSL

#extension GL_EXT_control_flow_attributes : require

#include "shared/hull_layout.h"

layout(set = 0, binding = VMLS_BINDING_HULL_NODES) uniform usamplerBuffer hullNodes;
layout(set = 0, binding = VMLS_BINDING_HULL_TRIANGLES) uniform samplerBuffer hullTriangles;
layout(set = 0, binding = VMLS_BINDING_HULL_BINS) uniform usamplerBuffer hullBins;

const uint kHullReserve = uint(VMLS_HULL_TRIP_RESERVE);

struct HullRaySpace {
    vec3 origin;
    ivec3 k;  // kx, ky, kz: kz the largest |dir| component
    vec3 s;   // sx, sy, sz: the shear and scale to ray space
};

// Results of hullCollect (private to the invocation). The nearest kHullNear hits are indexed by
// constants only (unrolled loops), so that they live in registers: indexed at run time they
// would be scratch memory on lavapipe, where each access is a gather (this took half the hull
// pass's time). The rest, up to VMLS_HULL_MAX_HITS in all, are in hullFar: few rays have them.
const int kHullNear = 8;
const int kHullFar = VMLS_HULL_MAX_HITS - kHullNear;
vec2 hullNear[kHullNear];  // (t, 1 = entering), sorted by t; (inf, 0) past the count
vec2 hullFar[kHullFar];    // hits kHullNear.., sorted by t
uint hullHitCount;    // stored hits
uint hullHitsTotal;   // all hits found
int hullDepth0;       // leaving minus entering over all hits: 1 when the origin is inside
uint hullFlags;       // VMLS_HULL_FLAG_*
uint hullTrips;       // loop trips so far
vec2 hullTRange;  // crossings outside [x, y] are not counted (set before hullCollect)

// Where hullPair puts the k-th interval inside the hull (k < VMLS_HULL_MAX_INTERVALS): defined by
// the shader that includes this file, so the intervals go straight to its output.
void hullEmitInterval(uint k, vec2 interval);

HullRaySpace hullRaySpace(vec3 origin, vec3 dir) {
    HullRaySpace r;
    vec3 a = abs(dir);
    int kz = 0;
    if (a.y > a[kz]) kz = 1;
    if (a.z > a[kz]) kz = 2;
    int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
    if (dir[kz] < 0.0) { int tmp = kx; kx = ky; ky = tmp; }  // keep the winding
    r.origin = origin;
    r.k = ivec3(kx, ky, kz);
    r.s = vec3(dir[kx] / dir[kz], dir[ky] / dir[kz], 1.0 / dir[kz]);
    return r;
}

// A vertex in ray space; `precise` forbids fused multiply-adds, so a shared vertex gets identical
// coordinates in every triangle.
vec3 hullProject(HullRaySpace r, vec3 v) {
    precise vec3 a = v - r.origin;
    precise float x = a[r.k.x] - r.s.x * a[r.k.z];
    precise float y = a[r.k.y] - r.s.y * a[r.k.z];
    precise float z = r.s.z * a[r.k.z];
    return vec3(x, y, z);
}

// Sign of E(P, Q) = Qx*Py - Qy*Px, exactly antisymmetric in P and Q. An exact zero is refined by
// the products' rounding errors (fma; exact where fma is fused, 0 = no information otherwise)
// and then by a symbolic perturbation of the ray to (eps, eps^2), a top-left rule.
int hullEdgeSign(vec2 p, vec2 q, out float e) {
    precise float a = q.x * p.y;
    precise float b = q.y * p.x;
    precise float e0 = a - b;
    e = e0;
    if (e0 != 0.0) return e0 > 0.0 ? 1 : -1;
    precise float d = fma(q.x, p.y, -a) - fma(q.y, p.x, -b);
    if (d != 0.0) return d > 0.0 ? 1 : -1;
    if (q.y != p.y) return q.y > p.y ? 1 : -1;
    if (p.x != q.x) return p.x > q.x ? 1 : -1;
    return 0;
}

// The watertight test of triangle `tri` (leaf order); true on a hit with t >= 0.
bool hullIntersect(HullRaySpace r, uint tri, out float t, out bool entering) {
    int base = int(VMLS_HULL_TRIANGLE_TEXELS * tri);
    vec3 A = hullProject(r, texelFetch(hullTriangles, base).xyz);
    vec3 B = hullProject(r, texelFetch(hullTriangles, base + 1).xyz);
    vec3 C = hullProject(r, texelFetch(hullTriangles, base + 2).xyz);
    float U, V, W;
    int su = hullEdgeSign(B.xy, C.xy, U);
    int sv = hullEdgeSign(C.xy, A.xy, V);
    int sw = hullEdgeSign(A.xy, B.xy, W);
    t = 0.0;
    entering = su > 0;
    if (su == 0 || su != sv || su != sw) return false;
    float det = U + V + W;
    float T = U * A.z + V * B.z + W * C.z;
    t = det != 0.0 ? T / det : (A.z + B.z + C.z) / 3.0;
    return t >= 0.0;
}

// Conservative slab test (Ize 2013: tFar scaled up by 1 + 2 gamma_3); the boxes are padded too.
bool hullBoxHit(vec3 lo, vec3 hi, vec3 origin, vec3 invDir) {
    vec3 t0 = (lo - origin) * invDir, t1 = (hi - origin) * invDir;
    vec3 tMin = min(t0, t1), tMax = max(t0, t1);
    float tNear = max(max(tMin.x, tMin.y), max(tMin.z, 0.0));
    float tFar = min(min(tMax.x, tMax.y), tMax.z) * 1.0000008;
    return tNear <= tFar;
}

void hullInsert(float t, bool entering) {
    if (t < hullTRange.x || t > hullTRange.y) return;
    hullHitsTotal++;
    hullDepth0 += entering ? -1 : 1;
    if (hullHitCount == VMLS_HULL_MAX_HITS) {
        // Keep the nearest: the farthest stored hit (or this one) is lost.
        hullFlags |= VMLS_HULL_FLAG_HIT_OVERFLOW;
        if (t >= hullFar[kHullFar - 1].x) return;
        hullHitCount--;
    }
    // Into the near hits by a chain of compare-and-swaps: the new hit settles after the stored
    // hits of equal t, and the farthest of them (or an empty slot) falls out.
    vec2 carry = vec2(t, entering ? 1.0 : 0.0);
    bool placed = false;  // the new hit is among the near ones, and carry a stored hit
    [[unroll]] for (int k = 0; k < kHullNear; ++k) {
        vec2 stored = hullNear[k];
        bool before = carry.x < stored.x;
        hullNear[k] = before ? carry : stored;
        carry = before ? stored : carry;
        placed = placed || before;
    }
    // A hit that fell out goes into the far ones, by insertion: a stored one before the far hits
    // of equal t (they came after it), the new one after them.
    if (hullHitCount >= uint(kHullNear)) {
        uint j = hullHitCount - uint(kHullNear);
        while (j > 0u && (placed ? hullFar[j - 1u].x >= carry.x : hullFar[j - 1u].x > carry.x)) {
            hullTrips++;
            hullFar[j] = hullFar[j - 1u];
            j--;
        }
        hullFar[j] = carry;
    }
    hullHitCount++;
}

// The state hullCollect and hullCollectList start from: no hits yet.
void hullCollectBegin() {
    hullHitCount = 0u;
    [[unroll]] for (int k = 0; k < kHullNear; ++k)
        hullNear[k] = vec2(uintBitsToFloat(0x7f800000u), 0.0);
    hullHitsTotal = 0u;
    hullDepth0 = 0;
    hullFlags = 0u;
    hullTrips = 0u;
}

// Whether the walk must stop before its next step; flags the ray then.
bool hullOutOfTrips(uint budget) {
    if (hullTrips + kHullReserve <= budget) return false;
    hullFlags |= VMLS_HULL_FLAG_TRUNCATED;
    return true;
}

void hullTestTriangle(HullRaySpace r, uint tri) {
    float t;
    bool entering;
    if (hullIntersect(r, tri, t, entering)) hullInsert(t, entering);
}

// Every crossing of the ray with the surface at t >= 0, within `budget` loop trips.
void hullCollect(vec3 origin, vec3 dir, uint budget) {
    hullCollectBegin();
    HullRaySpace r = hullRaySpace(origin, dir);
    // Zero components become huge finite ones of the same sign: no 0 * inf in the slab test.
    vec3 invDir;
    for (int k = 0; k < 3; ++k)
        invDir[k] = dir[k] != 0.0 ? 1.0 / dir[k] : ((floatBitsToUint(dir[k]) >> 31) != 0u ? -1e30 : 1e30);
    // Stackless: a private stack is scratch memory on lavapipe, each push and pop a gather.
    uint node = 0u;
    while (true) {
        hullTrips++;
        if (hullOutOfTrips(budget)) break;
        uvec4 n0 = texelFetch(hullNodes, int(VMLS_HULL_NODE_TEXELS * node));
        uvec4 n1 = texelFetch(hullNodes, int(VMLS_HULL_NODE_TEXELS * node + 1u));
        if (hullBoxHit(hullNodeLo(n0), hullNodeHi(n1), origin, invDir)) {
            uint first = hullNodeFirst(n1), count = hullNodeCount(n1);
            if (count == 0u) {
                node++;
                continue;
            }
            for (uint i = 0u; i < count; ++i) {
                hullTrips++;
                hullTestTriangle(r, first + i);
            }
        }
        node = hullNodeMiss(n0);
        if (node == 0u) break;
    }
}

// The same crossings from a tile's list (texels first .. first + count - 1 of hullBins, triangles
// in leaf order: the order in which the walk meets them, so ties in t come out as they do there).
void hullCollectList(vec3 origin, vec3 dir, uint first, uint count, uint budget) {
    hullCollectBegin();
    HullRaySpace r = hullRaySpace(origin, dir);
    for (uint i = 0u; i < count; ++i) {
        hullTrips++;
        if (hullOutOfTrips(budget)) break;
        hullTestTriangle(r, texelFetch(hullBins, int(first + i)).r);
    }
}

// The crossings of the ray of `pixel`: from its tile's list (`binned`, VMLS_BINDING_HULL_BINS) or
// by the walk.
void hullCollectPixel(uvec2 pixel, uint width, bool binned, vec3 origin, vec3 dir, uint budget) {
    if (binned) {
        uint tilesX = (width + VMLS_HULL_BIN_TILE - 1u) / VMLS_HULL_BIN_TILE;
        uvec2 tile = pixel / VMLS_HULL_BIN_TILE;
        int k = int(2u * (tile.y * tilesX + tile.x));
        uint count = texelFetch(hullBins, k + 1).r;
        if (count != VMLS_HULL_BIN_WALK) {
            hullCollectList(origin, dir, texelFetch(hullBins, k).r, count, budget);
            return;
        }
    }
    hullCollect(origin, dir, budget);
}

// The stored hits as intervals inside the surface (the union: an interval opens when the depth
// rises to 1 and closes when it falls to 0), given to hullEmitInterval in ray order; returns
// their count. Touching intervals are merged, so the last one is held back until the next opens.
// After a hit overflow the intervals are exact up to the last stored hit, where an open one is
// closed.
// The state of hullPair's walk over the hits.
struct HullPairing {
    uint count;   // emitted intervals, plus the held one
    bool held;    // an interval waiting for what follows (touching intervals are merged)
    vec2 last;    // that interval
    int depth;
    float open;
    float lastT;  // the last hit's t
};

void hullPairClose(inout HullPairing p, float close) {
    if (!(close > p.open)) return;  // zero length
    if (p.held && p.last.y >= p.open) {
        p.last.y = close;  // leave and re-enter at one point
    } else if (p.count == VMLS_HULL_MAX_INTERVALS) {
        hullFlags |= VMLS_HULL_FLAG_INTERVAL_OVERFLOW;
    } else {
        if (p.held) hullEmitInterval(p.count - 1u, p.last);
        p.last = vec2(p.open, close);
        p.held = true;
        p.count++;
    }
}

void hullPairHit(inout HullPairing p, vec2 h) {
    p.lastT = h.x;
    if (h.y > 0.5) {
        if (++p.depth == 1) p.open = h.x;
    } else if (p.depth-- == 1) {
        hullPairClose(p, h.x);
    }
}

uint hullPair() {
    HullPairing p = HullPairing(0u, false, vec2(0.0), hullDepth0, 0.0, 0.0);
    [[unroll]] for (int k = 0; k < kHullNear; ++k)
        if (uint(k) < hullHitCount) hullPairHit(p, hullNear[k]);
    for (uint i = uint(kHullNear); i < hullHitCount; ++i) {
        hullTrips++;
        hullPairHit(p, hullFar[i - uint(kHullNear)]);
    }
    if ((hullFlags & VMLS_HULL_FLAG_HIT_OVERFLOW) != 0u && p.depth > 0 && hullHitCount > 0u)
        hullPairClose(p, p.lastT);
    if (p.held) hullEmitInterval(p.count - 1u, p.last);
    return p.count;
}

#endif
