// Preintegration of linear segments (Eq. 12, 13) by piecewise-exact quadrature, the per-length
// tables built from it, and their lookups for table and clipped lengths (Sec. 5); also the front-
// and back-weighted integrals of preintegrated lighting, their tables and shaded lookups.
#include "preint/preint_table.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cassert>
#include <cmath>
#include <exception>
#include <thread>

#include "core/error.h"

namespace vmls {

namespace {

// Optical depth one quadrature sub-step may span, so that the exponential is resolved for large
// tau: Gauss-Legendre-5 on exp(-x) over x in [0, 0.25] is exact to ~1e-13 relative.
constexpr double kMaxDepthPerStep = 0.25;
// Transmittance below which the rest of a segment cannot change C by more than this times |c|.
constexpr double kNegligibleTransmittance = 1e-16;
// Sub-steps per transfer-function piece are capped; kNegligibleTransmittance ends long ones early.
constexpr double kMaxSubSteps = 1e9;
// A piece that would need more sub-steps than this is first cut where its transmittance becomes
// negligible (opaque pieces: an iso peak of tau 1e12 costs what one of tau 1 does). Pieces below
// it are integrated exactly as before, bit for bit.
constexpr double kCutSubSteps = 4096.0;

// The length of the part of a piece (length L, tau linear from tauA to tauB) that matters: where
// its optical depth tauA u + (tauB - tauA) u^2 / (2L) reaches -ln(kNegligibleTransmittance /
// scale) plus a margin, beyond which the transmittance, times scale, is below
// kNegligibleTransmittance and the integrals gain less than that times the piece length. L itself
// when the whole piece matters or is cheap enough to integrate whole.
double relevantLength(double L, double tauA, double tauB, double maxStep, double scale) {
    const double depth = 0.5 * L * (tauA + tauB);
    const double n = std::max({1.0, L / maxStep, depth / kMaxDepthPerStep});
    if (n <= kCutSubSteps || !(scale > 0.0)) return L;
    const double target = std::log(scale / kNegligibleTransmittance) + 8.0;
    if (!(depth > target)) return L;
    // The root in (0, L) of c2 u^2 + tauA u - target (depth increases along the piece), in the
    // form that does not cancel.
    const double c2 = 0.5 * (tauB - tauA) / L;
    const double u = 2.0 * target / (tauA + std::sqrt(std::max(0.0, tauA * tauA + 4.0 * c2 * target)));
    return std::min(L, u);
}

// 5-point Gauss-Legendre rule on [0, 1] (nodes (1 +- xi)/2, weights w/2 of the [-1, 1] rule).
constexpr std::array<double, 5> kGlNode = {
    0.5 * (1.0 - 0.9061798459386639927976269), 0.5 * (1.0 - 0.5384693101056830910363144), 0.5,
    0.5 * (1.0 + 0.5384693101056830910363144), 0.5 * (1.0 + 0.9061798459386639927976269)};
constexpr std::array<double, 5> kGlWeight = {
    0.5 * 0.2369268850561890875142640, 0.5 * 0.4786286704993664680412915, 0.5 * 128.0 / 225.0,
    0.5 * 0.4786286704993664680412915, 0.5 * 0.2369268850561890875142640};

// G = int_0^L exp(-(tauA u + (tauB - tauA) u^2 / (2L))) du: the transmittance, relative to the
// start of a piece, integrated over a piece on which tau goes linearly from tauA to tauB. scale is
// the transmittance at the piece start; the integral stops once scale * exp(...) is negligible.
double transmittanceIntegral(double L, double tauA, double tauB, double maxStep, double scale) {
    if (tauA == tauB) return tauA == 0.0 ? L : -std::expm1(-tauA * L) / tauA;
    if (const double cut = relevantLength(L, tauA, tauB, maxStep, scale); cut < L) {
        tauB = tauA + (tauB - tauA) * cut / L;
        L = cut;
    }
    double depth = 0.5 * L * (tauA + tauB);
    double n = std::ceil(std::max({1.0, L / maxStep, depth / kMaxDepthPerStep}));
    n = std::min(n, kMaxSubSteps);
    double h = L / n;
    double a = tauA * h;  // depth per sub-step from tauA, in sub-step units y = u/h
    double b = (tauB - tauA) / L * h * h;  // curvature of the depth in y
    // Node y = m + x_k: E_k = exp(-(a y + b y^2 / 2)). Stepping m -> m+1 multiplies E_k by
    // R_k = exp(-(a + b (y + 1/2))), and R_k by w = exp(-b): no exponential inside the loop.
    std::array<double, 5> e{};
    std::array<double, 5> r{};
    for (size_t k = 0; k < 5; ++k) {
        double x = kGlNode[k];
        e[k] = std::exp(-(a * x + 0.5 * b * x * x));
        r[k] = std::exp(-(a + b * (x + 0.5)));
    }
    double w = std::exp(-b);
    double sum = 0.0;
    auto steps = static_cast<int64_t>(n);
    for (int64_t m = 0; m < steps; ++m) {
        for (size_t k = 0; k < 5; ++k) {
            sum += kGlWeight[k] * e[k];
            e[k] *= r[k];
            r[k] *= w;
        }
        if (scale * e[0] < kNegligibleTransmittance) break;
    }
    return h * sum;
}

// phi(y) = int_0^1 z exp(-y z) dz for y >= 0: the first moment of the transmittance of a constant
// slab of optical depth y. The closed form (1 - e^-y (1 + y)) / y^2 cancels for small y, so there
// the series sum_n (-y)^n (n + 1) / (n + 2)! is used (20 terms: error < 1e-24 for y < 0.5).
double firstMoment(double y) {
    if (y < 0.5) {
        double p = 0.5;  // (-y)^n / (n + 2)!
        double sum = 0.0;
        for (int n = 0; n < 20; ++n) {
            sum += double(n + 1) * p;
            p *= -y / double(n + 3);
        }
        return sum;
    }
    return (-std::expm1(-y) - y * std::exp(-y)) / (y * y);
}

// The same rule's node weights times nodes, for the first moment.
constexpr std::array<double, 5> kGlWeightNode = {
    kGlWeight[0] * kGlNode[0], kGlWeight[1] * kGlNode[1], kGlWeight[2] * kGlNode[2],
    kGlWeight[3] * kGlNode[3], kGlWeight[4] * kGlNode[4]};

// G0 = int_0^L E(u) du and G1 = int_0^L u E(u) du, E = exp(-(tauA u + (tauB - tauA) u^2 / (2L))):
// the transmittance integral of transmittanceIntegral (G0 by the same operations, so bit for bit
// the same) and its first moment, from one pass of the same quadrature. In sub-step units y,
// G1 / h^2 = sum_m sum_k w_k E(m + x_k) (m + x_k) = sum_m m S_m + sum_{m,k} w_k x_k E, where
// S_m is step m's part of G0 / h, and sum_{m<M} m S_m = M P_M - sum_{j=1..M} P_j from the partial
// sums P_j of G0 / h, so the moment costs two additions and a multiplication per node.
struct Moments {
    double g0;
    double g1;
};
Moments transmittanceMoments(double L, double tauA, double tauB, double maxStep, double scale) {
    if (tauA == tauB) {
        double g0 = tauA == 0.0 ? L : -std::expm1(-tauA * L) / tauA;
        return {g0, L * L * firstMoment(tauA * L)};
    }
    if (const double cut = relevantLength(L, tauA, tauB, maxStep, scale); cut < L) {
        tauB = tauA + (tauB - tauA) * cut / L;
        L = cut;
    }
    double depth = 0.5 * L * (tauA + tauB);
    double n = std::ceil(std::max({1.0, L / maxStep, depth / kMaxDepthPerStep}));
    n = std::min(n, kMaxSubSteps);
    double h = L / n;
    double a = tauA * h;
    double b = (tauB - tauA) / L * h * h;
    std::array<double, 5> e{};
    std::array<double, 5> r{};
    for (size_t k = 0; k < 5; ++k) {
        double x = kGlNode[k];
        e[k] = std::exp(-(a * x + 0.5 * b * x * x));
        r[k] = std::exp(-(a + b * (x + 0.5)));
    }
    double w = std::exp(-b);
    double sum = 0.0;      // P_j
    double sumNode = 0.0;  // sum w_k x_k E
    double sumSums = 0.0;  // sum of P_1 .. P_j
    auto steps = static_cast<int64_t>(n);
    int64_t m = 0;
    while (m < steps) {
        for (size_t k = 0; k < 5; ++k) {
            sum += kGlWeight[k] * e[k];
            sumNode += kGlWeightNode[k] * e[k];
            e[k] *= r[k];
            r[k] *= w;
        }
        ++m;
        sumSums += sum;
        if (scale * e[0] < kNegligibleTransmittance) break;
    }
    return {h * sum, h * h * (double(m) * sum - sumSums + sumNode)};
}

// Integrates Eq. 12 and 13 over a linear segment, split where the scalar crosses transfer-function
// control points. On each piece tau and c are linear in t, so the optical depth is an exact
// quadratic, and integrating by parts, since c tau T = -d(c T)/dt + c' T with T = exp(-depth),
//   C_piece = c(t_a) T(t_a) - c(t_b) T(t_b) + c' int T dt,
// leaves only the scalar integral of T to quadrature, and none where c is constant.
class SegmentIntegrator {
public:
    explicit SegmentIntegrator(const TransferFunction& tf) {
        for (const TransferPoint& p : tf.points()) {
            m_s.push_back(p.s);
            m_v.emplace_back(p.color, p.tau);
        }
    }

