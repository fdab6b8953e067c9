#version 460
// Every interval of a ray inside the hull (Sec. 5), one invocation per ray: pinhole camera rays
// of RenderParams (as the ray casters make them) or rays from a buffer.
#extension GL_GOOGLE_include_directive : require

#include "lib/bindings.glsl"
#include "lib/camera.glsl"
#include "lib/hull.glsl"

layout(std430, set = 0, binding = VMLS_BINDING_HULL_RAYS) buffer HullRays { HullRay hullRays[]; };
layout(std430, set = 0, binding = VMLS_BINDING_HULL_OUT) writeonly buffer HullOut {
    HullRayIntervals hullOut[];
};
layout(push_constant) uniform Push { HullPush push; };

void main() {
    uint index;
    vec3 origin, dir;
    if (push.mode.x == VMLS_HULL_MODE_CAMERA) {
        uvec2 local = gl_GlobalInvocationID.xy;
        if (local.x >= push.rays.z || local.y >= push.rays.y) return;
        index = local.y * push.rays.z + local.x;
        origin = params.eye.xyz;
        dir = cameraRayDirection(uvec2(local.x, push.rays.x + local.y));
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
    hullCollect(origin, dir, push.mode.y);
    hullPair();
    hullOut[index].info = uvec4(hullIntervalCount, hullFlags, hullTrips, hullHitsTotal);
    for (uint i = 0u; i < hullIntervalCount; ++i) hullOut[index].intervals[i] = hullIntervalList[i];
}
