#version 460
// One pass of the adaptive preintegration scheme (Sec. 4.2, 4.3): l_max intervals from the entry
// point, split while Eq. 17 or Eq. 18 asks, left half first, down to l_min. The stack of pending
// interval ends lives in the ray's state buffer, so a pass can stop between any two steps and the
// next pass resumes there. Every loop iteration ends with at most one MLS evaluation, so the lanes
// of a subgroup meet at the expensive part whatever their subdivision. Mirrors
// src/reference/adaptive_integrator.cpp decision for decision (see the comment there).
#extension GL_GOOGLE_include_directive : require

#include "lib/bindings.glsl"
#include "lib/camera.glsl"
#include "lib/mls_grid.glsl"
#include "lib/preint.glsl"

layout(std430, set = 0, binding = VMLS_BINDING_RAYS) buffer Rays { AdaptiveRayState rays[]; };
layout(std430, set = 0, binding = VMLS_BINDING_COUNTERS) buffer Counters { PassCounters counters; };
layout(push_constant) uniform Band { BandPush band; };

vec4 intervalLookup(bool full, int level, float sFront, float sBack, float len) {
    return full ? tableLookup(level, sFront, sBack) : segmentLookup(sFront, sBack, len);
}

void main() {
    uvec2 pixel = gl_GlobalInvocationID.xy + uvec2(0u, band.rows.x);
    if (pixel.x >= params.image.x || gl_GlobalInvocationID.y >= band.rows.y) return;
    uint index = gl_GlobalInvocationID.y * params.image.x + pixel.x;
    uint state = rays[index].info.x;
    if (state == VMLS_RAY_DONE) return;

    vec3 eye = params.eye.xyz;
    vec3 dir = cameraRayDirection(pixel);
    float unit = params.eye.w;
    float lMax = params.tableRange.z;
    float cutoff = params.tableRange.w;
    int finest = int(params.tableInfo.y) - 1;
    float lMin = params.adaptive.x;
    float epsilon = params.adaptive.y;
    bool extrema = params.adaptive.z != 0.0;

    vec4 acc;
    float tTop, tExit, r0, sA, dA;
    bool full;
    uint offset, evaluations, fallbacks, n;
    if (state == 0u) {
        vec2 span = intersectDomain(eye, dir);
        if (!(span.x < span.y)) {
            rays[index].info = uvec4(VMLS_RAY_DONE, 0u, 0u, 0u);
            rays[index].color = vec4(0.0);
            return;
        }
        MlsResult m = mlsGrid(eye + span.x * dir);
        acc = vec4(0.0);
        tTop = span.x;
        tExit = span.y;
        r0 = lMax;
        full = true;
        sA = m.value;
        dA = dot(m.gradient, dir) * unit;
        offset = 0u;
        evaluations = 1u;
        fallbacks = m.fallback ? 1u : 0u;
        n = 0u;
    } else {
        acc = rays[index].color;
        tTop = rays[index].segment.x;
        tExit = rays[index].segment.y;
        r0 = rays[index].segment.z;
        full = rays[index].segment.w != 0.0;
        sA = rays[index].start.x;
        dA = rays[index].start.y;
        offset = rays[index].info.y;
        evaluations = rays[index].info.z;
        fallbacks = rays[index].info.w;
        n = rays[index].depth.x;
    }

    bool done = false;
    for (uint it = 0u; it < params.tableInfo.z; ++it) {
        if (n == 0u) {
            // A new l_max interval, the last one clipped to the exit.
            float remaining = (tExit - tTop) / unit;
            if (remaining <= 1e-5 || acc.a >= cutoff) {
                done = true;
                break;
            }
            full = remaining >= lMax * (1.0 - 1e-4);
            r0 = full ? lMax : remaining;
            offset = 0u;
            MlsResult m = mlsGrid(eye + (full ? tTop + lMax * unit : tExit) * dir);
            evaluations += 1u;
            fallbacks += m.fallback ? 1u : 0u;
            rays[index].stack[0] = vec4(m.value, dot(m.gradient, dir) * unit, 0.0, 0.0);
            n = 1u;
            continue;
        }
        vec4 top = rays[index].stack[n - 1u];
        int j = int(top.z);
        float len = ldexp(r0, -j);
        vec4 c = intervalLookup(full, j, sA, top.x, len);
        bool canSplit = j < finest && (full || 0.5 * len >= lMin);
        if (canSplit) {
            float sMid = 0.5 * (sA + top.x) + 0.125 * (dA - top.y) * len;
            vec4 c2 = composeFrontToBack(intervalLookup(full, j + 1, sA, sMid, 0.5 * len),
                                         intervalLookup(full, j + 1, sMid, top.x, 0.5 * len));
            float diff = length(c.rgb - c2.rgb);
            float norm = length(c.rgb);
            bool split = diff > 0.0 && (1.0 - acc.a) * diff >= epsilon * norm;
            split = split || (extrema && dA * top.y < 0.0);
            if (split) {
                uint halfSpan = 1u << uint(finest - j - 1);
                float tMid = tTop + float(offset + halfSpan) * ldexp(r0, -finest) * unit;
                MlsResult m = mlsGrid(eye + tMid * dir);
                evaluations += 1u;
                fallbacks += m.fallback ? 1u : 0u;
                rays[index].stack[n - 1u].z = float(j + 1);
                rays[index].stack[n] = vec4(m.value, dot(m.gradient, dir) * unit, float(j + 1), 0.0);
                n += 1u;
                continue;
            }
            c = c2;
        }
        acc = composeFrontToBack(acc, c);
        offset += 1u << uint(finest - j);
        sA = top.x;
        dA = top.y;
        n -= 1u;
        if (n == 0u) tTop = full ? tTop + lMax * unit : tExit;
        if (acc.a >= cutoff) {
            done = true;
            break;
        }
    }
    rays[index].color = acc;
    rays[index].segment = vec4(tTop, tExit, r0, full ? 1.0 : 0.0);
    rays[index].start = vec4(sA, dA, 0.0, 0.0);
    rays[index].info = uvec4(done ? VMLS_RAY_DONE : VMLS_RAY_LIVE, offset, evaluations, fallbacks);
    rays[index].depth = uvec4(n, 0u, 0u, 0u);
    if (!done) atomicAdd(counters.rays.x, 1u);
}