    dvec4 integrate(double sFront, double sBack, double length, double maxStep) const {
        if (!(length > 0.0)) return dvec4(0.0);
        if (sFront == sBack) {
            dvec4 v = valueIn(intervalAt(sFront), sFront);
            double alpha = -std::expm1(-v.w * length);
            return {dvec3(v) * alpha, alpha};
        }
        State st{sFront, 0.0, 0.0, 1.0, dvec3(0.0)};
        walkPieces(sFront, sBack, length,
                   [&](double sigma, double t) { return piece(st, sigma, t, maxStep); });
        return {st.color, -std::expm1(-st.depth)};
    }

    // The same pieces, also accumulating the t-weighted integrals int t c tau T dt and
    // int t tau T dt, which divided by length are Cb and Ab (u = t / length); Cf = C - Cb and
    // Af = alpha - Ab. C is accumulated exactly as by integrate.
    WeightedSegment integrateWeighted(double sFront, double sBack, double length,
                                      double maxStep) const {
        if (!(length > 0.0)) return {dvec4(0.0), dvec4(0.0)};
        if (sFront == sBack) {
            // Constant slab: Ab = int_0^l tau e^(-tau t) t / l dt = y phi(y), y = tau l.
            dvec4 v = valueIn(intervalAt(sFront), sFront);
            double y = v.w * length;
            double alpha = -std::expm1(-y);
            double ab = y * firstMoment(y);
            double af = alpha - ab;
            return {dvec4(dvec3(v) * af, af), dvec4(dvec3(v) * ab, ab)};
        }
        WeightedState st{{sFront, 0.0, 0.0, 1.0, dvec3(0.0)}, dvec3(0.0), 0.0};
        walkPieces(sFront, sBack, length,
                   [&](double sigma, double t) { return pieceWeighted(st, sigma, t, maxStep); });
        double alpha = -std::expm1(-st.s.depth);
        dvec3 cb = st.colorT / length;
        double ab = st.alphaT / length;
        return {dvec4(st.s.color - cb, alpha - ab), dvec4(cb, ab)};
    }

private:
    // Calls piece(sigma, t) for each control point sigma the scalar crosses between sFront and
    // sBack (sFront != sBack), in order along the segment, then for sBack at t = length; stops
    // when piece returns false (the rest is negligible).
    template <class Piece>
    void walkPieces(double sFront, double sBack, double length, Piece&& piece) const {
        const double tPerS = length / (sBack - sFront);
        bool live = true;
        if (sFront < sBack) {
            auto it = std::upper_bound(m_s.begin(), m_s.end(), sFront);
            for (; live && it != m_s.end() && *it < sBack; ++it) live = piece(*it, (*it - sFront) * tPerS);
        } else {
            auto it = std::lower_bound(m_s.begin(), m_s.end(), sFront);
            while (live && it != m_s.begin() && *(it - 1) > sBack) {
                --it;
                live = piece(*it, (*it - sFront) * tPerS);
            }
        }
        if (live) piece(sBack, length);
    }

