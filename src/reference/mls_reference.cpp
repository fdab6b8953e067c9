// Double-precision MLS, written independently of the GLSL but making the same decisions.
#include "reference/mls_reference.h"

#include <cmath>

#include "shared/raycast_layout.h"

namespace vmls {
namespace {

// r^2 = |d|^2 / h^2 below which the evaluation point is taken to be on a sample, where the
// interpolating weight (Eq. 8) is infinite. The GLSL uses a larger one (float positions).
constexpr double kOnSample = 1e-12;

// The weight w(q) of a sample at q = |d|^2 / h^2 < 1 and gw(q) with grad_x w = scale * gw * g,
// where g = -grad_x q / 2 = d / h^2 for a ball and M d for an ellipsoid (d = x_i - x, local units;
// scale from gradientScale). Wendland (Eq. 6): w = (1 - q)^4, grad w = 8 (1 - q)^3 g.
// Interpolating (Eq. 8): w = ln(r)^2 - r^2 + 2 r - 1 with r = sqrt(q), dw/dr = 2 ln(r) / r - 2 r
// + 2 and grad r = -g / r, so grad w = -(dw/dr) / r * g.
struct SampleWeight {
    double w, gw;
};

SampleWeight sampleWeight(Weight weight, double q) {
    if (weight == Weight::Wendland) {
        double om = 1.0 - q;
        double om3 = om * om * om;
        return {om3 * om, om3};
    }
    // In factored form, w = (ln r - (1 - r)) (ln r + (1 - r)), gw = -2 (ln r + r (1 - r)) / r^2:
    // both vanish at r = 1 by cancellation (w ~ (1 - r)^3), and no rounding below zero.
    double r = std::sqrt(q), lnr = 0.5 * std::log(q), s = 1.0 - r;
    return {std::max((lnr - s) * (lnr + s), 0.0), -2.0 * (lnr + r * s) / q};
}

double gradientScale(Weight weight) { return weight == Weight::Wendland ? 8.0 : 1.0; }

// The shifted basis at d: (1), (1, d) or (1, d, dx^2, dy^2, dz^2, dx dy, dy dz, dz dx).
template <int N>
void basisAt(const dvec3& d, double b[N]) {
    b[0] = 1.0;
    if constexpr (N > 1) {
        b[1] = d.x;
        b[2] = d.y;
        b[3] = d.z;
    }
    if constexpr (N > 4) {
        b[4] = d.x * d.x;
        b[5] = d.y * d.y;
        b[6] = d.z * d.z;
        b[7] = d.x * d.y;
        b[8] = d.y * d.z;
        b[9] = d.z * d.x;
    }
}

}  // namespace

// MLS with the N-term basis (1 constant, 4 linear, 10 quadratic) over a neighbourhood:
// enumerate(visit) calls visit(d, q, g, f) for every sample whose support holds x (q < 1), where
// d = x_i - x in the caller's local units and g = -grad_x q / 2 in them: d / h_i^2 for a ball of
// radius h_i, M_i d for an ellipsoid (Eq. 7). The gradient comes out in local units; the caller
// converts it.
//
// With `lebesgue`, also the Lebesgue function there: sum |phi_i| over the shape functions of the
// fit actually used, phi_i = w_i b_i . z (f = sum phi_i f_i, and sum phi_i = 1), so that
// |f - c| <= lebesgue * max |f_i - c| for every c: the overshoot bound of empty-space skipping.
template <int N, class Enumerate>
FieldSample mlsFit(const ReconstructionParams& params, Enumerate&& enumerate,
                   double* lebesgue = nullptr) {
    const bool interpolating = params.weight == Weight::Interpolating;

    // Visits every sample with a positive weight as visit(d, w, grad_x w_i, f_i), except a
    // sample the point lies on (interpolating weight), which is only noted.
    bool onSample = false;
    double fOnSample = 0.0;
    auto forEachNeighbour = [&](auto&& visit) {
        enumerate([&](const dvec3& d, double q, const dvec3& g, double f) {
            if (interpolating && q < kOnSample) {
                onSample = true;
                fOnSample = f;
                return;
            }
            SampleWeight sw = sampleWeight(params.weight, q);
            visit(d, sw.w, (gradientScale(params.weight) * sw.gw) * g, f);
        });
    };

    // Normal equations in the shifted basis: A = sum w b b^T (lower triangle), rhs = sum w f b.
    double a[N][N] = {};
    double rhs[N] = {};
    dvec3 sgd(0.0), sgfd(0.0);  // constant basis' analytic gradient: sum grad w, sum f grad w
    forEachNeighbour([&](const dvec3& d, double w, const dvec3& gradW, double f) {
        if constexpr (N == 1) {
            sgd += gradW;
            sgfd += f * gradW;
        }
        double b[N];
        basisAt<N>(d, b);
        for (int r = 0; r < N; ++r) {
            rhs[r] += w * f * b[r];
            for (int c = 0; c <= r; ++c) a[r][c] += w * b[r] * b[c];
        }
    });

    FieldSample out;
    const double sw = a[0][0];
    // Shepard weights and the value on a sample are convex combinations.
    if (lebesgue) *lebesgue = 1.0;
    if (sw <= 0.0) {
        // On a sample with no other one in reach: its value, and no gradient to speak of.
        out.value = onSample ? fOnSample : 0.0;
        out.fallback = !onSample || N > 1;
        if (lebesgue && !onSample) *lebesgue = 0.0;  // no sample reaches x: the value is 0
        return out;
    }
    if constexpr (N == 1) {
        // Shepard: grad f = sum grad(w_i) (f_i - f) / sum w_i.
        const double mean = rhs[0] / sw;
        out.value = onSample ? fOnSample : mean;
        out.gradient = (sgfd - mean * sgd) / sw;
        return out;
    }

    // LDL^T without square roots (Eq. 20); a pivot below the threshold means rank deficiency.
    // The leading 4 x 4 block of the quadratic A is the linear A, and its factors are the first 4
    // steps of the full factorization: a failure at k >= 4 leaves the linear basis (rank 4), one
    // at k in 1..3 the constant basis (rank 1).
    double l[N][N] = {};
    double dg[N] = {};
    int rank = N;
    for (int jc = 0; jc < N; ++jc) {
        double v = a[jc][jc];
        for (int p = 0; p < jc; ++p) v -= l[jc][p] * l[jc][p] * dg[p];
        if (jc > 0 && !(v > params.pivot * a[jc][jc])) {
            rank = jc >= 4 ? 4 : 1;
            break;
        }
        dg[jc] = v;
        l[jc][jc] = 1.0;
        for (int r = jc + 1; r < N; ++r) {
            double s = a[r][jc];
            for (int p = 0; p < jc; ++p) s -= l[r][p] * l[jc][p] * dg[p];
            l[r][jc] = s / v;
        }
    }
    // Solves the leading rank x rank block of A x = b with the factors; x is zero beyond.
    auto solve = [&](const double b[N], double x[N]) {
        double y[N];
        for (int r = 0; r < rank; ++r) {
            y[r] = b[r];
            for (int p = 0; p < r; ++p) y[r] -= l[r][p] * y[p];
        }
        for (int r = N - 1; r >= 0; --r) {
            if (r >= rank) {
                x[r] = 0.0;
                continue;
            }
            x[r] = y[r] / dg[r];
            for (int p = r + 1; p < rank; ++p) x[r] -= l[p][r] * x[p];
        }
    };
    // The fit c and z = A^-1 e0, of the basis actually used.
    double c[N], z[N];
    double e0[N] = {1.0};
    solve(rhs, c);
    solve(e0, z);
    out.value = c[0];
    if (lebesgue && !onSample) {
        double sum = 0.0;
        forEachNeighbour([&](const dvec3& d, double w, const dvec3&, double) {
            double b[N];
            basisAt<N>(d, b);
            double zb = 0.0;
            for (int r = 0; r < N; ++r) zb += z[r] * b[r];
            sum += std::abs(w * zb);
        });
        *lebesgue = sum;
    }
    if constexpr (N > 1)
        if (rank > 1) out.gradient = dvec3(c[1], c[2], c[3]);  // Eq. 10, grid units
    out.fallback = rank < N;
    if (params.gradient == Gradient::Analytic) {
        // Eq. 9 in the basis frozen at x: grad f = grad of the fit + z . sum_i grad w_i r_i b_i,
        // with residuals r_i = f_i - b_i^T c.
        dvec3 correction(0.0);
        forEachNeighbour([&](const dvec3& d, double, const dvec3& gradW, double f) {
            double b[N];
            basisAt<N>(d, b);
            double residual = f, zb = 0.0;
            for (int r = 0; r < N; ++r) {
                residual -= c[r] * b[r];
                zb += z[r] * b[r];
            }
            correction += (residual * zb) * gradW;
        });
        out.gradient += correction;
    }
    // On a sample (interpolating weight) f is that sample's value; its gradient has no limit
    // there in general (it grows like 1 / (r |ln r|^3)), so the gradient is that of the
    // reconstruction from the other samples, at x.
    if (onSample) out.value = fOnSample;
    return out;
}

template <class Enumerate>
FieldSample mlsFitBasis(const ReconstructionParams& params, Enumerate&& enumerate,
                        double* lebesgue = nullptr) {
    switch (params.basis) {
        case Basis::Constant: return mlsFit<1>(params, enumerate, lebesgue);
        case Basis::Linear: return mlsFit<4>(params, enumerate, lebesgue);
        case Basis::Quadratic: return mlsFit<10>(params, enumerate, lebesgue);
    }
    return mlsFit<4>(params, enumerate, lebesgue);
}

// One default pivot threshold for the scene key, the CPU reference and the shaders.
static_assert(ReconstructionParams{}.pivot == VMLS_PIVOT_RELATIVE);
static_assert(ReconstructionParams{}.pivot == VMLS_PIVOT_RELATIVE);

FieldSample mlsGrid(const RegularGrid& grid, const ReconstructionParams& params, const dvec3& x,
                    double* lebesgue) {
    // Grid coordinates: d in spacings, so the support is per axis.
    const dvec3 g = (x - grid.origin) / grid.spacing;
    const double h = params.support;
    const double invH2 = 1.0 / (h * h);
    ivec3 lo, hi;
    for (int ax = 0; ax < 3; ++ax) {
        lo[ax] = std::max(int(std::ceil(g[ax] - h)), 0);
        hi[ax] = std::min(int(std::floor(g[ax] + h)), int(grid.dims[ax]) - 1);
    }
    FieldSample out = mlsFitBasis(params, [&](auto&& visit) {
        for (int k = lo.z; k <= hi.z; ++k)
            for (int j = lo.y; j <= hi.y; ++j)
                for (int i = lo.x; i <= hi.x; ++i) {
                    dvec3 d = dvec3(i, j, k) - g;
                    double q = glm::dot(d, d) * invH2;
                    if (q >= 1.0) continue;
                    visit(d, q, d * invH2,
                          double(grid.samples()[grid.index(uint32_t(i), uint32_t(j), uint32_t(k))]));
                }
    }, lebesgue);
    out.gradient /= grid.spacing;  // to world units
    return out;
}

namespace {

// MLS over scattered samples: candidates(visit) calls visit(i) for a superset of the samples
// whose support contains x. Local units: the point set's unit (median nearest-neighbour distance).
template <class Candidates>
FieldSample mlsPointsWith(const PointSet& points, const ReconstructionParams& params,
                          const dvec3& x, Candidates&& candidates, double* lebesgue = nullptr) {
    const double unit = points.unit;
    const bool ellipsoids = points.ellipsoidal();
    FieldSample out = mlsFitBasis(params, [&](auto&& visit) {
        candidates([&](uint32_t i) {
            const dvec3 dw = points.positions[i] - x;
            const double f = double(points.values[i]);
            if (ellipsoids) {
                // q = d^T M d (world); in local units M_u = unit^2 M, so M_u d_u = unit M d_w.
                const dvec3 md = points.metrics[i] * dw;
                const double q = glm::dot(dw, md);
                if (!(q < 1.0)) return;
                visit(dw / unit, q, unit * md, f);
                return;
            }
            const double r2 = glm::dot(dw, dw);
            const double h = points.radii[i];
            if (!(r2 < h * h)) return;
            const double hu = h / unit;
            visit(dw / unit, r2 / (h * h), (dw / unit) / (hu * hu), f);
        });
    }, lebesgue);
    out.gradient /= unit;  // to world units
    return out;
}

}  // namespace

FieldSample mlsPoints(const PointSet& points, const RedundantOctree& octree,
                      const ReconstructionParams& params, const dvec3& x, double* lebesgue) {
    return mlsPointsWith(points, params, x, [&](auto&& visit) {
        octree.forEachCandidate(x, visit);
    }, lebesgue);
}

FieldSample mlsPointsBruteForce(const PointSet& points, const ReconstructionParams& params,
                                const dvec3& x) {
    return mlsPointsWith(points, params, x, [&](auto&& visit) {
        for (uint32_t i = 0; i < uint32_t(points.positions.size()); ++i) visit(i);
    });
}

}  // namespace vmls
