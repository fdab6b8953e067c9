#version 460
// Every interval of a ray inside the hull (Sec. 5), one invocation per ray: pinhole camera rays
// of RenderParams (as the ray casters make them), each testing its screen tile's triangles or
// walking the BVH (lib/hull.glsl), or rays from a buffer.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require

#include "lib/bindings.glsl"
#include "lib/camera.glsl"
#include "lib/hull.glsl"

layout(std430, set = 0, binding = VMLS_BINDING_HULL_RAYS) buffer HullRays { HullRay hullRays[]; };
layout(std430, set = 0, binding = VMLS_BINDING_HULL_OUT) writeonly buffer HullOut {
    HullRayIntervals hullOut[];
};
layout(push_constant) uniform Push { HullPush push; };

uint gIndex;  // this invocation's ray

void hullEmitInterval(uint k, vec2 interval) { hullOut[gIndex].intervals[k] = interval; }

void main() {
    uint index;
    vec3 origin, dir;
    uvec2 pixel = uvec2(0u);
    bool camera = push.mode.x == VMLS_HULL_MODE_CAMERA;
    if (camera) {
        uvec2 local = gl_GlobalInvocationID.xy;
        if (local.x >= push.rect.y || local.y >= push.rays.y) return;
        pixel = uvec2(push.rect.x, push.rays.x) + local;
        index = (pixel.y - push.rect.w) * push.rays.z + pixel.x;
        origin = viewParams.eye.xyz;
        dir = cameraRayDirection(pixel);
        if (push.rays.w != 0u) {
            hullRays[index].origin = vec4(origin, 0.0);
            hullRays[index].dir = vec4(dir, 0.0);
        }
    } else {
        index = gl_GlobalInvocationID.x;
        if (index >= push.rays.y) return;
        origin = hullRays[index].origin.xyz;
        dir = hullRays[index].dir.xyz;
    }
    bool binned = camera && push.rect.z != 0u;
    hullTRange = vec2(0.0, 3.0e38);
    if (push.mode.z == VMLS_HULL_OUTPUT_HITS) {
        // The crossings inside the clip box only, and unpaired.
        vec3 inv = 1.0 / dir;
        vec3 t0 = (push.clipLo.xyz - origin) * inv, t1 = (push.clipHi.xyz - origin) * inv;
        vec3 lo = min(t0, t1), hi = max(t0, t1);
        hullTRange = vec2(max(max(lo.x, lo.y), max(lo.z, 0.0)), min(min(hi.x, hi.y), hi.z));
        uint count = 0u;
        if (hullTRange.x <= hullTRange.y)
            hullCollectPixel(pixel, push.rays.z, binned, origin, dir, push.mode.y);
        else hullHitCount = hullFlags = hullTrips = hullHitsTotal = 0u;
        count = min(hullHitCount, uint(VMLS_HULL_MAX_INTERVALS));
        if (hullHitCount > count) hullFlags |= VMLS_HULL_FLAG_INTERVAL_OVERFLOW;
        hullOut[index].info = uvec4(count, hullFlags, hullTrips, hullHitsTotal);
        [[unroll]] for (int k = 0; k < kHullNear; ++k)
            if (uint(k) < count) hullOut[index].intervals[k] = hullNear[k];
        for (uint i = uint(kHullNear); i < count; ++i)
            hullOut[index].intervals[i] = hullFar[i - uint(kHullNear)];
        return;
    }
    hullCollectPixel(pixel, push.rays.z, binned, origin, dir, push.mode.y);
    gIndex = index;
    uint count = hullPair();
    hullOut[index].info = uvec4(count, hullFlags, hullTrips, hullHitsTotal);
}