    struct State {
        double s;      // scalar at the start of the next piece
        double t;      // its distance from the segment front
        double depth;  // optical depth from the front to t
        double trans;  // exp(-depth)
        dvec3 color;   // C accumulated over [0, t]
    };

    // Adds the piece from st.s to sigma (at distance t); false once the rest is negligible.
    bool piece(State& st, double sigma, double t, double maxStep) const {
        double L = t - st.t;
        if (L > 0.0) {
            int i = intervalAt(0.5 * (st.s + sigma));
            dvec4 va = valueIn(i, st.s);
            dvec4 vb = valueIn(i, sigma);
            double depth = st.depth + 0.5 * L * (va.w + vb.w);
            double trans = std::exp(-depth);
            st.color += dvec3(va) * st.trans - dvec3(vb) * trans;
            dvec3 dc = dvec3(vb) - dvec3(va);
            if (dc != dvec3(0.0))
                st.color +=
                    dc / L * (st.trans * transmittanceIntegral(L, va.w, vb.w, maxStep, st.trans));
            st.depth = depth;
            st.trans = trans;
        }
        st.s = sigma;
        st.t = t;
        return st.trans >= kNegligibleTransmittance;
    }

    struct WeightedState {
        State s;        // as for integrate
        dvec3 colorT;   // int_0^t t' c tau T dt'
        double alphaT;  // int_0^t t' tau T dt'
    };

