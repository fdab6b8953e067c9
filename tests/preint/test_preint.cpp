// Tests of the transfer function, segment preintegration (Eq. 12, 13) against brute-force
// quadrature, the preintegration tables and their lookups for table and clipped lengths.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <thread>

#include "core/error.h"
#include "preint/preint_table.h"
#include "preint/transfer_function.h"

namespace vmls {
namespace {

// An isosurface-like transfer function: a narrow spike (tau 20, 0.04 wide in s) on a faint
// background, with colour changing at every point.
TransferFunction spikeTf() {
    return TransferFunction({{0.0, {0.1, 0.2, 0.9}, 0.0},
                             {0.48, {0.2, 0.6, 0.3}, 0.3},
                             {0.5, {1.0, 0.9, 0.2}, 20.0},
                             {0.52, {0.9, 0.3, 0.1}, 0.2},
                             {1.0, {0.6, 0.6, 0.6}, 1.5}},
                            {0.0, 1.0});
}

// Brute force for Eq. 12 and 13, independent of the library's piece splitting: composite Simpson
// on c tau T over n uniform steps, the optical depth accumulated step by step with Simpson (exact
// for linear tau) and its half-step value with the quadratic-exact (5, 8, -1)/24 rule. Error
// O(h^2 |jump of d(c tau T)/dt|) at transfer-function kinks, O(h^4) elsewhere.
dvec4 bruteForce(const TransferFunction& tf, double sf, double sb, double l, int n) {
    auto at = [&](double t) { return tf.eval(sf + (sb - sf) * t / l); };
    double h = l / n;
    double depth = 0.0;
    dvec3 color(0.0);
    dvec4 v0 = at(0.0);
    dvec3 f0 = dvec3(v0) * v0.w;
    for (int i = 0; i < n; ++i) {
        dvec4 vm = at((i + 0.5) * h);
        dvec4 v1 = at((i + 1) * h);
        double dm = depth + h * (5.0 * v0.w + 8.0 * vm.w - v1.w) / 24.0;
        double d1 = depth + h * (v0.w + 4.0 * vm.w + v1.w) / 6.0;
        dvec3 fm = dvec3(vm) * (vm.w * std::exp(-dm));
        dvec3 f1 = dvec3(v1) * (v1.w * std::exp(-d1));
        color += h / 6.0 * (f0 + 4.0 * fm + f1);
        depth = d1;
        v0 = v1;
        f0 = f1;
    }
    return {color, 1.0 - std::exp(-depth)};
}

double maxAbsDiff(const dvec4& a, const dvec4& b) {
    dvec4 d = glm::abs(a - b);
    return std::max({d.x, d.y, d.z, d.w});
}

std::string str(const dvec4& v) { return cat("(", v.x, ", ", v.y, ", ", v.z, ", ", v.w, ")"); }

// Runs f(i) for i in [0, n) on all cores (the brute-force references are the slow part).
template <class F>
void parallelFor(size_t n, F f) {
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
            for (size_t i = t; i < n; i += threads) f(i);
        });
    for (std::thread& t : pool) t.join();
}

// Expects `call` to throw Error with `part` in the message.
template <class F>
void expectError(F call, const std::string& part) {
    try {
        call();
        ADD_FAILURE() << "no Error thrown; expected one mentioning \"" << part << "\"";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
            << "message \"" << e.what() << "\" does not mention \"" << part << "\"";
    }
}

TEST(TransferFunction, EvalInterpolatesAndClamps) {
    TransferFunction tf({{0.2, {1.0, 0.0, 0.0}, 1.0},
                         {0.6, {0.0, 1.0, 0.0}, 3.0},
                         {0.6, {0.0, 0.0, 1.0}, 5.0},
                         {1.0, {0.0, 0.0, 0.0}, 0.0}},
                        {0.0, 1.0});
    EXPECT_LT(maxAbsDiff(tf.eval(-5.0), {1, 0, 0, 1}), 1e-15);
    EXPECT_LT(maxAbsDiff(tf.eval(0.2), {1, 0, 0, 1}), 1e-15);
    EXPECT_LT(maxAbsDiff(tf.eval(0.3), {0.75, 0.25, 0, 1.5}), 1e-15);
    EXPECT_LT(maxAbsDiff(tf.eval(0.6), {0, 0, 1, 5}), 1e-15) << "a step takes the value above it";
    EXPECT_LT(maxAbsDiff(tf.eval(0.8), {0, 0, 0.5, 2.5}), 1e-15);
    EXPECT_LT(maxAbsDiff(tf.eval(7.0), {0, 0, 0, 0}), 1e-15);

    TransferFunction ramp({}, {2.0, 4.0});
    ASSERT_EQ(ramp.points().size(), 2u);
    EXPECT_LT(maxAbsDiff(ramp.eval(2.0), {1, 1, 1, 0}), 1e-15);
    EXPECT_LT(maxAbsDiff(ramp.eval(3.0), {1, 1, 1, 0.5}), 1e-15);
    EXPECT_LT(maxAbsDiff(ramp.eval(4.0), {1, 1, 1, 1}), 1e-15);
}

