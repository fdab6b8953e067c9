// Double-precision MLS, written independently of the GLSL but making the same decisions.
#include "reference/mls_reference.h"

#include <cmath>

#include "shared/raycast_layout.h"

namespace vmls {

double mlsPivotThreshold() { return VMLS_PIVOT_RELATIVE; }

FieldSample mlsGrid(const RegularGrid& grid, const ReconstructionParams& params, const dvec3& x) {
    const dvec3 g = (x - grid.origin) / grid.spacing;
    const double h = params.support;
    const double invH2 = 1.0 / (h * h);
    const bool linear = params.basis == Basis::Linear;

    // Normal equations in the shifted basis b = (1, d), d = x_i - x in grid spacings.
    double a[4][4] = {};
    double rhs[4] = {};
    double sw = 0.0, swf = 0.0;
    dvec3 sw3d(0.0), sw3fd(0.0);
    // Visits every sample with a positive weight as visit(d, 1 - q, f_i): d = x_i - x in grid
    // spacings, q = |d|^2 / h^2.
    ivec3 lo, hi;
    for (int ax = 0; ax < 3; ++ax) {
        lo[ax] = std::max(int(std::ceil(g[ax] - h)), 0);
        hi[ax] = std::min(int(std::floor(g[ax] + h)), int(grid.dims[ax]) - 1);
    }
    auto forEachNeighbour = [&](auto&& visit) {
        for (int k = lo.z; k <= hi.z; ++k)
            for (int j = lo.y; j <= hi.y; ++j)
                for (int i = lo.x; i <= hi.x; ++i) {
                    dvec3 d = dvec3(i, j, k) - g;
                    double q = glm::dot(d, d) * invH2;
                    if (q >= 1.0) continue;
                    visit(d, 1.0 - q, double(grid.values[grid.index(uint32_t(i), uint32_t(j), uint32_t(k))]));
                }
    };
    forEachNeighbour([&](const dvec3& d, double om, double f) {
        double w = om * om * om * om;
        sw += w;
        swf += w * f;
        if (!linear) {
            sw3d += om * om * om * d;
            sw3fd += om * om * om * f * d;
            return;
        }
        double b[4] = {1.0, d.x, d.y, d.z};
        for (int r = 0; r < 4; ++r) {
            rhs[r] += w * f * b[r];
            for (int c = 0; c <= r; ++c) a[r][c] += w * b[r] * b[c];
        }
    });

    FieldSample out;
    if (sw <= 0.0) {
        out.fallback = true;
        return out;
    }
    const double mean = swf / sw;
    out.value = mean;
    if (!linear) {
        out.gradient = 8.0 * invH2 * (sw3fd - mean * sw3d) / sw / grid.spacing;
        return out;
    }

    // LDL^T without square roots (Eq. 20); a pivot below the threshold means rank deficiency.
    double l[4][4] = {};
    double dg[4] = {};
    bool determined = true;
    for (int jc = 0; jc < 4 && determined; ++jc) {
        double v = a[jc][jc];
        for (int p = 0; p < jc; ++p) v -= l[jc][p] * l[jc][p] * dg[p];
        if (jc > 0 && !(v > mlsPivotThreshold() * a[jc][jc])) {
            determined = false;
            break;
        }
        dg[jc] = v;
        l[jc][jc] = 1.0;
        for (int r = jc + 1; r < 4; ++r) {
            double s = a[r][jc];
            for (int p = 0; p < jc; ++p) s -= l[r][p] * l[jc][p] * dg[p];
            l[r][jc] = s / v;
        }
    }
    // Solves A x = b with the factors.
    auto solve = [&](const double b[4], double x[4]) {
        double y[4];
        for (int r = 0; r < 4; ++r) {
            y[r] = b[r];
            for (int p = 0; p < r; ++p) y[r] -= l[r][p] * y[p];
        }
        for (int r = 3; r >= 0; --r) {
            x[r] = y[r] / dg[r];
            for (int p = r + 1; p < 4; ++p) x[r] -= l[p][r] * x[p];
        }
    };
    // The fit c (the constant basis when the linear one is undetermined) and z = A^-1 e0.
    double c[4] = {mean, 0.0, 0.0, 0.0};
    double z[4] = {1.0 / sw, 0.0, 0.0, 0.0};
    if (determined) {
        solve(rhs, c);
        const double e0[4] = {1.0, 0.0, 0.0, 0.0};
        solve(e0, z);
        out.value = c[0];
        out.gradient = dvec3(c[1], c[2], c[3]);  // Eq. 10, grid units
    } else {
        out.fallback = true;
    }
    if (params.gradient == Gradient::Analytic) {
        // Eq. 9 in the basis frozen at x: grad f = grad of the fit + z . sum_i grad w_i r_i p_i,
        // with residuals r_i = f_i - p_i^T c and grad w_i = 8 (1 - q)^3 d_i / h^2.
        dvec3 correction(0.0);
        forEachNeighbour([&](const dvec3& d, double om, double f) {
            double residual = f - (c[0] + c[1] * d.x + c[2] * d.y + c[3] * d.z);
            double zp = z[0] + z[1] * d.x + z[2] * d.y + z[3] * d.z;
            correction += (8.0 * invH2 * om * om * om * residual * zp) * d;
        });
        out.gradient += correction;
    }
    out.gradient /= grid.spacing;  // to world units
    return out;
}

}  // namespace vmls
