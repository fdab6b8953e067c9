// The field of a regular grid at a world position, by the method of the specialization constant
// kMethod: MLS (Sec. 3) or a reference method. The other methods fold away at specialization.
#ifndef VMLS_RECONSTRUCT_GLSL
#define VMLS_RECONSTRUCT_GLSL

#include "lib/mls_grid.glsl"
#include "lib/kernel_grid.glsl"

// The Marschner-Lobb test function (f_M = 6, alpha = 0.25) and its gradient: the ground truth
// of that volume, integrated by the same schemes. Mirrors src/volume/regular_grid.cpp.
MlsResult marschnerLobb(vec3 p) {
    const float pi = 3.14159265358979;
    const float fM = 6.0, alpha = 0.25;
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

MlsResult reconstruct(vec3 xWorld) {
    if (kMethod == 0) return mlsGrid(xWorld);
    if (kMethod == 3) return marschnerLobb(xWorld);
    return kernelGrid(xWorld);
}

#endif