TEST(TransferFunction, RejectsBadInput) {
    const double nan = std::nan("");
    auto make = [](std::vector<TransferPoint> p, dvec2 range) { TransferFunction tf(p, range); };
    expectError([&] { make({{0.4, {}, 1}, {0.5, {}, 1}, {0.2, {}, 1}}, {0, 1}); },
                "point 3 has s = 0.2 below point 2's s = 0.5; s must ascend");
    expectError([&] { make({{0.4, {}, 1}, {0.5, {}, -1}}, {0, 1}); }, "point 2 has tau = -1");
    expectError([&] { make({{nan, {}, 1}}, {0, 1}); }, "point 1 has s = nan");
    expectError([&] { make({{0.1, {}, nan}}, {0, 1}); }, "point 1 has tau = nan");
    expectError([&] { make({{0.1, {nan, 0, 0}, 1}}, {0, 1}); }, "point 1 has colour");
    expectError([&] { make({{0.5, {}, 1}, {0.5, {}, 1}, {0.5, {}, 1}}, {0, 1}); },
                "equal s is allowed only for a step");
    expectError([&] { make({}, {1.0, 1.0}); }, "[transfer] range: lo = 1 must be below hi = 1");
    expectError([&] { make({}, {2.0, 1.0}); }, "[transfer] range");
    expectError([&] { make({}, {0.0, nan}); }, "[transfer] range");
}

TEST(IntegrateSegment, MatchesBruteForce) {
    TransferFunction tf = spikeTf();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::vector<dvec3> cases;  // (sf, sb, l)
    for (int i = 0; i < 120; ++i)
        cases.push_back({uni(rng) * 1.2 - 0.1, uni(rng) * 1.2 - 0.1, uni(rng)});
    for (int i = 0; i < 60; ++i)  // ends near the spike, both directions
        cases.push_back({0.44 + 0.12 * uni(rng), 0.44 + 0.12 * uni(rng), 0.01 + 2.0 * uni(rng)});
    cases.push_back({0.0, 1.0, 0.5});
    cases.push_back({1.0, 0.0, 0.5});
    cases.push_back({0.5, 0.5, 0.3});
    cases.push_back({0.49, 0.51, 4.0});
    cases.push_back({0.3, 0.9, 1e-3});
    std::vector<double> err(cases.size());
    parallelFor(cases.size(), [&](size_t i) {
        dvec3 c = cases[i];
        err[i] = maxAbsDiff(integrateSegment(tf, c.x, c.y, c.z, 0.01),
                            bruteForce(tf, c.x, c.y, c.z, 200000));
    });
    size_t worst = size_t(std::max_element(err.begin(), err.end()) - err.begin());
    std::printf("integrateSegment vs brute force: max abs error %.3g over %zu segments\n",
                err[worst], cases.size());
    EXPECT_LE(err[worst], 1e-6) << "at sf, sb, l = " << cases[worst].x << ", " << cases[worst].y
                                << ", " << cases[worst].z;
}

TEST(IntegrateSegment, StepTransferFunctionIsExact) {
    // Constant (c_a, tau_a) below s = 0.5 and (c_b, tau_b) above: the segment is two slabs.
    dvec3 ca(0.2, 0.4, 0.6), cb(0.9, 0.5, 0.1);
    double ta = 1.5, tb = 7.0;
    TransferFunction tf({{0.5, ca, ta}, {0.5, cb, tb}}, {0.0, 1.0});
    double sf = 0.2, sb = 0.9, l = 0.8;
    double t1 = l * (0.5 - sf) / (sb - sf), t2 = l - t1;
    double alpha = 1.0 - std::exp(-ta * t1 - tb * t2);
    dvec3 c =
        ca * (1.0 - std::exp(-ta * t1)) + std::exp(-ta * t1) * cb * (1.0 - std::exp(-tb * t2));
    EXPECT_LT(maxAbsDiff(integrateSegment(tf, sf, sb, l, 0.01), {c, alpha}), 1e-13);
    // Backwards through the step: first cb over t2' then ca.
    double u1 = l * (sb - 0.5) / (sb - sf), u2 = l - u1;
    dvec3 cBack =
        cb * (1.0 - std::exp(-tb * u1)) + std::exp(-tb * u1) * ca * (1.0 - std::exp(-ta * u2));
    EXPECT_LT(maxAbsDiff(integrateSegment(tf, sb, sf, l, 0.01),
                         {cBack, 1.0 - std::exp(-tb * u1 - ta * u2)}),
              1e-13);
}

