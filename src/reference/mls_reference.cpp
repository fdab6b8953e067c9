// Double-precision MLS, written independently of the GLSL but making the same decisions.
#include "reference/mls_reference.h"

#include <cmath>

#include "shared/raycast_layout.h"

namespace vmls {

double mlsPivotThreshold() { return VMLS_PIVOT_RELATIVE; }

MlsSample mlsGrid(const RegularGrid& grid, const MlsGridParams& params, const dvec3& x) {
    const dvec3 g = (x - grid.origin) / grid.spacing;
    const double h = params.support;
    const double invH2 = 1.0 / (h * h);
    const bool linear = params.basis == Basis::Linear;

    // Normal equations in the shifted basis b = (1, d), d = x_i - x in grid spacings.
    double a[4][4] = {};
    double rhs[4] = {};
    double sw = 0.0, swf = 0.0;
    dvec3 sw3d(0.0), sw3fd(0.0);
    ivec3 lo, hi;
    for (int ax = 0; ax < 3; ++ax) {
        lo[ax] = std::max(int(std::ceil(g[ax] - h)), 0);
        hi[ax] = std::min(int(std::floor(g[ax] + h)), int(grid.dims[ax]) - 1);
    }
    for (int k = lo.z; k <= hi.z; ++k)
        for (int j = lo.y; j <= hi.y; ++j)
            for (int i = lo.x; i <= hi.x; ++i) {
                dvec3 d = dvec3(i, j, k) - g;
                double q = glm::dot(d, d) * invH2;
                if (q >= 1.0) continue;
                double om = 1.0 - q;
                double w = om * om * om * om;
                double f = grid.values[grid.index(uint32_t(i), uint32_t(j), uint32_t(k))];
                sw += w;
                swf += w * f;
                if (!linear) {
                    sw3d += om * om * om * d;
                    sw3fd += om * om * om * f * d;
                    continue;
                }
                double b[4] = {1.0, d.x, d.y, d.z};
                for (int r = 0; r < 4; ++r) {
                    rhs[r] += w * f * b[r];
                    for (int c = 0; c <= r; ++c) a[r][c] += w * b[r] * b[c];
                }
            }

    MlsSample out;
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
    for (int jc = 0; jc < 4; ++jc) {
        double v = a[jc][jc];
        for (int p = 0; p < jc; ++p) v -= l[jc][p] * l[jc][p] * dg[p];
        if (jc > 0 && !(v > mlsPivotThreshold() * a[jc][jc])) {
            out.fallback = true;
            out.gradient = dvec3(0.0);
            return out;
        }
        dg[jc] = v;
        l[jc][jc] = 1.0;
        for (int r = jc + 1; r < 4; ++r) {
            double s = a[r][jc];
            for (int p = 0; p < jc; ++p) s -= l[r][p] * l[jc][p] * dg[p];
            l[r][jc] = s / v;
        }
    }
    double y[4];
    for (int r = 0; r < 4; ++r) {
        y[r] = rhs[r];
        for (int p = 0; p < r; ++p) y[r] -= l[r][p] * y[p];
    }
    double c[4];
    for (int r = 3; r >= 0; --r) {
        c[r] = y[r] / dg[r];
        for (int p = r + 1; p < 4; ++p) c[r] -= l[p][r] * c[p];
    }
    out.value = c[0];
    out.gradient = dvec3(c[1], c[2], c[3]) / grid.spacing;  // Eq. 10, to world units
    return out;
}

}  // namespace vmls