    // piece, plus the t-weighted integrals. By parts, with tau T = -dT/dt and c linear on it,
    //   int t tau T = t_a T_a - t_b T_b + int T,
    //   int t c tau T = t_a c_a T_a - t_b c_b T_b + int (c + t c') T,
    // c + t c' = c_a + c' t_a + 2 c' x (x = t - t_a), so the piece needs int T and, where c
    // varies, int x T: both from one quadrature pass.
    bool pieceWeighted(WeightedState& ws, double sigma, double t, double maxStep) const {
        State& st = ws.s;
        double L = t - st.t;
        if (L > 0.0) {
            int i = intervalAt(0.5 * (st.s + sigma));
            dvec4 va = valueIn(i, st.s);
            dvec4 vb = valueIn(i, sigma);
            double depth = st.depth + 0.5 * L * (va.w + vb.w);
            double trans = std::exp(-depth);
            st.color += dvec3(va) * st.trans - dvec3(vb) * trans;
            dvec3 dc = dvec3(vb) - dvec3(va);
            bool varies = dc != dvec3(0.0);
            Moments g = varies ? transmittanceMoments(L, va.w, vb.w, maxStep, st.trans)
                               : Moments{transmittanceIntegral(L, va.w, vb.w, maxStep, st.trans),
                                         0.0};
            if (varies) st.color += dc / L * (st.trans * g.g0);
            dvec3 slope = dc / L;
            ws.alphaT += st.t * st.trans - t * trans + st.trans * g.g0;
            ws.colorT += dvec3(va) * (st.t * st.trans) - dvec3(vb) * (t * trans) +
                         st.trans * ((dvec3(va) + slope * st.t) * g.g0 + 2.0 * slope * g.g1);
            st.depth = depth;
            st.trans = trans;
        }
        st.s = sigma;
        st.t = t;
        return st.trans >= kNegligibleTransmittance;
    }