TEST(IntegrateSegment, ZeroLengthAndConstantScalar) {
    TransferFunction tf = spikeTf();
    EXPECT_EQ(integrateSegment(tf, 0.1, 0.7, 0.0, 0.01), dvec4(0.0));
    dvec4 v = tf.eval(0.49);
    double a = 1.0 - std::exp(-v.w * 0.37);
    EXPECT_LT(maxAbsDiff(integrateSegment(tf, 0.49, 0.49, 0.37, 0.01), {dvec3(v) * a, a}), 1e-15);
    expectError([&] { integrateSegment(tf, 0.1, 0.2, 0.5, 0.0); }, "maxStep");
}

// Every entry of `levels` levels (all of them for a full check) vs brute force at the nodes.
void checkTableAgainstQuadrature(const PreintTables& t, const TransferFunction& tf,
                                 size_t samplesPerLevel) {
    double step = (t.range.y - t.range.x) / (t.size - 1);
    std::mt19937 rng(11);
    std::uniform_int_distribution<uint32_t> node(0, t.size - 1);
    for (uint32_t j = 0; j < t.levels(); ++j) {
        std::vector<std::pair<uint32_t, uint32_t>> entries;
        if (samplesPerLevel == 0) {
            for (uint32_t b = 0; b < t.size; ++b)
                for (uint32_t f = 0; f < t.size; ++f) entries.emplace_back(f, b);
        } else {
            for (size_t i = 0; i < samplesPerLevel; ++i) entries.emplace_back(node(rng), node(rng));
        }
        std::vector<double> err(entries.size());
        parallelFor(entries.size(), [&](size_t i) {
            auto [f, b] = entries[i];
            dvec4 ref =
                bruteForce(tf, t.range.x + f * step, t.range.x + b * step, t.lengths[j], 4000);
            err[i] = maxAbsDiff(dvec4(t.texel(j, f, b)), ref);
        });
        size_t w = size_t(std::max_element(err.begin(), err.end()) - err.begin());
        std::printf("table %u^2 level %u (l = %g): max abs error %.3g over %zu entries\n", t.size,
                    j, t.lengths[j], err[w], entries.size());
        EXPECT_LE(err[w], 1e-4) << "level " << j << " at iFront " << entries[w].first << ", iBack "
                                << entries[w].second;
    }
}

TEST(PreintTables, EveryEntryOf64TableMatchesQuadrature) {
    TransferFunction tf = spikeTf();
    std::vector<double> lengths = standardLengths(0.5);
    PreintTables t = buildPreintTables(tf, 64, lengths, lengths.back() / 4.0);
    ASSERT_EQ(t.texels.size(), size_t(64) * 64 * kClipLevels);
    checkTableAgainstQuadrature(t, tf, 0);
}

TEST(PreintTables, Sampled512TableMatchesQuadrature) {
    TransferFunction tf = spikeTf();
    std::vector<double> lengths = standardLengths(0.5);
    double calls = 0.0, last = 0.0;
    auto t0 = std::chrono::steady_clock::now();
    PreintTables t =
        buildPreintTables(tf, 512, lengths, lengths.back() / 4.0, [&](double done, double total) {
            ++calls;
            EXPECT_GE(done, last);
            last = done / total;
        });
    double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("built 512^2 x %d tables in %.0f ms\n", kClipLevels, ms);
    EXPECT_GT(calls, 0.0);
    EXPECT_EQ(last, 1.0);
    checkTableAgainstQuadrature(t, tf, 2000);
}

TEST(PreintTables, LookupIsBilinearAndClamped) {
    TransferFunction tf = spikeTf();
    PreintTables t = buildPreintTables(tf, 16, {0.5}, 0.01);
    double step = 1.0 / 15.0;
    EXPECT_EQ(t.lookup(0, 3 * step, 7 * step), dvec4(t.texel(0, 3, 7)));
    dvec4 mid = 0.25 * (dvec4(t.texel(0, 3, 7)) + dvec4(t.texel(0, 4, 7)) +
                        dvec4(t.texel(0, 3, 8)) + dvec4(t.texel(0, 4, 8)));
    EXPECT_LT(maxAbsDiff(t.lookup(0, 3.5 * step, 7.5 * step), mid), 1e-12);
    EXPECT_EQ(t.lookup(0, -3.0, 9.0), dvec4(t.texel(0, 0, 15)));
    EXPECT_EQ(t.lookup(0, 1.0, 1.0), dvec4(t.texel(0, 15, 15)));
}

