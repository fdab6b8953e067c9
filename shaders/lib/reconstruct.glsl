// The field of a regular grid at a world position, by the method of the specialization constant
// kMethod: MLS (Sec. 3) or a reference method. The other methods fold away at specialization.
#ifndef VMLS_RECONSTRUCT_GLSL
#define VMLS_RECONSTRUCT_GLSL

#include "lib/mls_grid.glsl"
#include "lib/kernel_grid.glsl"
#include "shared/marschner_lobb.h"

// The Marschner-Lobb test function (shared/marschner_lobb.h) and its gradient: the ground truth
// of that volume, integrated by the same schemes. Mirrors src/volume/regular_grid.cpp.
MlsResult marschnerLobb(vec3 p) {
    const float pi = 3.14159265358979;
    const float fM = float(VMLS_MARSCHNER_LOBB_FM), alpha = float(VMLS_MARSCHNER_LOBB_ALPHA);
    float scale = 1.0 / (2.0 * (1.0 + alpha));
    float r = length(p.xy);
    float inner = 2.0 * pi * fM * cos(0.5 * pi * r);
    float sinOverR = r < 1e-6 ? 0.5 * pi : sin(0.5 * pi * r) / r;
    float radial = sin(inner) * pi * pi * fM * sinOverR;
    MlsResult m;
    m.value = (1.0 - sin(0.5 * pi * p.z) + alpha * (1.0 + cos(inner))) * scale;
    m.gradient = scale * vec3(alpha * radial * p.xy, -0.5 * pi * cos(0.5 * pi * p.z));
    m.fallback = false;
    return m;
}

// Piecewise-linear interpolation in the tet that holds x (the octree's leaf lists tets here), and
// the barycentric blend of the vertex gradients. Mirrors src/mesh/tet_linear.cpp: of the leaf's
// tets, the one whose smallest barycentric coordinate is largest.
MlsResult tetLinear(vec3 x) {
    OctreeCursor cursor = octreeCursor(x);
    float best = -3.0e38;
    vec4 bestL = vec4(0.0);
    uvec4 bestT = uvec4(0u);
    uint entry;
    bool found = false;
    while (octreeNext(cursor, entry)) {
        if (entry == kOctreeNone) continue;
        found = true;
        uvec4 t = texelFetch(tetIndices, int(entry));
        vec3 a = texelFetch(pointSamples, int(t.x)).xyz;
        vec3 e1 = texelFetch(pointSamples, int(t.y)).xyz - a;
        vec3 e2 = texelFetch(pointSamples, int(t.z)).xyz - a;
        vec3 e3 = texelFetch(pointSamples, int(t.w)).xyz - a;
        vec3 r = x - a;
        float det = dot(e1, cross(e2, e3));
        float l1 = dot(r, cross(e2, e3)) / det;
        float l2 = dot(e1, cross(r, e3)) / det;
        float l3 = dot(e1, cross(e2, r)) / det;
        vec4 l = vec4(1.0 - l1 - l2 - l3, l1, l2, l3);
        float m = min(min(l.x, l.y), min(l.z, l.w));
        if (m > best) {
            best = m;
            bestL = l;
            bestT = t;
        }
    }
    MlsResult res;
    res.value = dot(bestL, vec4(texelFetch(pointSamples, int(bestT.x)).w,
                                texelFetch(pointSamples, int(bestT.y)).w,
                                texelFetch(pointSamples, int(bestT.z)).w,
                                texelFetch(pointSamples, int(bestT.w)).w));
    res.gradient = bestL.x * texelFetch(vertexGradients, int(bestT.x)).xyz +
                   bestL.y * texelFetch(vertexGradients, int(bestT.y)).xyz +
                   bestL.z * texelFetch(vertexGradients, int(bestT.z)).xyz +
                   bestL.w * texelFetch(vertexGradients, int(bestT.w)).xyz;
    res.fallback = !found || best < -1e-4;
    if (!found) {
        res.value = 0.0;
        res.gradient = vec3(0.0);
    }
    return res;
}

MlsResult reconstruct(vec3 xWorld) {
    if (kMethod == VMLS_METHOD_MLS) return mlsEvaluate(xWorld);
    if (kMethod == VMLS_METHOD_ANALYTIC) return marschnerLobb(xWorld);
    if (kMethod == VMLS_METHOD_TET_LINEAR) return tetLinear(xWorld);
    return kernelGrid(xWorld);
}

#endif
