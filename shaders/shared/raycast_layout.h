// GPU layout of the ray caster and the MLS probe: binding numbers, specialization-constant ids and
// the structs in buffers. Every struct uses only 16-byte members so std140/std430 equal C++ layout.
#ifndef VMLS_RAYCAST_LAYOUT_H
#define VMLS_RAYCAST_LAYOUT_H

#include "shared/prelude.h"

// Descriptor set 0.
#define VMLS_BINDING_VOLUME 0    // uniform texel buffer R32F: samples, index i + nx*(j + ny*k)
#define VMLS_BINDING_TABLES 1    // uniform texel buffer RGBA32F: [(level*N + iBack)*N + iFront]
#define VMLS_BINDING_PARAMS 2    // uniform buffer RenderParams
#define VMLS_BINDING_RAYS 3      // storage buffer RayState[width*height]
#define VMLS_BINDING_COUNTERS 4  // storage buffer PassCounters
#define VMLS_BINDING_PROBE_IN 5  // storage buffer vec4[]: xyz world position
#define VMLS_BINDING_PROBE_OUT 6 // storage buffer ProbeResult[]
// Scattered samples (tet-mesh vertices, points) and their redundant octree; 7..11 are the hull's.
#define VMLS_BINDING_POINTS 12        // uniform texel buffer RGBA32F: xyz world position, w value
#define VMLS_BINDING_POINT_BALLS 13   // uniform texel buffer RGBA32F: xyz world position, w = 1 / h_i^2 (ball radius h_i)
#define VMLS_BINDING_OCTREE_NODES 14  // uniform texel buffer RG32UI: see src/points/octree.h
#define VMLS_BINDING_OCTREE_REFS 15   // uniform texel buffer R32UI: leaf lists of sample indices
#define VMLS_BINDING_OCTREE_OUT 16    // storage buffer uint[]: octree probe output
#define VMLS_BINDING_SPANS 17         // storage buffer RaySpans[width*height] (domain = spans)
#define VMLS_BINDING_TETS 18          // uniform texel buffer RGBA32UI: tet vertex indices (tet_linear)
#define VMLS_BINDING_VERTEX_GRADIENTS 19  // uniform texel buffer RGBA32F: vertex gradients (tet_linear)
#define VMLS_BINDING_POINT_METRICS 20  // uniform texel buffer RGBA32F: ellipsoidal supports M_i
                                       // (world^-2), VMLS_METRIC_TEXELS each (metricTexel0, 1)
#define VMLS_BINDING_SKIP 21  // uniform texel buffer R32UI: 1 per transparent macrocell, index
                              // x + dims.x * (y + dims.y * z) (src/skip/value_ranges.h)
// A volume of more samples than one texel buffer holds is split into parts of 2^shift samples
// (VMLS_SC_VOLUME_SHIFT): part 0 at VMLS_BINDING_VOLUME, part k at VMLS_BINDING_VOLUME_PART + k - 1.
#define VMLS_VOLUME_PARTS 4
#define VMLS_BINDING_VOLUME_PART 22  // 22..24: uniform texel buffers R32F, parts 1..3
// The RenderParams of VMLS_BINDING_PARAMS again, as a read-only storage buffer: the camera.
#define VMLS_BINDING_VIEW 25

// Spans inside the domain per ray, at most (a nonconvex hull gives several).
#define VMLS_MAX_SPANS 8

// Octree probe output: per point, the neighbour count then up to STRIDE - 1 sample indices.
#define VMLS_OCTREE_PROBE_STRIDE 512

// Specialization constants; the values of the options are those of shared/options.h.
#define VMLS_SC_WORKGROUP_X 0  // local_size_x
#define VMLS_SC_WORKGROUP_Y 1  // local_size_y
#define VMLS_SC_BASIS 2        // VMLS_BASIS_*: constant, linear, quadratic (Sec. 3.1.1)
#define VMLS_SC_GRADIENT 3     // VMLS_GRADIENT_*: approximate (Eq. 10), analytic (Eq. 9)
#define VMLS_SC_LIGHTING 4     // VMLS_LIGHTING_*: unshaded, preintegrated Blinn-Phong (weighted
                               // tables)
#define VMLS_SC_METHOD 5       // VMLS_METHOD_*: MLS, trilinear, cubic B-spline, analytic
                               // Marschner-Lobb, tet_linear (points = vertices, octree over tets)
