// Pinhole camera rays exactly as scenes/README.md defines them.
#ifndef VMLS_CAMERA_GLSL
#define VMLS_CAMERA_GLSL

vec3 cameraRayDirection(uvec2 pixel) {
    float w = float(params.image.x), h = float(params.image.y);
    float tanHalf = viewParams.forward.w;
    float sx = (2.0 * (float(pixel.x) + 0.5) / w - 1.0) * tanHalf * viewParams.right.w;
    float sy = (1.0 - 2.0 * (float(pixel.y) + 0.5) / h) * tanHalf;
    return normalize(viewParams.forward.xyz + sx * viewParams.right.xyz + sy * viewParams.up.xyz);
}

// Slab test against the domain box; returns (tNear, tFar) with tNear >= 0, or tNear >= tFar on a miss.
vec2 intersectDomain(vec3 origin, vec3 dir) {
    vec3 inv = 1.0 / dir;  // +-inf for axis-parallel rays is handled by min/max
    vec3 t0 = (params.boxLo.xyz - origin) * inv;
    vec3 t1 = (params.boxHi.xyz - origin) * inv;
    vec3 tMin = min(t0, t1), tMax = max(t0, t1);
    float tNear = max(max(max(tMin.x, tMin.y), tMin.z), 0.0);
    float tFar = min(min(tMax.x, tMax.y), tMax.z);
    return vec2(tNear, tFar);
}

// The spans of a ray inside the domain (VMLS_DOMAIN_SPANS), written by the hull pass or the host.
layout(std430, set = 0, binding = VMLS_BINDING_SPANS) readonly buffer Spans { RaySpans raySpans[]; };

// The k-th span of the ray of `pixel` inside the domain: the box (one span) or the ray's spans;
// false when there is no such span.
bool raySpan(uvec2 pixel, uint k, vec3 eye, vec3 dir, out vec2 span) {
    if (kDomain == VMLS_DOMAIN_BOX) {
        span = intersectDomain(eye, dir);
        return k == 0u && span.x < span.y;
    }
    uint i = pixel.y * params.image.x + pixel.x;
    span = vec2(0.0);
    if (k >= min(raySpans[i].info.x, uint(VMLS_MAX_SPANS))) return false;
    span = raySpanInPair(raySpans[i].spans[raySpanPair(k)], k);
    return span.x < span.y;
}

#endif
