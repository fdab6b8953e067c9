// MLS evaluation (Sec. 3, 5.1) on a regular grid (neighbours by index window) or over scattered
// samples (neighbours by the redundant octree, per-sample supports): weight (1-x^2)^4
// (Eq. 6) or the interpolating weight (Eq. 8), constant, linear or quadratic basis shifted to the
// evaluation point, LDL^T without square roots (Eq. 20, 21) and the approximate gradient of the
// local fit (Eq. 10) or the analytic one (Eq. 9). Mirrors src/reference/mls_reference.cpp.
#ifndef VMLS_MLS_GRID_GLSL
#define VMLS_MLS_GRID_GLSL

#extension GL_EXT_control_flow_attributes : require

#include "lib/octree.glsl"

// r^2 = |d|^2 / h^2 below which the point is taken to be on a sample, where the interpolating
// weight is infinite. Larger than the CPU's 1e-12: the grid coordinates of a point given on a
// sample are off by ~1e-7 |g| in float, r^2 ~ 1e-12 for a few dozen samples per axis.
const float kOnSample = 1e-10;

// This invocation's visits in the walks of pass 0 (lib/counters.glsl reports them): samples
// tested against their support, and those inside it.
uint gCandidates = 0u;
uint gNeighbours = 0u;

struct MlsResult {
    float value;
    vec3 gradient;  // world units
    bool fallback;  // the requested basis was undetermined: a smaller one was used
};

// Sums of one MLS evaluation's normal equations over the neighbourhood.
struct MlsSums {
    float sw, swf;                   // sum w, sum w f
    vec3 swd, swfd, swdDiag, swdOff; // sum w d, sum w f d, sum w d*d, sum w (d.x d.y, d.y d.z, d.z d.x)
    vec3 sw3d, sw3fd;                // constant basis' analytic gradient: sum gw d, sum gw f d
    bool onSample;                   // interpolating weight: x is on a sample, of value fOnSample
    float fOnSample;
    // The sums hold f - fRef, fRef the value of the first sample visited: MLS is exact under a
    // constant shift of the values, and float keeps their variation, not their magnitude, so
    // data offset far from 0 (1e6 + a small field) keeps its gradient (docs/stability.md).
    float fRef;
    bool haveRef;
};

// The quadratic basis' further sums: the moments sum w d^a of degree 3 and 4 and sum w f d^a of
// degree 2. Components of vec3s run over (x, y, z) as noted.
struct MlsQuadSums {
    vec3 m3Diag, m3a, m3b;  // (xxx, yyy, zzz), (xxy, yyz, zzx), (xxz, yyx, zzy)
    float m3xyz;
    vec3 m4Diag, m4Sq, m4a, m4b, m4c;  // (xxxx, ..), (xxyy, yyzz, zzxx), (xxxy, yyyz, zzzx),
                                       // (xxxz, yyyx, zzzy), (xxyz, yyzx, zzxy)
    vec3 swfDiag, swfOff;   // f (xx, yy, zz), f (xy, yz, zx)
};

// A polynomial in the shifted basis: coefficients of (1, d), and with the quadratic basis of
// (dx^2, dy^2, dz^2) and (dx dy, dy dz, dz dx).
struct MlsPoly {
    vec4 lin;
    vec3 sq, cross;
};

float mlsPolyAt(MlsPoly p, vec3 d) {
    float v = p.lin.x + dot(p.lin.yzw, d);
    if (kBasis == VMLS_BASIS_QUADRATIC) v += dot(p.sq, d * d) + dot(p.cross, d * d.yzx);
    return v;
}

