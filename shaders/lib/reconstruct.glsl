// The field of a regular grid at a world position, by the method of the specialization constant
// kMethod: MLS (Sec. 3) or a reference method. The other methods fold away at specialization.
#ifndef VMLS_RECONSTRUCT_GLSL
#define VMLS_RECONSTRUCT_GLSL

#include "lib/mls_grid.glsl"
#include "lib/kernel_grid.glsl"

MlsResult reconstruct(vec3 xWorld) {
    if (kMethod == 0) return mlsGrid(xWorld);
    return kernelGrid(xWorld);
}

#endif
