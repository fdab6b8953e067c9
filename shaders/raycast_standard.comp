#version 460
// One pass of the standard (constant-step) preintegrated ray caster (Sec. 4.1, 5): each invocation
// advances one ray by at most tableInfo.z MLS evaluations, so that no invocation exceeds lavapipe's
// loop-trip cap; the host dispatches passes until no ray is live.
#extension GL_GOOGLE_include_directive : require

#include "lib/bindings.glsl"
#include "lib/camera.glsl"
#include "lib/mls_grid.glsl"
#include "lib/preint.glsl"

layout(std430, set = 0, binding = VMLS_BINDING_RAYS) buffer Rays { RayState rays[]; };
layout(std430, set = 0, binding = VMLS_BINDING_COUNTERS) buffer Counters { PassCounters counters; };
layout(push_constant) uniform Band { BandPush band; };

void main() {
    uvec2 pixel = gl_GlobalInvocationID.xy + uvec2(0u, band.rows.x);
    if (pixel.x >= params.image.x || gl_GlobalInvocationID.y >= band.rows.y) return;
    uint index = gl_GlobalInvocationID.y * params.image.x + pixel.x;  // within the tile
    RayState ray = rays[index];
    if (ray.info.x == VMLS_RAY_DONE) return;

    vec3 eye = params.eye.xyz;
    vec3 dir = cameraRayDirection(pixel);
    float unit = params.eye.w;
    float stepWorld = params.tableRange.z * unit;
    float cutoff = params.tableRange.w;
    uint budget = params.tableInfo.z;  // MLS evaluations this pass

    if (ray.info.x == 0u) {
        // First pass: enter the box and evaluate the entry point.
        vec2 span = intersectDomain(eye, dir);
        if (!(span.x < span.y)) {
            ray.info.x = VMLS_RAY_DONE;
            rays[index] = ray;
            return;
        }
        MlsResult m = mlsGrid(eye + span.x * dir);
        ray.color = vec4(0.0);
        ray.position = vec4(span.x, m.value, span.y, 0.0);
        // Samples sit at k*step from the eye; the first one beyond the entry point.
        uint k = uint(floor(span.x / stepWorld)) + 1u;
        if (float(k) * stepWorld <= span.x) k += 1u;
        ray.info = uvec4(VMLS_RAY_LIVE, k, 1u, m.fallback ? 1u : 0u);
        budget -= 1u;
    }

    float t = ray.position.x;
    float sPrev = ray.position.y;
    float tExit = ray.position.z;
    vec4 acc = ray.color;
    uint k = ray.info.y;
    uint evaluations = ray.info.z;
    uint fallbacks = ray.info.w;
    bool done = false;
    for (uint e = 0u; e < budget; ++e) {
        float tNext = min(float(k) * stepWorld, tExit);
        MlsResult m = mlsGrid(eye + tNext * dir);
        evaluations += 1u;
        fallbacks += m.fallback ? 1u : 0u;
        acc = composeFrontToBack(acc, segmentLookup(sPrev, m.value, (tNext - t) / unit));
        t = tNext;
        sPrev = m.value;
        k += 1u;
        if (acc.a >= cutoff || t >= tExit) {
            done = true;
            break;
        }
    }
    ray.color = acc;
    ray.position.xy = vec2(t, sPrev);
    ray.info = uvec4(done ? VMLS_RAY_DONE : VMLS_RAY_LIVE, k, evaluations, fallbacks);
    rays[index] = ray;
    if (!done) atomicAdd(counters.rays.x, 1u);
}