// One sample of a walk: d = x_i - x in local units, q < 1 its support's q_i(x) (|d|^2 / h_i^2 for
// a ball, d^T M_i d for an ellipsoid, Eq. 7) and g = -grad_x q / 2 in local units (d / h_i^2 or
// M_i d): grad w_i = 8 (1 - q)^3 g for Wendland, the interpolating weight's own factor times g
// for Eq. 8. Pass 0 accumulates the normal equations, pass 1 the Eq. 9
// correction sum_i grad w_i r_i (z . b_i) from the fit c and z = A^-1 e0. Each call passes a
// literal pass, so inlining folds the other away. A sample the point is on (interpolating
// weight) is only noted.
void mlsVisit(const int pass, vec3 d, float q, vec3 g, float f, inout MlsSums s,
              inout MlsQuadSums qs, MlsPoly c, MlsPoly z, inout vec3 correction) {
    if (pass == 0 && !s.haveRef) {
        s.haveRef = true;
        s.fRef = f;
    }
    float w, gw;
    if (kWeight == VMLS_WEIGHT_WENDLAND) {
        float om = 1.0 - q;
        float om2 = om * om;
        gw = om2 * om;
        w = om2 * om2;
    } else {
        if (q < kOnSample) {
            if (pass == 0) {
                s.onSample = true;
                s.fOnSample = f;
            }
            return;
        }
        // ln(r)^2 - (1 - r)^2 and -theta'(r) / r = -2 (ln r + r (1 - r)) / r^2 in factored
        // form: both vanish at r = 1 by cancellation.
        float lnr = 0.5 * log(q);
        float r = sqrt(q);
        float s1 = 1.0 - r;
        w = max((lnr - s1) * (lnr + s1), 0.0);
        gw = -2.0 * (lnr + r * s1) / q;
    }
    f -= s.fRef;
    vec3 gradW = (kWeight == VMLS_WEIGHT_WENDLAND ? 8.0 * gw : gw) * g;
    if (pass == 1) {
        float residual = f - mlsPolyAt(c, d);
        correction += (residual * mlsPolyAt(z, d)) * gradW;
        return;
    }
    s.sw += w;
    s.swf += w * f;
    if (kBasis == VMLS_BASIS_CONSTANT) {
        s.sw3d += gradW;
        s.sw3fd += f * gradW;
    } else {
        vec3 wd = w * d;
        s.swd += wd;
        s.swfd += wd * f;
        vec3 wdd = wd * d;
        vec3 wdo = wd * d.yzx;
        s.swdDiag += wdd;
        s.swdOff += wdo;  // (xy, yz, zx)
        if (kBasis == VMLS_BASIS_QUADRATIC) {
            vec3 wd3 = wdd * d;
            qs.m3Diag += wd3;
            qs.m3a += wdd * d.yzx;
            qs.m3b += wdd * d.zxy;
            qs.m3xyz += wdo.x * d.z;
            qs.m4Diag += wd3 * d;
            qs.m4Sq += wdd * (d.yzx * d.yzx);
            qs.m4a += wd3 * d.yzx;
            qs.m4b += wd3 * d.zxy;
            qs.m4c += wdd * (d.yzx * d.zxy);
            qs.swfDiag += wdd * f;
            qs.swfOff += wdo * f;
        }
    }
}

// The walk over a regular grid: the rows of the support ball in grid coordinates g (d = x_i - x
// in spacings, so the support is per axis).
void mlsWindow(const int pass, vec3 g, inout MlsSums s, inout MlsQuadSums qs, MlsPoly c, MlsPoly z,
               inout vec3 correction) {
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
            // (The visits counted per row: the row is the ball's chord, so nearly all are in.)
            if (pass == 0) gCandidates += uint(max(i1 - i0 + 1, 0));
            for (int i = i0; i <= i1; ++i) {
                vec3 d = vec3(float(i) - g.x, dy, dz);
                float q = dot(d, d) * invH2;
                if (q >= 1.0) continue;
                if (pass == 0) gNeighbours += 1u;
                float f = volumeSample(row + i);
                mlsVisit(pass, d, q, d * invH2, f, s, qs, c, z, correction);
            }
        }
    }
}

// Sample i's support at world position x: dw = x_i - x (world), its q_i(x) and M_i dw
// (world^-1), for an ellipsoid (VMLS_SUPPORT_ELLIPSOID: M_i from its texels,
// shared/raycast_layout.h) or a ball of radius h_i (M_i = I / h_i^2). A ball takes one texel
// (position and 1 / h_i^2), so that a sample outside is rejected with one gather; its value is
// fetched only for the samples inside.
float supportQ(int i, vec3 x, out vec3 dw, out vec3 md) {
    if (kSupport == VMLS_SUPPORT_ELLIPSOID) {
        dw = texelFetch(pointSamples, i).xyz - x;
        vec4 a = texelFetch(pointMetrics, VMLS_METRIC_TEXELS * i);
        vec4 b = texelFetch(pointMetrics, VMLS_METRIC_TEXELS * i + 1);
        md = metricTimes(a, b, dw);
        return dot(dw, md);
    }
    vec4 ball = texelFetch(pointBalls, i);
    dw = ball.xyz - x;
    md = dw * ball.w;
    return dot(dw, dw) * ball.w;
}

