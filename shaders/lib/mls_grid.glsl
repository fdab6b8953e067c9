// MLS evaluation on a regular grid (Sec. 3, 5.1): neighbours by index window, weight (1-x^2)^4
// (Eq. 6), basis shifted to the evaluation point, LDL^T without square roots (Eq. 20, 21) and the
// approximate gradient of the local fit (Eq. 10). Mirrors src/reference/mls_reference.cpp.
#ifndef VMLS_MLS_GRID_GLSL
#define VMLS_MLS_GRID_GLSL

struct MlsResult {
    float value;
    vec3 gradient;  // world units
    bool fallback;  // the neighbourhood did not determine the linear basis
};

// Sums of one MLS evaluation's normal equations over the neighbourhood.
struct MlsSums {
    float sw, swf;                   // sum w, sum w f
    vec3 swd, swfd, swdDiag, swdOff; // sum w d, sum w f d, sum w d*d, sum w (d.x d.y, d.y d.z, d.z d.x)
    vec3 sw3d, sw3fd;                // constant basis' analytic gradient: sum w3 d, sum w3 f d
};

// One walk over the samples with a positive weight, the rows of the support ball in grid
// coordinates (d = x_i - x in spacings, so the support is per axis): pass 0 accumulates the
// normal equations, pass 1 the Eq. 9 correction sum_i (1-q)^3 r_i (z . p_i) d_i from the fit c and
// z = A^-1 e0. Each call passes a literal, so inlining folds the other pass away.
void mlsWindow(const int pass, vec3 g, inout MlsSums s, vec4 c, vec4 z, inout vec3 correction) {
    float h = params.gridOrigin.w;
    float h2 = h * h;
    float invH2 = 1.0 / h2;
    ivec3 dims = ivec3(params.gridDims.xyz);
    int k0 = max(int(ceil(g.z - h)), 0);
    int k1 = min(int(floor(g.z + h)), dims.z - 1);
    for (int k = k0; k <= k1; ++k) {
        float dz = float(k) - g.z;
        float rz2 = h2 - dz * dz;
        if (rz2 <= 0.0) continue;
        float ry = sqrt(rz2);
        int j0 = max(int(ceil(g.y - ry)), 0);
        int j1 = min(int(floor(g.y + ry)), dims.y - 1);
        for (int j = j0; j <= j1; ++j) {
            float dy = float(j) - g.y;
            float ry2 = rz2 - dy * dy;
            if (ry2 <= 0.0) continue;
            float rx = sqrt(ry2);
            int i0 = max(int(ceil(g.x - rx)), 0);
            int i1 = min(int(floor(g.x + rx)), dims.x - 1);
            int row = (k * dims.y + j) * dims.x;
            for (int i = i0; i <= i1; ++i) {
                vec3 d = vec3(float(i) - g.x, dy, dz);
                float q = dot(d, d) * invH2;
                if (q >= 1.0) continue;
                float om = 1.0 - q;
                float om2 = om * om;
                float f = texelFetch(volumeSamples, row + i).r;
                if (pass == 1) {
                    float residual = f - (c.x + dot(c.yzw, d));
                    correction += (om2 * om * residual * (z.x + dot(z.yzw, d))) * d;
                    continue;
                }
                float w = om2 * om2;
                s.sw += w;
                s.swf += w * f;
                if (kBasis == 0) {
                    float w3 = om2 * om;
                    s.sw3d += w3 * d;
                    s.sw3fd += (w3 * f) * d;
                } else {
                    vec3 wd = w * d;
                    s.swd += wd;
                    s.swfd += wd * f;
                    s.swdDiag += wd * d;
                    s.swdOff += wd * d.yzx;  // (xy, yz, zx)
                }
            }
        }
    }
}