#define VMLS_SC_WEIGHT 6       // VMLS_WEIGHT_*: (1-x^2)^4 (Eq. 6), interpolating (Eq. 8)
#define VMLS_SC_NEIGHBOURS 7   // VMLS_NEIGHBOURS_*: grid index window, points by redundant octree
#define VMLS_SC_DOMAIN 8       // VMLS_DOMAIN_*: where rays integrate, the box or the spans of
                               // RaySpans
#define VMLS_SC_SUPPORT 9      // VMLS_SUPPORT_*: supports of scattered samples, balls (radii) or
                               // ellipsoids (metrics, Eq. 7)
#define VMLS_SC_PIVOT 10       // float: the relative LDL^T pivot threshold (VMLS_PIVOT_RELATIVE)
#define VMLS_SC_SKIP 11        // int: 1 to leap over transparent macrocells (empty-space skipping)
#define VMLS_SC_VOLUME_SHIFT 12  // int: 0, the volume in one texel buffer; else log2 of the
                                 // samples per part (VMLS_VOLUME_PARTS)

// Macrocells one leap over transparent space crosses at most (lib/skip.glsl; the host's pass
// budget counts them); a longer empty stretch takes several leaps.
#define VMLS_SKIP_MAX_CELLS 32u

// Directional lights besides the headlight.
#define VMLS_MAX_LIGHTS 4

// Ray states (RayState.info.x, AdaptiveRayState.info.x).
#define VMLS_RAY_START 0u  // to enter span span.x in the next pass; the host clears states to 0
#define VMLS_RAY_LIVE 1u
#define VMLS_RAY_DONE 2u

// Deepest adaptive subdivision: l_max / l_min <= 2^12 gives levels 0..12.
#define VMLS_MAX_LEVELS 13

// Intervals one iteration of the adaptive pass judges at most before it makes its MLS evaluation
// (raycast_adaptive.comp; the host's pass budget counts them).
#define VMLS_ADAPTIVE_MAX_JUDGED (2u * VMLS_MAX_LEVELS + 2u)

// Relative LDL^T pivot threshold: a pivot D_k <= kPivot * A_kk means the neighbourhood does not
// determine the basis, and the evaluation falls back to a smaller basis (Sec. 5.1). Study 2 of
// docs/stability.md: on synthetic thin layers fits down to 1e-4 would still beat the fallback,
// but on the blunt fin with balls 1e-3 lets through fits whose float result is 17% of the range
// off the double one (1e-2: 1e-4). The default of [reconstruction] pivot.
#define VMLS_PIVOT_RELATIVE 1e-2

// Texels per sample at VMLS_BINDING_POINT_METRICS: the symmetric M_i of sample i in texels
// VMLS_METRIC_TEXELS * i + 0, 1.
#define VMLS_METRIC_TEXELS 2

// Largest factor by which a split piece of the predicted subdivision missed Eq. 17 that its
// sub-interval level counts (log4 of it: 12 levels).
#define VMLS_PREDICT_MAX_RHO 16777216.0

// Phases of a ray of the predicted subdivision (PredictedRayState.steps.w): what the next pass's
// first evaluation is for, or that the next span is to be entered first.
#define VMLS_PHASE_SPAN 0u   // enter span span.x (the host clears states to it)
#define VMLS_PHASE_ENTRY 1u  // the scalar at segment.x, where a span or a leap begins
#define VMLS_PHASE_END 2u    // the end of the current piece, at segment.z
#define VMLS_PHASE_SUB 3u    // the end of sub-interval steps.x of the current piece

VMLS_SHARED_BEGIN

/// The first texel of a symmetric support metric M (world^-2): (m00, m11, m22, m01).
VMLS_INLINE vec4 metricTexel0(mat3 m) { return vec4(m[0][0], m[1][1], m[2][2], m[1][0]); }
/// The second texel: (m12, m02, 0, 0).
VMLS_INLINE vec4 metricTexel1(mat3 m) { return vec4(m[2][1], m[2][0], 0.0, 0.0); }
/// M d from the two texels of M.
VMLS_INLINE vec3 metricTimes(vec4 t0, vec4 t1, vec3 d) {
    return vec3(t0.x * d.x + t0.w * d.y + t1.y * d.z,
                t0.w * d.x + t0.y * d.y + t1.x * d.z,
                t1.y * d.x + t1.x * d.y + t0.z * d.z);
}