// The walk over scattered samples: the list of the octree leaf that holds x (world), each
// sample with its own support (ball or ellipsoid); local units are the length unit params.eye.w.
void mlsOctree(const int pass, vec3 x, inout MlsSums s, inout MlsQuadSums qs, MlsPoly c, MlsPoly z,
               inout vec3 correction) {
    OctreeCursor cursor = octreeCursor(x);
    float unit = params.eye.w;
    float invUnit = 1.0 / unit;
    uint entry;
    while (octreeNext(cursor, entry)) {
        if (entry == kOctreeNone) continue;
        int i = int(entry);
        vec3 dw, md;
        float q = supportQ(i, x, dw, md);
        if (pass == 0) gCandidates += 1u;
        if (q >= 1.0) continue;
        if (pass == 0) gNeighbours += 1u;
        float f = texelFetch(pointSamples, i).w;
        // Local units: d_u = d / unit, and -grad q / 2 = unit * M d.
        mlsVisit(pass, dw * invUnit, q, unit * md, f, s, qs, c, z, correction);
    }
}

// The neighbourhood walk of kNeighbours: p is grid coordinates or a world position.
void mlsNeighbours(const int pass, vec3 p, inout MlsSums s, inout MlsQuadSums qs, MlsPoly c,
                   MlsPoly z, inout vec3 correction) {
    if (kNeighbours == VMLS_NEIGHBOURS_GRID) mlsWindow(pass, p, s, qs, c, z, correction);
    else mlsOctree(pass, p, s, qs, c, z, correction);
}

// Solves L D L^T x = b for the leading rank x rank block; x is zero beyond. Unrolled with constant
// bounds, so that every array index is a constant and the arrays become registers.
void mlsSolve10(float l[10][10], float dg[10], int rank, float b[10], out float x[10]) {
    float y[10];
    [[unroll]] for (int r = 0; r < 10; ++r) {
        float v = b[r];
        [[unroll]] for (int p = 0; p < 10; ++p)
            if (p < r) v -= l[r][p] * y[p];
        y[r] = v;
    }
    [[unroll]] for (int r = 9; r >= 0; --r) {
        float v = y[r] / dg[r];
        [[unroll]] for (int p = 0; p < 10; ++p)
            if (p > r) v -= l[p][r] * x[p];
        x[r] = r < rank ? v : 0.0;
    }
}

MlsPoly mlsPoly10(float x[10]) {
    return MlsPoly(vec4(x[0], x[1], x[2], x[3]), vec3(x[4], x[5], x[6]), vec3(x[7], x[8], x[9]));
}