// lookupLength returns the full-length entry for r >= l_0 (1 - 1e-4), so there the optical depth
// is off by up to tau (l_0 - r): the part of the error that is the snap, not the tables.
double snapDepth(const PreintTables& t, double r, double tauMax) {
    return r >= t.lengths[0] * (1.0 - 1e-4) ? tauMax * (t.lengths[0] - r) : 0.0;
}

TEST(PreintTables, ConstantSlab) {
    TransferFunction tf({{0.0, {1.0, 0.5, 0.2}, 0.0}, {1.0, {0.2, 0.5, 1.0}, 8.0}}, {0.0, 1.0});
    std::vector<double> lengths = standardLengths(0.5);
    const uint32_t n = 65;
    PreintTables t = buildPreintTables(tf, n, lengths, lengths.back() / 4.0);
    double worstTable = 0.0, worstClip = 0.0, worstChain = 0.0;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    for (uint32_t k = 0; k < n; k += 4) {
        double s = double(k) / (n - 1);
        dvec4 v = tf.eval(s);
        auto slab = [&](double r) {
            double a = -std::expm1(-v.w * r);
            return dvec4(dvec3(v) * a, a);
        };
        for (uint32_t j = 0; j < t.levels(); ++j)
            worstTable =
                std::max(worstTable, maxAbsDiff(dvec4(t.texel(j, k, k)), slab(lengths[j])));
        // Clipped lengths: below the smallest level, between levels, at levels, just under l_0
        // (outside the snap band, then inside it with the snap's own error allowed for).
        std::vector<double> rs = {
            1e-6,   1e-3,   lengths[6] * 0.5,   lengths[6],         lengths[6] * 1.5,   0.1, 0.25,
            0.3333, 0.4999, 0.5 * (1.0 - 2e-4), 0.5 * (1.0 - 1e-5), 0.5 * (1.0 - 1e-9), 0.5};
        for (int i = 0; i < 40; ++i) rs.push_back(0.5 * uni(rng));
        for (double r : rs) {
            dvec4 got = t.lookupLength(s, s, r);
            double err = maxAbsDiff(got, slab(r));
            double snap = snapDepth(t, r, v.w);
            if (snap == 0.0) worstClip = std::max(worstClip, err);
            EXPECT_LE(err, 1e-6 + snap)
                << "s = " << s << ", r = " << r << ": " << str(got) << " vs " << str(slab(r));
            EXPECT_NEAR(1.0 - got.w, std::exp(-v.w * r), 1e-6 + snap)
                << "s = " << s << ", r = " << r;
        }
        // A chain of clipped intervals composed front to back (Eq. 14, 15) is one slab.
        dvec4 acc(0.0);
        double total = 0.0;
        for (int i = 0; i < 12; ++i) {
            double r = 0.5 * (1.0 - 1e-4) * uni(rng);
            acc = compose(acc, t.lookupLength(s, s, r));
            total += r;
        }
        double err = maxAbsDiff(acc, slab(total));
        worstChain = std::max(worstChain, err);
        EXPECT_LE(err, 1e-6) << "s = " << s << ", chain of length " << total;
    }
    std::printf("constant slab: max abs error table %.3g, lookupLength %.3g, chain %.3g\n",
                worstTable, worstClip, worstChain);
    EXPECT_LE(worstTable, 1e-6);

    // One level: every r < l_0 goes through the remainder rule with that single table.
    PreintTables one = buildPreintTables(tf, n, {0.5}, 0.01);
    for (double r : {1e-4, 0.01, 0.2, 0.4}) {
        double s = 0.75, tau = tf.eval(s).w;
        EXPECT_NEAR(1.0 - one.lookupLength(s, s, r).w, std::exp(-tau * r), 1e-6) << "r = " << r;
    }
}

// Largest |second difference| / h^2 of a table level along front and along back: an estimate of
// max |d2/dsf2| and max |d2/dsb2| over all four channels.
dvec2 secondDerivatives(const PreintTables& t, uint32_t j) {
    double h = (t.range.y - t.range.x) / (t.size - 1);
    dvec2 m(0.0);
    for (uint32_t b = 0; b < t.size; ++b)
        for (uint32_t f = 1; f + 1 < t.size; ++f) {
            auto d = [&](uint32_t f0, uint32_t b0) { return dvec4(t.texel(j, f0, b0)); };
            m.x = std::max(m.x, maxAbsDiff(d(f - 1, b) + d(f + 1, b), 2.0 * d(f, b)) / (h * h));
            m.y = std::max(m.y, maxAbsDiff(d(b, f - 1) + d(b, f + 1), 2.0 * d(b, f)) / (h * h));
        }
    return m;
}