/// Per-render constants, a uniform buffer at VMLS_BINDING_PARAMS; the same buffer is bound again
/// as a read-only storage buffer at VMLS_BINDING_VIEW (std140 and std430 lay it out alike), from
/// which the shaders read the camera (eye, forward, right, up). lavapipe inlines the values of
/// uniform-buffer scalars that decide branches and loops and compiles the shader again for every
/// set of values it meets. The scene's constants fold away (with all of the buffer read as
/// storage, the stent rendered 0.70x and the bucky ball 0.81x as fast, one run of 3 renders), but
/// a camera read from here made every new view of the window's previews a full LLVM compile of
/// about 250 ms (Mesa's disk cache hid it for views seen before). Storage buffers are not inlined.
struct RenderParams {
    vec4 eye;             // xyz camera position (world), w = length unit u (world, smallest spacing)
    vec4 forward;         // xyz f = normalize(target - eye), w = tan(fov/2)
    vec4 right;           // xyz r = normalize(f x up), w = aspect W/H
    vec4 up;              // xyz u = r x f, w unused
    vec4 boxLo;           // xyz domain min (world), w unused
    vec4 boxHi;           // xyz domain max (world), w unused
    vec4 gridOrigin;      // xyz world position of sample (0,0,0), w = support radius h (grid spacings)
    vec4 gridInvSpacing;  // xyz 1/spacing (1/world), w unused
    uvec4 gridDims;       // xyz samples per axis, w unused
    vec4 tableRange;      // x = scalar lo, y = scalar hi, z = l_0 (units: the standard step or
                          // l_max), w = opacity cutoff
    uvec4 tableInfo;      // x = N, y = number of levels (lengths l_0*2^-j), z = loop iterations
                          // per pass, w unused
    uvec4 image;          // x = width, y = height, z = probe point count, w unused
    vec4 adaptive;        // x = l_min (units), y = epsilon (Eq. 17), z = 1 to test extrema (Eq. 18)
    vec4 material;        // x = ambient, y = diffuse, z = specular, w = shininess
    uvec4 lightInfo;      // x = 1 for the headlight, y = number of lights, z = 1 to interpolate
                          // shading along intervals (preintegrated), 0 for one normal per interval
    vec4 lights[VMLS_MAX_LIGHTS];  // xyz unit vector towards the light, w = intensity
    vec4 shadingMisc;     // x = |grad f| (per world unit) below which the normal is undefined
    vec4 octreeRoot;      // xyz lowest corner of the octree's root cube (world), w = its edge
    uvec4 octreeInfo;     // x = number of samples, y = deepest leaf, z = sub-cells per axis of a leaf, w unused
    vec4 skipLo;          // xyz lowest corner of the macrocell grid of empty-space skipping, w unused
    vec4 skipInvCell;     // xyz 1 / macrocell edge (1/world), w unused
    uvec4 skipDims;       // xyz macrocells per axis, w unused
};
VMLS_ASSERT_SIZE(RenderParams, 400);

/// State of one ray between passes (Sec. 5: a pass advances every live ray by a bounded amount).
struct RayState {
    vec4 color;     // premultiplied rgb and alpha accumulated front to back (Eq. 14, 15)
    vec4 position;  // x = t of the last evaluated point (world, from the eye), y = scalar there,
                    // z = t where the ray leaves the box, w unused
    uvec4 info;     // x = VMLS_RAY_* state, y = index k of the next sample at k*step, z = MLS
                    // evaluations, w = fallbacks to the constant basis
    vec4 shade;     // xy = shading factors (k_d, k_s) at the last evaluated point, zw unused
    uvec4 span;     // x = index of the current span (state 0: the span to enter next), y, z = bits
                    // of the float lengths (world) leapt over and of the spans entered, w unused
};
VMLS_ASSERT_SIZE(RayState, 80);