    // Index i of the transfer-function interval [s_i, s_{i+1}) holding s; -1 below the first point.
    int intervalAt(double s) const {
        return int(std::upper_bound(m_s.begin(), m_s.end(), s) - m_s.begin()) - 1;
    }

    // (c, tau) of interval i's linear function at s; constant outside the control points.
    dvec4 valueIn(int i, double s) const {
        if (i < 0) return m_v.front();
        if (size_t(i) + 1 >= m_s.size()) return m_v.back();
        double f = (s - m_s[i]) / (m_s[i + 1] - m_s[i]);
        return m_v[i] + f * (m_v[i + 1] - m_v[i]);
    }

    std::vector<double> m_s;
    std::vector<dvec4> m_v;
};

}  // namespace

dvec4 integrateSegment(const TransferFunction& tf, double sFront, double sBack, double length,
                       double maxStep) {
    if (!(maxStep > 0.0)) fail("integrateSegment: maxStep = ", maxStep, " must be positive");
    return SegmentIntegrator(tf).integrate(sFront, sBack, length, maxStep);
}

WeightedSegment integrateSegmentWeighted(const TransferFunction& tf, double sFront, double sBack,
                                         double length, double maxStep) {
    if (!(maxStep > 0.0))
        fail("integrateSegmentWeighted: maxStep = ", maxStep, " must be positive");
    return SegmentIntegrator(tf).integrateWeighted(sFront, sBack, length, maxStep);
}

dvec4 shade(const WeightedSegment& w, const ShadeEnds& k) {
    dvec3 c = k.kdFront * dvec3(w.front) + k.kdBack * dvec3(w.back) +
              dvec3(k.ksFront * w.front.w + k.ksBack * w.back.w);
    return {c, w.front.w + w.back.w};
}

PreintTables buildPreintTables(const TransferFunction& tf, uint32_t size,
                               const std::vector<double>& lengths, double maxStep,
                               const std::function<void(double, double)>& progress,
                               bool weighted) {
    if (size < 2)
        fail("[integration] table_size = ", size,
             ": a preintegration table needs at least 2 nodes");
    if (lengths.empty()) fail("preintegration: no table lengths given; at least one is needed");
    for (size_t j = 0; j < lengths.size(); ++j) {
        if (!std::isfinite(lengths[j]) || lengths[j] <= 0.0)
            fail("preintegration: lengths[", j, "] = ", lengths[j], " must be a positive number");
        if (j > 0 && std::abs(lengths[j] - 0.5 * lengths[j - 1]) > 1e-12 * lengths[j - 1])
            fail("preintegration: lengths[", j, "] = ", lengths[j], " is not half of lengths[",
                 j - 1, "] = ", lengths[j - 1], "; each length must halve the previous");
    }
    if (!std::isfinite(maxStep) || maxStep <= 0.0)
        fail("preintegration: maxStep = ", maxStep, " must be a positive number");

    PreintTables tables;
    tables.size = size;
    tables.range = tf.range();
    tables.lengths = lengths;
    tables.weighted = weighted;
    tables.texels.resize(size_t(size) * size * lengths.size() * (weighted ? 2 : 1));

    std::vector<double> nodes(size);
    for (uint32_t k = 0; k < size; ++k)
        nodes[k] =
            tables.range.x + double(k) * (tables.range.y - tables.range.x) / double(size - 1);

    // A row is one (level, iBack): rows are handed out one at a time, so the longer (costlier)
    // levels do not leave a thread idle at the end.
    const SegmentIntegrator integrator(tf);
    const size_t rows = lengths.size() * size;
    std::atomic<size_t> next{0};
    std::atomic<size_t> done{0};
    std::atomic<bool> stop{false};
    auto work = [&](bool report) {
        for (size_t row; !stop && (row = next++) < rows;) {
            double l = lengths[row / size];
            double sBack = nodes[row % size];
            if (weighted) {
                vec4* out = &tables.texels[row * size * 2];
                for (uint32_t iF = 0; iF < size; ++iF) {
                    WeightedSegment w = integrator.integrateWeighted(nodes[iF], sBack, l, maxStep);
                    out[2 * iF] = vec4(w.front);
                    out[2 * iF + 1] = vec4(w.back);
                }
            } else {
                vec4* out = &tables.texels[row * size];
                for (uint32_t iF = 0; iF < size; ++iF)
                    out[iF] = vec4(integrator.integrate(nodes[iF], sBack, l, maxStep));
            }
            size_t d = ++done;
            if (report && progress) progress(double(d), double(rows));
        }
    };
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    threads = unsigned(std::min<size_t>(threads, rows));
    std::vector<std::thread> pool;
    for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work, false);
    // The calling thread works too and is the only one that calls progress.
    std::exception_ptr error;
    try {
        work(true);
    } catch (...) {
        error = std::current_exception();
        stop = true;
    }
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    if (progress) progress(double(rows), double(rows));
    return tables;
}