// The quadratic fit c and z = A^-1 e0 in the basis (1, dx, dy, dz, dx^2, dy^2, dz^2, dx dy,
// dy dz, dz dx). The leading 4 x 4 block of A is the linear A and its factors are the first 4
// steps of the full factorization: a pivot failing at k >= 4 leaves the linear basis (rank 4),
// one at k in 1..3 the constant basis (rank 1). Returns the rank used.
int mlsQuadratic(MlsSums s, MlsQuadSums qs, out MlsPoly c, out MlsPoly z) {
    float a[10][10];  // lower triangle, from the 35 distinct moments
    a[0][0] = s.sw;
    a[1][0] = s.swd.x;  a[1][1] = s.swdDiag.x;
    a[2][0] = s.swd.y;  a[2][1] = s.swdOff.x;  a[2][2] = s.swdDiag.y;
    a[3][0] = s.swd.z;  a[3][1] = s.swdOff.z;  a[3][2] = s.swdOff.y;  a[3][3] = s.swdDiag.z;
    // xx
    a[4][0] = s.swdDiag.x;  a[4][1] = qs.m3Diag.x;  a[4][2] = qs.m3a.x;  a[4][3] = qs.m3b.x;
    a[4][4] = qs.m4Diag.x;
    // yy
    a[5][0] = s.swdDiag.y;  a[5][1] = qs.m3b.y;  a[5][2] = qs.m3Diag.y;  a[5][3] = qs.m3a.y;
    a[5][4] = qs.m4Sq.x;  a[5][5] = qs.m4Diag.y;
    // zz
    a[6][0] = s.swdDiag.z;  a[6][1] = qs.m3a.z;  a[6][2] = qs.m3b.z;  a[6][3] = qs.m3Diag.z;
    a[6][4] = qs.m4Sq.z;  a[6][5] = qs.m4Sq.y;  a[6][6] = qs.m4Diag.z;
    // xy
    a[7][0] = s.swdOff.x;  a[7][1] = qs.m3a.x;  a[7][2] = qs.m3b.y;  a[7][3] = qs.m3xyz;
    a[7][4] = qs.m4a.x;  a[7][5] = qs.m4b.y;  a[7][6] = qs.m4c.z;  a[7][7] = qs.m4Sq.x;
    // yz
    a[8][0] = s.swdOff.y;  a[8][1] = qs.m3xyz;  a[8][2] = qs.m3a.y;  a[8][3] = qs.m3b.z;
    a[8][4] = qs.m4c.x;  a[8][5] = qs.m4a.y;  a[8][6] = qs.m4b.z;  a[8][7] = qs.m4c.y;
    a[8][8] = qs.m4Sq.y;
    // zx
    a[9][0] = s.swdOff.z;  a[9][1] = qs.m3b.x;  a[9][2] = qs.m3xyz;  a[9][3] = qs.m3a.z;
    a[9][4] = qs.m4b.x;  a[9][5] = qs.m4c.y;  a[9][6] = qs.m4a.z;  a[9][7] = qs.m4c.x;
    a[9][8] = qs.m4c.z;  a[9][9] = qs.m4Sq.z;
    float rhs[10] = float[10](s.swf, s.swfd.x, s.swfd.y, s.swfd.z, qs.swfDiag.x, qs.swfDiag.y,
                              qs.swfDiag.z, qs.swfOff.x, qs.swfOff.y, qs.swfOff.z);

    // LDL^T; from the first failing pivot on, D = 1 and L = identity, so that everything stays
    // finite, and the rank cuts the solve to the leading block.
    float tol = kPivot;
    float l[10][10];
    float dg[10];
    int firstFail = 10;
    [[unroll]] for (int jc = 0; jc < 10; ++jc) {
        float v = a[jc][jc];
        [[unroll]] for (int p = 0; p < 10; ++p)
            if (p < jc) v -= l[jc][p] * l[jc][p] * dg[p];
        if (jc > 0 && firstFail == 10 && !(v > tol * a[jc][jc])) firstFail = jc;
        bool failed = firstFail <= jc;
        dg[jc] = failed ? 1.0 : v;
        [[unroll]] for (int r = 0; r < 10; ++r) {
            if (r <= jc) continue;
            float t = a[r][jc];
            [[unroll]] for (int p = 0; p < 10; ++p)
                if (p < jc) t -= l[r][p] * l[jc][p] * dg[p];
            l[r][jc] = failed ? 0.0 : t / v;
        }
    }
    int rank = firstFail == 10 ? 10 : firstFail >= 4 ? 4 : 1;
    float x[10];
    mlsSolve10(l, dg, rank, rhs, x);
    c = mlsPoly10(x);
    if (kGradient == VMLS_GRADIENT_ANALYTIC) {
        float e0[10] = float[10](1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        mlsSolve10(l, dg, rank, e0, x);
        z = mlsPoly10(x);
    }
    return rank;
}

// MLS at world position xWorld over the neighbourhood kNeighbours selects: a regular grid
// (local units: grid spacings) or scattered samples (local units: the length unit).
MlsResult mlsEvaluate(vec3 xWorld) {
    vec3 p = kNeighbours == VMLS_NEIGHBOURS_GRID ? (xWorld - params.gridOrigin.xyz) * params.gridInvSpacing.xyz
                              : xWorld;
    // Local units to world: per axis for the grid.
    vec3 toWorld = kNeighbours == VMLS_NEIGHBOURS_GRID ? params.gridInvSpacing.xyz : vec3(1.0 / params.eye.w);
    MlsSums sums = MlsSums(0.0, 0.0, vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0),
                           vec3(0.0), false, 0.0, 0.0, false);
    MlsQuadSums qsums = MlsQuadSums(vec3(0.0), vec3(0.0), vec3(0.0), 0.0, vec3(0.0), vec3(0.0),
                                    vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0));
    MlsPoly none = MlsPoly(vec4(0.0), vec3(0.0), vec3(0.0));
    vec3 unused = vec3(0.0);
    mlsNeighbours(0, p, sums, qsums, none, none, unused);
    float sw = sums.sw, swf = sums.swf;
    vec3 swd = sums.swd, swfd = sums.swfd, swdDiag = sums.swdDiag, swdOff = sums.swdOff;
    vec3 sw3d = sums.sw3d, sw3fd = sums.sw3fd;
    // Interpolating weight on a sample: f is its value; its gradient has no limit there in
    // general (it grows like 1 / (r |ln r|^3)), so it is that of the reconstruction from the
    // other samples, which is all the sums hold.
    bool onSample = kWeight == VMLS_WEIGHT_INTERPOLATING && sums.onSample;

    MlsResult r;
    r.fallback = false;
    r.gradient = vec3(0.0);
    if (sw <= 0.0) {
        r.value = onSample ? sums.fOnSample : 0.0;
        r.fallback = !onSample || kBasis > VMLS_BASIS_CONSTANT;
        return r;
    }
    float mean = swf / sw;  // of f - fRef, as every sum and fit below
    if (kBasis == VMLS_BASIS_CONSTANT) {
        // Shepard: grad f = sum grad(w_i) (f_i - f) / sum w_i.
        r.value = onSample ? sums.fOnSample : mean + sums.fRef;
        r.gradient = (sw3fd - mean * sw3d) / sw * toWorld;
        return r;
    }
    r.value = mean;  // the constant fit where the basis is undetermined

    // The fit c and, for Eq. 9, z = A^-1 e0; the constant basis where the requested one is
    // undetermined (the quadratic falls back to the linear basis first).
    MlsPoly c = MlsPoly(vec4(mean, 0.0, 0.0, 0.0), vec3(0.0), vec3(0.0));
    MlsPoly z = MlsPoly(vec4(1.0 / sw, 0.0, 0.0, 0.0), vec3(0.0), vec3(0.0));
    if (kBasis == VMLS_BASIS_QUADRATIC) {
        int rank = mlsQuadratic(sums, qsums, c, z);
        r.fallback = rank < 10;
        r.value = c.lin.x;
        r.gradient = c.lin.yzw;  // Eq. 10, grid units (zero for the constant fallback)
    } else {
        // A = [sw swd^T; swd S], S symmetric with diagonal swdDiag and off-diagonals swdOff.
        float a00 = sw, a10 = swd.x, a20 = swd.y, a30 = swd.z;
        float a11 = swdDiag.x, a22 = swdDiag.y, a33 = swdDiag.z;
        float a21 = swdOff.x, a32 = swdOff.y, a31 = swdOff.z;
        float tol = kPivot;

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
        if (determined) {
            // L y = b, z = D^-1 y, L^T c = z.
            float y0 = swf;
            float y1 = swfd.x - l10 * y0;
            float y2 = swfd.y - l20 * y0 - l21 * y1;
            float y3 = swfd.z - l30 * y0 - l31 * y1 - l32 * y2;
            c.lin.w = y3 / d3;
            c.lin.z = y2 / d2 - l32 * c.lin.w;
            c.lin.y = y1 / d1 - l21 * c.lin.z - l31 * c.lin.w;
            c.lin.x = y0 / d0 - l10 * c.lin.y - l20 * c.lin.z - l30 * c.lin.w;
            r.value = c.lin.x;
            r.gradient = c.lin.yzw;  // Eq. 10, grid units
            if (kGradient == VMLS_GRADIENT_ANALYTIC) {
                float e1 = -l10;
                float e2 = -l20 - l21 * e1;
                float e3 = -l30 - l31 * e1 - l32 * e2;
                z.lin.w = e3 / d3;
                z.lin.z = e2 / d2 - l32 * z.lin.w;
                z.lin.y = e1 / d1 - l21 * z.lin.z - l31 * z.lin.w;
                z.lin.x = 1.0 / d0 - l10 * z.lin.y - l20 * z.lin.z - l30 * z.lin.w;
            }
        } else {
            r.fallback = true;
        }
    }
    if (kGradient == VMLS_GRADIENT_ANALYTIC) {
        // Eq. 9 in the basis frozen at x: grad f = grad of the fit + z . sum_i grad w_i r_i b_i,
        // residuals r_i = f_i - b_i^T c: a second walk.
        vec3 correction = vec3(0.0);
        mlsNeighbours(1, p, sums, qsums, c, z, correction);
        r.gradient += correction;
    }
    r.value = onSample ? sums.fOnSample : r.value + sums.fRef;
    r.gradient *= toWorld;
    return r;
}

#endif
