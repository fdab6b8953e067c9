// Empty-space skipping (src/skip/value_ranges.h): the transparent macrocells of the transfer
// function, and the end of the transparent stretch a ray is in. Mirrors transparentRunEnd.
#ifndef VMLS_SKIP_GLSL
#define VMLS_SKIP_GLSL

layout(set = 0, binding = VMLS_BINDING_SKIP) uniform usamplerBuffer skipCells;

bool skipTransparent(ivec3 c) {
    uvec3 d = params.skipDims.xyz;
    return texelFetch(skipCells, int(uint(c.x) + d.x * (uint(c.y) + d.y * uint(c.z)))).r != 0u;
}

// The macrocell holding x (render frame), clamped to the grid.
ivec3 skipCell(vec3 x) {
    return clamp(ivec3(floor((x - params.skipLo.xyz) * params.skipInvCell.xyz)), ivec3(0),
                 ivec3(params.skipDims.xyz) - 1);
}

// Where the stretch of transparent macrocells holding eye + t dir ends: t when that macrocell is
// not transparent, tLimit when the stretch reaches it, else the exit of the last transparent
// macrocell, after at most VMLS_SKIP_MAX_CELLS of them.
float transparentRunEnd(vec3 eye, vec3 dir, float t, float tLimit) {
    if (kSkip == 0) return t;
    vec3 lo = params.skipLo.xyz;
    vec3 inv = params.skipInvCell.xyz;
    ivec3 dims = ivec3(params.skipDims.xyz);
    ivec3 c = skipCell(eye + t * dir);
    if (!skipTransparent(c)) return t;
    ivec3 stepDir = ivec3(sign(dir));
    vec3 cell = 1.0 / inv;
    vec3 tMax, tDelta;
    for (int a = 0; a < 3; ++a) {
        if (stepDir[a] == 0) {
            tMax[a] = 3.0e38;
            tDelta[a] = 0.0;
        } else {
            float boundary = lo[a] + float(c[a] + (stepDir[a] > 0 ? 1 : 0)) * cell[a];
            tMax[a] = (boundary - eye[a]) / dir[a];
            tDelta[a] = cell[a] / abs(dir[a]);
        }
    }
    float tEnd = t;
    for (uint i = 0u; i < VMLS_SKIP_MAX_CELLS; ++i) {
        int a = tMax.x <= tMax.y && tMax.x <= tMax.z ? 0 : tMax.y <= tMax.z ? 1 : 2;
        tEnd = max(tMax[a], t);
        if (tEnd >= tLimit) return tLimit;
        c[a] += stepDir[a];
        if (c[a] < 0 || c[a] >= dims[a]) return tEnd;
        tMax[a] += tDelta[a];
        if (!skipTransparent(c)) return tEnd;
    }
    return tEnd;
}

// The adaptive schemes' leap: the start of the first l_max interval from t0 (intervals at
// t0 + q period) that does not lie wholly inside the transparent stretch at t0; tEnd when the
// stretch reaches tEnd.
float skipWholeIntervals(vec3 eye, vec3 dir, float t0, float tEnd, float period) {
    float tb = transparentRunEnd(eye, dir, t0, tEnd);
    if (tb >= tEnd) return tEnd;
    return t0 + floor((tb - t0) / period) * period;
}

#endif
