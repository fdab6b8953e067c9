// The reference reconstructions of a regular grid (VMLS_METHOD_TRILINEAR, VMLS_METHOD_BSPLINE):
// trilinear interpolation of the samples and of their central-difference gradients, and cubic
// B-spline convolution with its exact derivative. Both are separable sums over the 4 x 4 x 4 samples around the cell, with per-axis
// weights v (value) and e (derivative). The grid is extended linearly by one sample beyond each
// face; instead of fetching ghosts, the extension f(-1) = 2 f(0) - f(1) is folded into the
// weights of the samples it is made of. Mirrors src/reference/reconstruction.cpp.
#ifndef VMLS_KERNEL_GRID_GLSL
#define VMLS_KERNEL_GRID_GLSL

#extension GL_EXT_control_flow_attributes : require

// Folds the weights of the ghost samples (position 0 at cell -1 when cell = 0, position 3 at
// cell + 2 when cell = n - 2) into the real ones.
void foldExtension(int cell, int n, inout vec4 w) {
    if (cell == 0) {
        w.y += 2.0 * w.x;
        w.z -= w.x;
        w.x = 0.0;
    }
    if (cell == n - 2) {
        w.z += 2.0 * w.w;
        w.y -= w.w;
        w.w = 0.0;
    }
}

// Value weights v and derivative weights e of the samples at cell - 1 .. cell + 2 along one axis,
// at fraction s within the cell.
void axisWeights(float s, int cell, int n, out vec4 v, out vec4 e) {
    float u = 1.0 - s;
    if (kMethod == VMLS_METHOD_TRILINEAR) {
        v = vec4(0.0, u, s, 0.0);
        e = 0.5 * vec4(-u, -s, u, s);  // central differences at cell and cell + 1, lerped
    } else {
        float s2 = s * s;
        float s3 = s2 * s;
        v = vec4(u * u * u, 3.0 * s3 - 6.0 * s2 + 4.0, -3.0 * s3 + 3.0 * s2 + 3.0 * s + 1.0, s3) *
            (1.0 / 6.0);
        e = 0.5 * vec4(-u * u, 3.0 * s2 - 4.0 * s, -3.0 * s2 + 2.0 * s + 1.0, s2);
    }
    foldExtension(cell, n, v);
    foldExtension(cell, n, e);
}

MlsResult kernelGrid(vec3 xWorld) {
    vec3 g = (xWorld - params.gridOrigin.xyz) * params.gridInvSpacing.xyz;
    ivec3 dims = ivec3(params.gridDims.xyz);
    ivec3 cell = clamp(ivec3(floor(g)), ivec3(0), dims - 2);
    vec3 t = g - vec3(cell);
    vec4 vx, ex, vy, ey, vz, ez;
    axisWeights(t.x, cell.x, dims.x, vx, ex);
    axisWeights(t.y, cell.y, dims.y, vy, ey);
    axisWeights(t.z, cell.z, dims.z, vz, ez);
    // Clamped sample indices (a ghost's weight is zero after folding).
    ivec4 xs = clamp(ivec4(cell.x) + ivec4(-1, 0, 1, 2), ivec4(0), ivec4(dims.x - 1));
    ivec4 ys = clamp(ivec4(cell.y) + ivec4(-1, 0, 1, 2), ivec4(0), ivec4(dims.y - 1));
    ivec4 zs = clamp(ivec4(cell.z) + ivec4(-1, 0, 1, 2), ivec4(0), ivec4(dims.z - 1));
    float value = 0.0;
    vec3 grad = vec3(0.0);
    // Unrolled, so that the vector components are indexed by constants (no local arrays).
    [[unroll]] for (int k = 0; k < 4; ++k) {
        [[unroll]] for (int j = 0; j < 4; ++j) {
            // Trilinear: of the 64, only samples with at most one index outside the cell's
            // 2 x 2 x 2 carry weight (the central differences along one axis).
            bool jOut = j == 0 || j == 3, kOut = k == 0 || k == 3;
            if (kMethod == VMLS_METHOD_TRILINEAR && jOut && kOut) continue;
            int row = (zs[k] * dims.y + ys[j]) * dims.x;
            float vyz = vy[j] * vz[k];
            float eyz = ey[j] * vz[k];
            float vez = vy[j] * ez[k];
            [[unroll]] for (int i = 0; i < 4; ++i) {
                if (kMethod == VMLS_METHOD_TRILINEAR && (i == 0 || i == 3) && (jOut || kOut)) continue;
                float f = volumeSample(row + xs[i]);
                value += vx[i] * vyz * f;
                grad += f * vec3(ex[i] * vyz, vx[i] * eyz, vx[i] * vez);
            }
        }
    }
    MlsResult r;
    r.value = value;
    r.gradient = grad * params.gridInvSpacing.xyz;
    r.fallback = false;
    return r;
}

#endif