TEST(PreintTables, LookupLengthMatchesLinearSegment) {
    // Smooth transfer function: tau and c linear over the whole range, so C and alpha are smooth
    // in (sFront, sBack) and the composition of a linear segment's parts (Eq. 14, 15) is exact.
    TransferFunction tf({{0.0, {0.9, 0.3, 0.1}, 0.5}, {1.0, {0.1, 0.6, 1.0}, 4.0}}, {0.0, 1.0});
    const double tauMax = 4.0, colourSpread = 0.9;
    std::vector<double> lengths = standardLengths(0.5);
    const uint32_t n = 128;
    PreintTables t = buildPreintTables(tf, n, lengths, lengths.back() / 4.0);
    // Bilinear interpolation errs by at most h^2/8 (|d2/dsf2| + |d2/dsb2|) per lookup; a lookup
    // composed behind others is weighted by a transmittance <= 1, so errors add at most. Float
    // texels add ~6e-8 per lookup, the second-difference estimate gets a factor 1.5 of slack.
    double h = 1.0 / (n - 1);
    double bilinear = 0.0;
    for (uint32_t j = 0; j < t.levels(); ++j) {
        dvec2 m2 = secondDerivatives(t, j);
        bilinear += 1.5 * h * h / 8.0 * (m2.x + m2.y);
    }
    const double tolExact = bilinear + 8 * 1e-7;
    // A remainder r' < l_min reuses the l_min entry of the same scalar range with opacity
    // correction: exact for alpha, but C/alpha of a segment of length L over a fixed scalar range
    // drifts with L by at most L tauMax colourSpread / 2 (first order in L), so C errs by at most
    // alpha' l_min tauMax colourSpread / 2 <= (tauMax l_min)^2 colourSpread / 2.
    const double tolRemainder = 0.5 * std::pow(tauMax * lengths.back(), 2) * colourSpread;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    double worstExact = 0.0, worstAny = 0.0;
    for (int i = 0; i < 4000; ++i) {
        double sf = uni(rng), sb = uni(rng);
        // Half the cases: r a multiple of l_min, so it splits into table lengths exactly.
        bool exact = i % 2 == 0;
        double r = exact ? lengths.back() * double(1 + i % 64) : 0.5 * uni(rng);
        if (i % 10 == 1) r = lengths.back() * uni(rng);
        dvec4 want = integrateSegment(tf, sf, sb, r, 1e-3);
        dvec4 got = t.lookupLength(sf, sb, r);
        double err = maxAbsDiff(got, want);
        double tol = tolExact + (exact ? 0.0 : tolRemainder) + snapDepth(t, r, tauMax);
        (exact ? worstExact : worstAny) = std::max(exact ? worstExact : worstAny, err);
        EXPECT_LE(err, tol) << "sf, sb, r = " << sf << ", " << sb << ", " << r << ": " << str(got)
                            << " vs " << str(want);
        if (err > tol) break;
    }
    std::printf(
        "lookupLength vs integrateSegment: max abs error %.3g for r = m l_min (tolerance "
        "%.3g), %.3g for any r (tolerance %.3g)\n",
        worstExact, tolExact, worstAny, tolExact + tolRemainder);
}

TEST(PreintTables, RejectsBadInput) {
    TransferFunction tf = spikeTf();
    std::vector<double> good = standardLengths(0.5);
    expectError([&] { buildPreintTables(tf, 1, good, 0.01); }, "table_size = 1");
    expectError([&] { buildPreintTables(tf, 8, {}, 0.01); }, "no table lengths");
    expectError([&] { buildPreintTables(tf, 8, {0.5, 0.25, 0.1}, 0.01); },
                "lengths[2] = 0.1 is not half of lengths[1] = 0.25");
    expectError([&] { buildPreintTables(tf, 8, {0.5, -0.25}, 0.01); },
                "lengths[1] = -0.25 must be");
    expectError([&] { buildPreintTables(tf, 8, {0.0}, 0.01); }, "lengths[0] = 0 must be");
    expectError([&] { buildPreintTables(tf, 8, good, 0.0); }, "maxStep = 0");
    expectError([&] { standardLengths(-1.0); }, "step = -1");
    EXPECT_NO_THROW(buildPreintTables(tf, 2, {0.5, 0.25 * (1.0 + 1e-13)}, 0.01));
}

}  // namespace
}  // namespace vmls
