// The reference methods of a regular grid in double precision, and the dispatch over methods.
// Written from the formulas, independently of shaders/lib/kernel_grid.glsl, which folds the
// grid's linear extension into its weights instead of extending the samples.
#include "reference/reconstruction.h"

#include <cmath>

#include "core/error.h"
#include "reference/mls_reference.h"

namespace vmls {
namespace {

/// The sample at (i, j, k), each index in [-1, n]: outside the grid, the linear extension
/// f(-1) = 2 f(0) - f(1) and f(n) = 2 f(n-1) - f(n-2), axis by axis.
double extended(const RegularGrid& grid, int i, int j, int k) {
    const ivec3 n(grid.dims);
    if (i < 0) return 2.0 * extended(grid, 0, j, k) - extended(grid, 1, j, k);
    if (i >= n.x) return 2.0 * extended(grid, n.x - 1, j, k) - extended(grid, n.x - 2, j, k);
    if (j < 0) return 2.0 * extended(grid, i, 0, k) - extended(grid, i, 1, k);
    if (j >= n.y) return 2.0 * extended(grid, i, n.y - 1, k) - extended(grid, i, n.y - 2, k);
    if (k < 0) return 2.0 * extended(grid, i, j, 0) - extended(grid, i, j, 1);
    if (k >= n.z) return 2.0 * extended(grid, i, j, n.z - 1) - extended(grid, i, j, n.z - 2);
    return double(grid.samples()[grid.index(uint32_t(i), uint32_t(j), uint32_t(k))]);
}

/// The cell (its lowest corner, in [0, n-2]) and the fraction within it, per axis.
void cellOf(const RegularGrid& grid, const dvec3& x, ivec3& cell, dvec3& t) {
    const dvec3 g = (x - grid.origin) / grid.spacing;
    for (int a = 0; a < 3; ++a) {
        cell[a] = std::clamp(int(std::floor(g[a])), 0, int(grid.dims[a]) - 2);
        t[a] = g[a] - double(cell[a]);
    }
}

}  // namespace

FieldSample trilinearGrid(const RegularGrid& grid, const dvec3& x) {
    ivec3 c;
    dvec3 t;
    cellOf(grid, x, c, t);
    FieldSample out;
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
                const int i = c.x + dx, j = c.y + dy, k = c.z + dz;
                const double w = (dx ? t.x : 1.0 - t.x) * (dy ? t.y : 1.0 - t.y) *
                                 (dz ? t.z : 1.0 - t.z);
                const dvec3 central(extended(grid, i + 1, j, k) - extended(grid, i - 1, j, k),
                                    extended(grid, i, j + 1, k) - extended(grid, i, j - 1, k),
                                    extended(grid, i, j, k + 1) - extended(grid, i, j, k - 1));
                out.value += w * extended(grid, i, j, k);
                out.gradient += w * 0.5 * central;
            }
    out.gradient /= grid.spacing;
    return out;
}

FieldSample bsplineGrid(const RegularGrid& grid, const dvec3& x) {
    ivec3 c;
    dvec3 t;
    cellOf(grid, x, c, t);
    // Weights and derivatives of the samples at cell - 1 .. cell + 2, per axis.
    double w[3][4], dw[3][4];
    for (int a = 0; a < 3; ++a) {
        const double s = t[a], u = 1.0 - s;
        w[a][0] = u * u * u / 6.0;
        w[a][1] = (3.0 * s * s * s - 6.0 * s * s + 4.0) / 6.0;
        w[a][2] = (-3.0 * s * s * s + 3.0 * s * s + 3.0 * s + 1.0) / 6.0;
        w[a][3] = s * s * s / 6.0;
        dw[a][0] = -0.5 * u * u;
        dw[a][1] = 0.5 * (3.0 * s * s - 4.0 * s);
        dw[a][2] = 0.5 * (-3.0 * s * s + 2.0 * s + 1.0);
        dw[a][3] = 0.5 * s * s;
    }
    FieldSample out;
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) {
                const double f = extended(grid, c.x + i - 1, c.y + j - 1, c.z + k - 1);
                out.value += w[0][i] * w[1][j] * w[2][k] * f;
                out.gradient += f * dvec3(dw[0][i] * w[1][j] * w[2][k],
                                          w[0][i] * dw[1][j] * w[2][k],
                                          w[0][i] * w[1][j] * dw[2][k]);
            }
    out.gradient /= grid.spacing;
    return out;
}

FieldSample reconstruct(const RegularGrid& grid, const ReconstructionParams& params, const dvec3& x) {
    switch (params.method) {
        case Method::Mls: return mlsGrid(grid, params, x);
        case Method::Trilinear: return trilinearGrid(grid, x);
        case Method::Bspline: return bsplineGrid(grid, x);
        case Method::Analytic: return {marschnerLobb(x), marschnerLobbGradient(x), false};
        case Method::TetLinear: break;
    }
    fail("internal: unknown reconstruction method");
}

std::string describe(const ReconstructionParams& p, bool irregular) {
    switch (p.method) {
        case Method::Mls:
            return cat("mls, ", toString(p.basis), " basis, ", toString(p.weight), " weight, ",
                       irregular ? "supports above" : cat("support ", p.support, " spacings"), ", ",
                       toString(p.gradient), " gradient");
        case Method::Trilinear: return "trilinear, central-difference gradients";
        case Method::Bspline: return "cubic B-spline, analytic gradient";
        case Method::Analytic: return "the analytic Marschner-Lobb function (ground truth)";
        case Method::TetLinear:
            return "piecewise linear in the tets, interpolated solid-angle-weighted vertex gradients";
    }
    return "?";
}

}  // namespace vmls
