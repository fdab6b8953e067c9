#version 460
// One pass of the standard (constant-step) preintegrated ray caster (Sec. 4.1, 5): each invocation
// advances one ray by at most tableInfo.z MLS evaluations, so that no invocation exceeds lavapipe's
// loop-trip cap; the host dispatches passes until no ray is live. With empty-space skipping, a ray
// standing in a transparent stretch of macrocells moves to the last sample k*step inside it: every
// interval in between composes to nothing, so the image is the same.
#extension GL_GOOGLE_include_directive : require

#include "lib/bindings.glsl"
#include "lib/camera.glsl"
#include "lib/reconstruct.glsl"
#include "lib/preint.glsl"
#include "lib/shading.glsl"
#include "lib/skip.glsl"
#include "lib/counters.glsl"
#include "lib/band.glsl"

layout(std430, set = 0, binding = VMLS_BINDING_RAYS) buffer Rays { RayState rays[]; };

void main() {
    uvec2 pixel;
    uint index;  // within the tile
    if (!bandRay(pixel, index)) return;
    // A finished ray (or one the host found no span for) reads one word, not its state.
    if (rays[index].info.x == VMLS_RAY_DONE) return;
    RayState ray = rays[index];

    vec3 eye = viewParams.eye.xyz;
    vec3 dir = cameraRayDirection(pixel);
    float unit = params.eye.w;
    float stepWorld = params.tableRange.z * unit;
    float cutoff = params.tableRange.w;
    uint budget = params.tableInfo.z;  // MLS evaluations this pass

    float t = ray.position.x;
    float sPrev = ray.position.y;
    float tExit = ray.position.z;
    vec4 acc = ray.color;
    uint k = ray.info.y;
    uint evaluations = ray.info.z;
    uint fallbacks = ray.info.w;
    vec2 kPrev = ray.shade.xy;  // shading factors at t
    bool done = false;
    uint spanIndex = ray.span.x;
    float skipped = uintBitsToFloat(ray.span.y);  // world lengths leapt over and entered
    float entered = uintBitsToFloat(ray.span.z);
    if (ray.info.x == VMLS_RAY_START) {
        // Entering span spanIndex: evaluate its entry point and finish its first interval, which
        // is clipped by the entry (samples sit at k*step from the eye). Skipping: spans that are
        // transparent throughout are passed, and the entry moves to the last sample inside the
        // transparent stretch it is in.
        vec2 span;
        bool have = raySpan(pixel, spanIndex, eye, dir, span);
        float tStart = span.x;
        for (uint s = 0u; kSkip != 0 && have && s < uint(VMLS_MAX_SPANS); ++s) {
            float tb = transparentRunEnd(eye, dir, span.x, span.y);
            if (tb < span.y) {
                float kb = floor(tb / stepWorld);
                if (kb * stepWorld > tb) kb -= 1.0;
                if (kb * stepWorld > span.x) tStart = kb * stepWorld;
                break;
            }
            skipped += span.y - span.x;
            entered += span.y - span.x;
            spanIndex += 1u;
            have = raySpan(pixel, spanIndex, eye, dir, span);
            tStart = span.x;
        }
        if (!have) {
            ray.info.x = VMLS_RAY_DONE;
            ray.span = uvec4(spanIndex, floatBitsToUint(skipped), floatBitsToUint(entered), 0u);
            rays[index] = ray;
            return;
        }
        skipped += tStart - span.x;
        entered += span.y - span.x;
        MlsResult m = reconstruct(eye + tStart * dir);
        k = uint(floor(tStart / stepWorld)) + 1u;
        if (float(k) * stepWorld <= tStart) k += 1u;
        float tFirst = min(float(k) * stepWorld, span.y);
        MlsResult m1 = reconstruct(eye + tFirst * dir);
        kPrev = shadeFactors(m1.gradient, dir);
        acc = composeFrontToBack(acc, segmentLookup(m.value, m1.value, (tFirst - tStart) / unit,
                                                    shadeFactors(m.gradient, dir), kPrev));
        t = tFirst;
        tExit = span.y;
        sPrev = m1.value;
        k += 1u;
        evaluations += 2u;
        fallbacks += (m.fallback ? 1u : 0u) + (m1.fallback ? 1u : 0u);
        done = acc.a >= cutoff || t >= tExit;
        budget -= 2u;
    }

    // Whole-step intervals only: the clipped ones (the first, above, and the last, below) use
    // the composed-length lookup, whose loop would cost every iteration on lavapipe if it sat in
    // this one (lanes run both sides of a branch).
    bool last = false;
    for (uint e = 0u; e < budget && !done; ++e) {
        float tNext = float(k) * stepWorld;
        // In a transparent stretch: its last sample is the next one (its intervals compose to
        // nothing); one reaching the exit ends the span.
        bool leap = false;
        if (kSkip != 0) {
            float tb = transparentRunEnd(eye, dir, t, tExit);
            if (tb >= tExit) {
                skipped += tExit - t;
                t = tExit;
                done = true;
                break;
            }
            float kb = floor(tb / stepWorld);
            if (kb * stepWorld > tb) kb -= 1.0;
            if (kb >= float(k)) {
                k = uint(kb);
                tNext = kb * stepWorld;
                skipped += tNext - t;
                leap = true;
            }
        }
        if (tNext >= tExit) {
            last = true;
            break;
        }
        MlsResult m = reconstruct(eye + tNext * dir);
        evaluations += 1u;
        fallbacks += m.fallback ? 1u : 0u;
        vec2 k1 = shadeFactors(m.gradient, dir);
        if (!leap) acc = composeFrontToBack(acc, intervalLookup(0, sPrev, m.value, kPrev, k1));
        t = tNext;
        sPrev = m.value;
        kPrev = k1;
        k += 1u;
        done = acc.a >= cutoff;
    }
    if (last) {
        // The last interval, clipped by the exit (the budget keeps one evaluation for it).
        MlsResult m = reconstruct(eye + tExit * dir);
        evaluations += 1u;
        fallbacks += m.fallback ? 1u : 0u;
        vec2 k1 = shadeFactors(m.gradient, dir);
        acc = composeFrontToBack(acc, segmentLookup(sPrev, m.value, (tExit - t) / unit, kPrev, k1));
        kPrev = k1;
        t = tExit;
        sPrev = m.value;
        done = true;
    }
    // A finished span: the next one, if any, is entered at the start of the next pass.
    bool entering = false;
    if (done && acc.a < cutoff && t >= tExit) {
        vec2 next;
        entering = raySpan(pixel, spanIndex + 1u, eye, dir, next);
        if (entering) {
            spanIndex += 1u;
            done = false;
        }
    }
    ray.color = acc;
    ray.position = vec4(t, sPrev, tExit, 0.0);
    ray.shade = vec4(kPrev, 0.0, 0.0);
    ray.info = uvec4(done ? VMLS_RAY_DONE : entering ? VMLS_RAY_START : VMLS_RAY_LIVE, k, evaluations, fallbacks);
    ray.span = uvec4(spanIndex, floatBitsToUint(skipped), floatBitsToUint(entered), 0u);
    rays[index] = ray;
    countPass(done);
}