/// State of one ray of the adaptive scheme between passes: the position inside the current piece
/// (an l_max interval or a table-length part of the clipped last one) and the stack of pending
/// interval ends (Sec. 4.2: left halves first).
struct AdaptiveRayState {
    vec4 color;    // premultiplied rgb and alpha accumulated front to back
    vec4 segment;  // x = start t of the current piece (world), y = exit t, z = start t of the
                   // clipped last interval, w = its length r (units; 0 until it begins)
    vec4 start;    // x = scalar at the current interval's start, y = its derivative along the ray
                   // (per unit), z, w = the same at the start of the clipped interval
    vec4 clipEnd;  // x = scalar at the exit, y = its derivative (evaluated when clipping begins),
                   // zw = shading factors (k_d, k_s) there
    vec4 shade;    // xy = shading factors at the current interval's start, zw = at the start of
                   // the clipped interval
    uvec4 info;    // x = VMLS_RAY_* state, y = start offset in the piece in units of l_J, z = MLS
                   // evaluations, w = fallbacks
    uvec4 depth;   // x = stack size, y = table level of the piece (J + 1: the tail below l_J),
                   // z = 1 if the piece ends at the exit, w = 1 if its end is interpolated
    vec4 stack[VMLS_MAX_LEVELS];  // pending ends: x = scalar, y = derivative, z = level of the
                                  // interval ending there, w unused
    vec4 stackShade[VMLS_MAX_LEVELS];  // xy = shading factors (k_d, k_s) of those ends
    uvec4 span;    // x = index of the current span, y, z = as RayState.span, w = bits of the
                   // float t where the last leap ended (no leap is tried there again)
};
VMLS_ASSERT_SIZE(AdaptiveRayState, 544);

/// State of one ray of the adaptive scheme with predicted subdivision between passes
/// (shaders/raycast_predicted.comp): the current piece, and where in its sub-intervals the ray
/// is. No stack: a piece is accepted whole or cut into equal sub-intervals.
struct PredictedRayState {
    vec4 color;    // premultiplied rgb and alpha accumulated front to back
    vec4 segment;  // x = start t of the current piece (world), y = exit t of the span, z = t of
                   // the piece's end, w = its length r (units)
    vec4 ends;     // x, y = scalar and derivative (per unit) at the current sub-interval's
                   // start, z, w = the same at the piece's end
    vec4 shade;    // xy = shading factors (k_d, k_s) at the start, zw = at the piece's end
    uvec4 info;    // x = VMLS_RAY_* state, y = unused, z = MLS evaluations, w = fallbacks
    uvec4 steps;   // x = index of the next sub-interval end, y = sub-intervals of the piece, z =
                   // table level of the piece (low 16 bits) and of its sub-intervals (high 16),
                   // w = VMLS_PHASE_*
    uvec4 span;    // x = index of the current span (phase SPAN: of the span to enter next), y, z
                   // = as RayState.span, w = bits of the float t where the last leap ended
};
VMLS_ASSERT_SIZE(PredictedRayState, 112);

/// The spans of one ray inside the domain, ascending and disjoint (t from the eye, world).
struct RaySpans {
    uvec4 info;                          // x = number of spans, y = 1 if more were found
    vec4 spans[VMLS_MAX_SPANS / 2];      // two spans each: raySpanPair, raySpanInPair
};
VMLS_ASSERT_SIZE(RaySpans, 16 + 16 * (VMLS_MAX_SPANS / 2));

/// The element of RaySpans.spans that holds span k.
VMLS_INLINE uint raySpanPair(uint k) { return k >> 1u; }
/// Span k (t_in, t_out) of its pair: .xy for even k, .zw for odd k.
VMLS_INLINE vec2 raySpanInPair(vec4 pair, uint k) {
    return (k & 1u) == 0u ? vec2(pair.x, pair.y) : vec2(pair.z, pair.w);
}
/// The pair with span k set to `span`.
VMLS_INLINE vec4 raySpanIntoPair(vec4 pair, uint k, vec2 span) {
    return (k & 1u) == 0u ? vec4(span.x, span.y, pair.z, pair.w)
                          : vec4(pair.x, pair.y, span.x, span.y);
}

/// Counters written by a pass, storage buffer at VMLS_BINDING_COUNTERS.
struct PassCounters {
    uvec4 rays;    // x = rays still live after this pass, yzw unused
    uvec4 visits;  // the pass's MLS walks: xy = samples tested (low, high word), zw = used
};
VMLS_ASSERT_SIZE(PassCounters, 32);

/// Push constants of one ray-casting dispatch: the image is rendered in tiles (bands of rows),
/// each with its own ray states, so memory is bounded and long renders report progress.
struct BandPush {
    uvec4 rows;  // x = first image row of the tile, y = number of rows, z, w = the column and the
                 // row within the tile where the pass's dispatch starts (lib/band.glsl)
};
VMLS_ASSERT_SIZE(BandPush, 16);

/// One MLS evaluation of the probe kernel.
struct ProbeResult {
    vec4 valueGradient;  // x = f, yzw = gradient (world units)
    uvec4 flags;         // x = 1 if the evaluation fell back to a smaller basis
};
VMLS_ASSERT_SIZE(ProbeResult, 32);

VMLS_SHARED_END

#endif