namespace {

/// The table cell of scalar s on one axis: its lower index i0 in [0, size - 2] and the fraction f
/// within it (bilinear lookups; preint.glsl's tableCell does the same).
void tableCell(double s, dvec2 range, uint32_t size, uint32_t& i0, double& f) {
    double u = (s - range.x) / (range.y - range.x);
    u = u > 0.0 ? (u < 1.0 ? u : 1.0) : 0.0;  // clamp; NaN goes to 0
    double x = u * double(size - 1);
    i0 = std::min(uint32_t(std::floor(x)), size - 2);
    f = x - double(i0);
}

}  // namespace

dvec4 PreintTables::lookup(uint32_t level, double sFront, double sBack) const {
    assert(level < levels() && size >= 2);
    auto axis = [&](double s, uint32_t& i0, double& f) { tableCell(s, range, size, i0, f); };
    uint32_t iF, iB;
    double fF, fB;
    axis(sFront, iF, fF);
    axis(sBack, iB, fB);
    return (1.0 - fF) * (1.0 - fB) * dvec4(texel(level, iF, iB)) +
           fF * (1.0 - fB) * dvec4(texel(level, iF + 1, iB)) +
           (1.0 - fF) * fB * dvec4(texel(level, iF, iB + 1)) +
           fF * fB * dvec4(texel(level, iF + 1, iB + 1));
}

dvec4 PreintTables::lookupLength(double sFront, double sBack, double r) const {
    if (r <= 0.0) return dvec4(0.0);
    if (r >= lengths[0] * (1.0 - 1e-4)) return lookup(0, sFront, sBack);
    // Greedy binary decomposition of r into l_1, l_2, ...: the scalar is linear along the
    // segment, so each part is again a linear segment, composed front to back (Eq. 14, 15).
    dvec4 acc(0.0);
    double pos = 0.0;
    double ds = sBack - sFront;
    uint32_t L = levels();
    for (uint32_t j = 1; j < L; ++j) {
        double lj = lengths[j];
        if (r - pos >= lj) {
            double a = pos / r;
            double b = (pos + lj) / r;
            acc = compose(acc, lookup(j, sFront + ds * a, sFront + ds * b));
            pos += lj;
        }
    }
    double rem = r - pos;
    if (rem > 0.0) {
        // Below the smallest length: the smallest table's entry over the same scalar range has the
        // same mean tau, so scaling its optical depth by k = rem / l_min (opacity correction)
        // is exact for alpha (Eq. 12); C is scaled with alpha, exact for constant colour.
        dvec4 p = lookup(L - 1, sFront + ds * (pos / r), sBack);
        double k = rem / lengths[L - 1];
        double alpha = 1.0 - std::pow(1.0 - p.w, k);
        dvec3 c = p.w > 1e-12 ? dvec3(p) * (alpha / p.w) : dvec3(p) * k;
        acc = compose(acc, dvec4(c, alpha));
    }
    return acc;
}