MlsResult mlsGrid(vec3 xWorld) {
    vec3 g = (xWorld - params.gridOrigin.xyz) * params.gridInvSpacing.xyz;
    float h = params.gridOrigin.w;
    float invH2 = 1.0 / (h * h);
    MlsSums sums = MlsSums(0.0, 0.0, vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0));
    vec3 unused = vec3(0.0);
    mlsWindow(0, g, sums, vec4(0.0), vec4(0.0), unused);
    float sw = sums.sw, swf = sums.swf;
    vec3 swd = sums.swd, swfd = sums.swfd, swdDiag = sums.swdDiag, swdOff = sums.swdOff;
    vec3 sw3d = sums.sw3d, sw3fd = sums.sw3fd;

    MlsResult r;
    r.fallback = false;
    r.gradient = vec3(0.0);
    if (sw <= 0.0) {
        r.value = 0.0;
        r.fallback = true;
        return r;
    }
    float mean = swf / sw;
    r.value = mean;
    if (kBasis == 0) {
        // Shepard: grad f = sum grad(w_i) (f_i - f) / sum w_i, grad w_i = 8 (1-q)^3 d / h^2.
        r.gradient = (8.0 * invH2) * (sw3fd - mean * sw3d) / sw * params.gridInvSpacing.xyz;
        return r;
    }

    // A = [sw swd^T; swd S], S symmetric with diagonal swdDiag and off-diagonals swdOff.
    float a00 = sw, a10 = swd.x, a20 = swd.y, a30 = swd.z;
    float a11 = swdDiag.x, a22 = swdDiag.y, a33 = swdDiag.z;
    float a21 = swdOff.x, a32 = swdOff.y, a31 = swdOff.z;
    float tol = float(VMLS_PIVOT_RELATIVE);

    float d0 = a00;
    float l10 = a10 / d0, l20 = a20 / d0, l30 = a30 / d0;
    float d1 = a11 - l10 * l10 * d0;
    float l21 = 0.0, l31 = 0.0, l32 = 0.0, d2 = 1.0, d3 = 1.0;
    bool determined = d1 > tol * a11;
    if (determined) {
        l21 = (a21 - l20 * l10 * d0) / d1;
        l31 = (a31 - l30 * l10 * d0) / d1;
        d2 = a22 - l20 * l20 * d0 - l21 * l21 * d1;
        determined = d2 > tol * a22;
    }
    if (determined) {
        l32 = (a32 - l30 * l20 * d0 - l31 * l21 * d1) / d2;
        d3 = a33 - l30 * l30 * d0 - l31 * l31 * d1 - l32 * l32 * d2;
        determined = d3 > tol * a33;
    }
    // The fit c and, for Eq. 9, z = A^-1 e0; the constant basis where the linear one is undetermined.
    vec4 c = vec4(mean, 0.0, 0.0, 0.0);
    vec4 z = vec4(1.0 / sw, 0.0, 0.0, 0.0);
    if (determined) {
        // L y = b, z = D^-1 y, L^T c = z.
        float y0 = swf;
        float y1 = swfd.x - l10 * y0;
        float y2 = swfd.y - l20 * y0 - l21 * y1;
        float y3 = swfd.z - l30 * y0 - l31 * y1 - l32 * y2;
        c.w = y3 / d3;
        c.z = y2 / d2 - l32 * c.w;
        c.y = y1 / d1 - l21 * c.z - l31 * c.w;
        c.x = y0 / d0 - l10 * c.y - l20 * c.z - l30 * c.w;
        r.value = c.x;
        r.gradient = c.yzw;  // Eq. 10, grid units
        if (kGradient == 1) {
            float e1 = -l10;
            float e2 = -l20 - l21 * e1;
            float e3 = -l30 - l31 * e1 - l32 * e2;
            z.w = e3 / d3;
            z.z = e2 / d2 - l32 * z.w;
            z.y = e1 / d1 - l21 * z.z - l31 * z.w;
            z.x = 1.0 / d0 - l10 * z.y - l20 * z.z - l30 * z.w;
        }
    } else {
        r.fallback = true;
    }
    if (kGradient == 1) {
        // Eq. 9 in the basis frozen at x: grad f = grad of the fit + z . sum_i grad w_i r_i p_i,
        // residuals r_i = f_i - p_i^T c, grad w_i = 8 (1 - q)^3 d_i / h^2: a second walk.
        vec3 correction = vec3(0.0);
        mlsWindow(1, g, sums, c, z, correction);
        r.gradient += (8.0 * invH2) * correction;
    }
    r.gradient *= params.gridInvSpacing.xyz;  // to world units
    return r;
}

#endif