WeightedSegment PreintTables::lookupWeighted(uint32_t level, double sFront, double sBack) const {
    assert(weighted && level < levels() && size >= 2);
    auto axis = [&](double s, uint32_t& i0, double& f) { tableCell(s, range, size, i0, f); };
    uint32_t iF, iB;
    double fF, fB;
    axis(sFront, iF, fF);
    axis(sBack, iB, fB);
    auto part = [&](int p) {
        return (1.0 - fF) * (1.0 - fB) * dvec4(texelWeighted(level, iF, iB, p)) +
               fF * (1.0 - fB) * dvec4(texelWeighted(level, iF + 1, iB, p)) +
               (1.0 - fF) * fB * dvec4(texelWeighted(level, iF, iB + 1, p)) +
               fF * fB * dvec4(texelWeighted(level, iF + 1, iB + 1, p));
    };
    return {part(0), part(1)};
}

dvec4 PreintTables::lookupLengthShaded(double sFront, double sBack, double r,
                                       const ShadeEnds& k) const {
    if (r <= 0.0) return dvec4(0.0);
    if (r >= lengths[0] * (1.0 - 1e-4)) return shade(lookupWeighted(0, sFront, sBack), k);
    // A piece from fraction a to b of the segment: k is linear along the segment, so linear
    // along the piece between its values at a and b, which is what the piece's table assumes.
    auto ends = [&](double a, double b) {
        return ShadeEnds{(1.0 - a) * k.kdFront + a * k.kdBack,
                         (1.0 - b) * k.kdFront + b * k.kdBack,
                         (1.0 - a) * k.ksFront + a * k.ksBack,
                         (1.0 - b) * k.ksFront + b * k.ksBack};
    };
    dvec4 acc(0.0);
    double pos = 0.0;
    double ds = sBack - sFront;
    uint32_t L = levels();
    for (uint32_t j = 1; j < L; ++j) {
        double lj = lengths[j];
        if (r - pos >= lj) {
            double a = pos / r;
            double b = (pos + lj) / r;
            WeightedSegment w = lookupWeighted(j, sFront + ds * a, sFront + ds * b);
            acc = compose(acc, shade(w, ends(a, b)));
            pos += lj;
        }
    }
    double rem = r - pos;
    if (rem > 0.0) {
        // lookupLength's opacity correction, one factor for all four integrals: exact for alpha
        // and for constant k, but the front/back split of a shorter segment is not that of the
        // l_min one (for a constant slab Ab / alpha ~ 1/2 - tau l / 12), so with k varying along
        // the segment C errs by up to ~ |k_B - k_F| alpha' tau l_min / 12.
        double a = pos / r;
        WeightedSegment p = lookupWeighted(L - 1, sFront + ds * a, sBack);
        double alpha = p.front.w + p.back.w;
        double kk = rem / lengths[L - 1];
        double corrected = 1.0 - std::pow(1.0 - alpha, kk);
        double scale = alpha > 1e-12 ? corrected / alpha : kk;
        p.front *= scale;
        p.back *= scale;
        acc = compose(acc, shade(p, ends(a, 1.0)));
    }
    return acc;
}

std::vector<double> adaptiveLengths(double lMax, double lMin) {
    if (!(lMax > 0.0) || !(lMin > 0.0) || lMin > lMax)
        fail("adaptive lengths: need 0 < l_min <= l_max, got l_min = ", lMin, ", l_max = ", lMax);
    std::vector<double> lengths{lMax};
    // The relative slack keeps l_max / l_min = 2^k exact ratios at k + 1 levels despite rounding.
    while (lengths.back() * 0.5 >= lMin * (1.0 - 1e-9)) lengths.push_back(lengths.back() * 0.5);
    return lengths;
}

std::vector<double> standardLengths(double step) {
    if (!std::isfinite(step) || step <= 0.0)
        fail("[integration] step = ", step, " must be a positive number");
    std::vector<double> lengths;
    for (int j = 0; j < kClipLevels; ++j) lengths.push_back(std::ldexp(step, -j));
    return lengths;
}

std::vector<double> tableLengths(const IntegrationParams& integration) {
    if (integration.scheme == Scheme::Adaptive)
        return adaptiveLengths(integration.lMax, integration.lMin);
    return standardLengths(integration.standardStep());
}

}  // namespace vmls
