// Tests of the transfer function, segment preintegration (Eq. 12, 13) against brute-force
// quadrature, the preintegration tables and their lookups for table and clipped lengths, and the
// same for the front- and back-weighted integrals of preintegrated lighting and shaded lookups.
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
#include "support/error_measure.h"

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

using testing::maxAbsDiff;
using testing::worstIndex;
using testing::worstOf;
using testing::WorstError;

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
    size_t worst = worstIndex(err);
    std::printf("integrateSegment vs brute force: max abs error %.3g over %zu segments\n",
                err[worst], cases.size());
    EXPECT_LE(err[worst], 1e-6) << "at sf, sb, l = " << cases[worst].x << ", " << cases[worst].y
                                << ", " << cases[worst].z;
}

// An opaque isosurface: a peak of extinction tau between faint neighbours (as mergeIsoPeaks
// makes them), for the tests of very large tau.
TransferFunction peakTf(double tau) {
    return TransferFunction({{0.0, {0.1, 0.2, 0.9}, 0.0},
                             {0.49, {0.2, 0.6, 0.3}, 0.5},
                             {0.5, {1.0, 0.9, 0.2}, tau},
                             {0.51, {0.9, 0.3, 0.1}, 0.5},
                             {1.0, {0.6, 0.6, 0.6}, 1.0}},
                            {0.0, 1.0});
}

// Pieces too deep for uniform sub-steps are cut where their transmittance is negligible: at tau
// = 1e5 (where the uncut quadrature still finishes) the cut integral matches brute force in both
// directions and weighted, and an entry that crosses the peak is opaque.
TEST(IntegrateSegment, OpaquePeakMatchesBruteForce) {
    const TransferFunction tf = peakTf(1e5);
    const std::vector<dvec3> cases = {{0.3, 0.7, 1.0}, {0.7, 0.3, 1.0}, {0.45, 0.5, 0.2},
                                      {0.499, 0.52, 0.05}, {0.0, 1.0, 2.0}};
    std::vector<double> err(cases.size());
    parallelFor(cases.size(), [&](size_t i) {
        const dvec3 c = cases[i];
        const dvec4 got = integrateSegment(tf, c.x, c.y, c.z, 0.01);
        const WeightedSegment w = integrateSegmentWeighted(tf, c.x, c.y, c.z, 0.01);
        // Fine enough for an optical depth of ~2e3 over the peak's flank: 0.01 per step.
        const dvec4 want = bruteForce(tf, c.x, c.y, c.z, 4000000);
        err[i] = std::max(maxAbsDiff(got, want), maxAbsDiff(w.front + w.back, want));
        EXPECT_GE(got.w, 1.0 - 1e-12) << "case " << i;
    });
    const size_t worst = worstIndex(err);
    std::printf("opaque peak (tau 1e5): max abs error %.3g against brute force\n", err[worst]);
    EXPECT_LE(err[worst], 1e-6) << "case " << worst;
}

// tau = 1e12 (and 2^32 - 1, which a mutated scene file gave): the tables of a 16-node scene table
// build (they took minutes to hours when sub-steps grew with the optical depth), every entry is
// finite, an entry through the peak is opaque with a colour from the transfer function's, and a
// slab of constant tau 1e12 is exactly its colour (the analytic opaque slab).
TEST(PreintTables, HugeTauBuildsAndIsOpaque) {
    for (double tau : {4294967295.0, 1e12}) {
        const TransferFunction tf = peakTf(tau);
        const std::vector<double> lengths = standardLengths(2.0);
        for (bool weighted : {false, true}) {
            PreintTables t = buildPreintTables(tf, 16, lengths, lengths.back() / 4.0, nullptr,
                                               weighted);
            for (size_t i = 0; i < t.texels.size(); ++i) {
                const vec4 v = t.texels[i];
                ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) &&
                            std::isfinite(v.w))
                    << "tau " << tau << " texel " << i;
            }
            // Node 7 is below the peak, node 8 above it (s = 7/15, 8/15), at every length.
            for (uint32_t j = 0; j < t.levels(); ++j) {
                const float alpha = weighted ? t.texelWeighted(j, 7, 8, 0).w +
                                                   t.texelWeighted(j, 7, 8, 1).w
                                             : t.texel(j, 7, 8).w;
                EXPECT_GE(alpha, 1.0f - 1e-6f) << "tau " << tau << " level " << j;
            }
        }
        const dvec4 through = integrateSegment(tf, 0.45, 0.55, 1.0, 0.01);
        EXPECT_GE(through.w, 1.0 - 1e-12);
        for (int c = 0; c < 3; ++c) EXPECT_TRUE(through[c] >= 0.1 && through[c] <= 1.0) << c;
        const TransferFunction slab({{0.0, {0.3, 0.6, 0.9}, tau}, {1.0, {0.3, 0.6, 0.9}, tau}},
                                    {0.0, 1.0});
        const dvec4 v = integrateSegment(slab, 0.2, 0.8, 0.5, 0.01);
        EXPECT_LE(maxAbsDiff(v, dvec4(0.3, 0.6, 0.9, 1.0)), 1e-12) << "tau " << tau;
    }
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
        size_t w = worstIndex(err);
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
    WorstError worstTable, worstClip, worstChain;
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
            worstTable.add(maxAbsDiff(dvec4(t.texel(j, k, k)), slab(lengths[j])));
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
            if (snap == 0.0) worstClip.add(err);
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
        worstChain.add(err);
        EXPECT_LE(err, 1e-6) << "s = " << s << ", chain of length " << total;
    }
    std::printf("constant slab: max abs error table %.3g, lookupLength %.3g, chain %.3g\n",
                worstTable.value(), worstClip.value(), worstChain.value());
    EXPECT_LE(worstTable.value(), 1e-6);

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
    WorstError alongFront, alongBack;
    for (uint32_t b = 0; b < t.size; ++b)
        for (uint32_t f = 1; f + 1 < t.size; ++f) {
            auto d = [&](uint32_t f0, uint32_t b0) { return dvec4(t.texel(j, f0, b0)); };
            alongFront.add(maxAbsDiff(d(f - 1, b) + d(f + 1, b), 2.0 * d(f, b)) / (h * h));
            alongBack.add(maxAbsDiff(d(b, f - 1) + d(b, f + 1), 2.0 * d(b, f)) / (h * h));
        }
    return {alongFront.value(), alongBack.value()};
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
    WorstError worstExact, worstAny;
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
        (exact ? worstExact : worstAny).add(err);
        EXPECT_LE(err, tol) << "sf, sb, r = " << sf << ", " << sb << ", " << r << ": " << str(got)
                            << " vs " << str(want);
        if (!(err <= tol)) break;
    }
    std::printf(
        "lookupLength vs integrateSegment: max abs error %.3g for r = m l_min (tolerance "
        "%.3g), %.3g for any r (tolerance %.3g)\n",
        worstExact.value(), tolExact, worstAny.value(), tolExact + tolRemainder);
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


// Brute force for the weighted integrals (preintegrated lighting), as bruteForce: composite
// Simpson on (c tau T, tau T) times (1 - u) and u, u = t / l.
WeightedSegment bruteForceWeighted(const TransferFunction& tf, double sf, double sb, double l,
                                   int n) {
    auto at = [&](double t) { return tf.eval(sf + (sb - sf) * t / l); };
    double h = l / n;
    double depth = 0.0;
    WeightedSegment w{dvec4(0.0), dvec4(0.0)};
    auto integrand = [](const dvec4& v, double d) {
        return dvec4(dvec3(v), 1.0) * (v.w * std::exp(-d));
    };
    dvec4 f0 = integrand(at(0.0), 0.0);
    dvec4 v0 = at(0.0);
    for (int i = 0; i < n; ++i) {
        double t0 = i * h, tm = (i + 0.5) * h, t1 = (i + 1) * h;
        dvec4 vm = at(tm);
        dvec4 v1 = at(t1);
        double dm = depth + h * (5.0 * v0.w + 8.0 * vm.w - v1.w) / 24.0;
        double d1 = depth + h * (v0.w + 4.0 * vm.w + v1.w) / 6.0;
        dvec4 fm = integrand(vm, dm);
        dvec4 f1 = integrand(v1, d1);
        w.front +=
            h / 6.0 * (f0 * (1.0 - t0 / l) + 4.0 * fm * (1.0 - tm / l) + f1 * (1.0 - t1 / l));
        w.back += h / 6.0 * (f0 * (t0 / l) + 4.0 * fm * (tm / l) + f1 * (t1 / l));
        depth = d1;
        v0 = v1;
        f0 = f1;
    }
    return w;
}

double maxAbsDiff(const WeightedSegment& a, const WeightedSegment& b) {
    return worstOf({maxAbsDiff(a.front, b.front), maxAbsDiff(a.back, b.back)});
}

// The segments of IntegrateSegment.MatchesBruteForce: random, near the spike, and special ones.
std::vector<dvec3> segmentCases(int random, int nearSpike) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::vector<dvec3> cases;  // (sf, sb, l)
    for (int i = 0; i < random; ++i)
        cases.push_back({uni(rng) * 1.2 - 0.1, uni(rng) * 1.2 - 0.1, uni(rng)});
    for (int i = 0; i < nearSpike; ++i)
        cases.push_back({0.44 + 0.12 * uni(rng), 0.44 + 0.12 * uni(rng), 0.01 + 2.0 * uni(rng)});
    for (dvec3 c : {dvec3(0.0, 1.0, 0.5), dvec3(1.0, 0.0, 0.5), dvec3(0.5, 0.5, 0.3),
                    dvec3(0.49, 0.51, 4.0), dvec3(0.3, 0.9, 1e-3), dvec3(0.49, 0.49, 1e-6),
                    dvec3(0.5, 0.5, 30.0), dvec3(-0.2, -0.1, 0.7)})
        cases.push_back(c);
    return cases;
}

TEST(IntegrateSegmentWeighted, MatchesBruteForce) {
    TransferFunction tf = spikeTf();
    std::vector<dvec3> cases = segmentCases(80, 40);
    std::vector<double> err(cases.size());
    parallelFor(cases.size(), [&](size_t i) {
        dvec3 c = cases[i];
        err[i] = maxAbsDiff(integrateSegmentWeighted(tf, c.x, c.y, c.z, 0.01),
                            bruteForceWeighted(tf, c.x, c.y, c.z, 200000));
    });
    size_t worst = worstIndex(err);
    std::printf("integrateSegmentWeighted vs brute force: max abs error %.3g over %zu segments\n",
                err[worst], cases.size());
    EXPECT_LE(err[worst], 1e-6) << "at sf, sb, l = " << cases[worst].x << ", " << cases[worst].y
                                << ", " << cases[worst].z;
}

TEST(IntegrateSegmentWeighted, PartsSumToUnweighted) {
    TransferFunction tf = spikeTf();
    // A transfer function with constant-colour and constant-tau pieces takes the other branches.
    TransferFunction flat({{0.2, {0.5, 0.5, 0.5}, 0.0},
                           {0.4, {0.5, 0.5, 0.5}, 6.0},
                           {0.6, {0.1, 0.9, 0.3}, 6.0},
                           {0.6, {0.7, 0.2, 0.4}, 0.0},
                           {0.8, {0.7, 0.2, 0.4}, 0.0}},
                          {0.0, 1.0});
    WorstError worst;
    for (const TransferFunction* f : {&tf, &flat})
        for (dvec3 c : segmentCases(400, 200)) {
            for (double maxStep : {0.01, 1e-3}) {
                WeightedSegment w = integrateSegmentWeighted(*f, c.x, c.y, c.z, maxStep);
                dvec4 sum = w.front + w.back;
                double err = maxAbsDiff(sum, integrateSegment(*f, c.x, c.y, c.z, maxStep));
                worst.add(err);
                EXPECT_LE(err, 1e-9) << "sf, sb, l = " << c.x << ", " << c.y << ", " << c.z;
                // Both parts are integrals of non-negative functions.
                for (int i = 0; i < 4; ++i) {
                    EXPECT_GE(w.front[i], -1e-12);
                    EXPECT_GE(w.back[i], -1e-12);
                }
            }
        }
    std::printf("front + back vs integrateSegment: max abs difference %.3g\n", worst.value());
    EXPECT_EQ(integrateSegmentWeighted(tf, 0.1, 0.7, 0.0, 0.01).front, dvec4(0.0));
    EXPECT_EQ(integrateSegmentWeighted(tf, 0.1, 0.7, 0.0, 0.01).back, dvec4(0.0));
    expectError([&] { integrateSegmentWeighted(tf, 0.1, 0.2, 0.5, 0.0); }, "maxStep");
}

// Cb / c = Ab = int_0^l tau e^(-tau t) t / l dt = (1 - e^(-tau l) (1 + tau l)) / (tau l).
double backOpacityOfSlab(double tau, double l) {
    double y = tau * l;
    return y == 0.0 ? 0.0 : (1.0 - std::exp(-y) * (1.0 + y)) / y;
}

TEST(IntegrateSegmentWeighted, ConstantScalarIsAnalytic) {
    TransferFunction tf = spikeTf();
    WorstError worst;
    for (double s : {0.0, 0.2, 0.49, 0.5, 0.77, 1.3})
        for (double l : {1e-7, 1e-3, 0.01, 0.3, 1.0, 5.0}) {
            dvec4 v = tf.eval(s);
            double ab = backOpacityOfSlab(v.w, l);
            double alpha = 1.0 - std::exp(-v.w * l);
            // For small tau l, the closed form above cancels: compare with its series instead.
            double y = v.w * l;
            if (y < 1e-3) ab = y / 2.0 - y * y / 3.0 + y * y * y / 8.0 - y * y * y * y / 30.0;
            WeightedSegment w = integrateSegmentWeighted(tf, s, s, l, 0.01);
            double err = worstOf({maxAbsDiff(w.back, {dvec3(v) * ab, ab}),
                                  maxAbsDiff(w.front, {dvec3(v) * (alpha - ab), alpha - ab})});
            worst.add(err);
            EXPECT_LE(err, 1e-13) << "s = " << s << ", l = " << l;
        }
    std::printf("constant scalar: max abs error vs analytic %.3g\n", worst.value());
    // A constant transfer function over a varying scalar goes through the piecewise path.
    dvec3 c(0.3, 0.6, 0.9);
    TransferFunction constant({{0.0, c, 3.0}, {1.0, c, 3.0}}, {0.0, 1.0});
    for (double l : {0.01, 0.5, 2.0}) {
        double ab = backOpacityOfSlab(3.0, l);
        WeightedSegment w = integrateSegmentWeighted(constant, 0.1, 0.9, l, 0.01);
        EXPECT_LE(maxAbsDiff(w.back, {c * ab, ab}), 1e-13) << "l = " << l;
    }
}

TEST(PreintTables, EveryEntryOfWeighted64TableMatchesQuadrature) {
    TransferFunction tf = spikeTf();
    std::vector<double> lengths = standardLengths(0.5);
    PreintTables t = buildPreintTables(tf, 64, lengths, lengths.back() / 4.0, {}, true);
    ASSERT_TRUE(t.weighted);
    ASSERT_EQ(t.texels.size(), size_t(64) * 64 * kClipLevels * 2);
    double step = (t.range.y - t.range.x) / (t.size - 1);
    for (uint32_t j = 0; j < t.levels(); ++j) {
        std::vector<double> err(size_t(t.size) * t.size);
        parallelFor(err.size(), [&](size_t i) {
            uint32_t f = uint32_t(i % t.size), b = uint32_t(i / t.size);
            WeightedSegment ref = bruteForceWeighted(tf, t.range.x + f * step,
                                                     t.range.x + b * step, t.lengths[j], 4000);
            WeightedSegment got{dvec4(t.texelWeighted(j, f, b, 0)),
                                dvec4(t.texelWeighted(j, f, b, 1))};
            err[i] = maxAbsDiff(got, ref);
        });
        size_t w = worstIndex(err);
        std::printf("weighted table 64^2 level %u (l = %g): max abs error %.3g\n", j, t.lengths[j],
                    err[w]);
        EXPECT_LE(err[w], 1e-4) << "level " << j << " at iFront " << w % t.size << ", iBack "
                                << w / t.size;
    }
}

TEST(PreintTables, Weighted512TableSumsToUnweighted) {
    TransferFunction tf = spikeTf();
    std::vector<double> lengths = standardLengths(0.5);
    double maxStep = lengths.back() / 4.0;
    auto time = [](auto f) {
        auto t0 = std::chrono::steady_clock::now();
        f();
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
            .count();
    };
    PreintTables plain, weighted;
    double msPlain = time([&] { plain = buildPreintTables(tf, 512, lengths, maxStep); });
    double last = 0.0;
    double msWeighted = time([&] {
        weighted = buildPreintTables(tf, 512, lengths, maxStep,
                                     [&](double done, double total) { last = done / total; }, true);
    });
    std::printf("built 512^2 x %d tables in %.0f ms unweighted, %.0f ms weighted (%u threads)\n",
                kClipLevels, msPlain, msWeighted, std::thread::hardware_concurrency());
    EXPECT_EQ(last, 1.0);
    EXPECT_FALSE(plain.weighted);
    ASSERT_EQ(weighted.texels.size(), 2 * plain.texels.size());
    WorstError worst;
    for (uint32_t j = 0; j < plain.levels(); ++j)
        for (uint32_t b = 0; b < plain.size; ++b)
            for (uint32_t f = 0; f < plain.size; ++f) {
                dvec4 sum = dvec4(weighted.texelWeighted(j, f, b, 0)) +
                            dvec4(weighted.texelWeighted(j, f, b, 1));
                worst.add(maxAbsDiff(sum, dvec4(plain.texel(j, f, b))));
            }
    std::printf("weighted 512^2: max |front + back - unweighted| %.3g\n", worst.value());
    EXPECT_LE(worst.value(), 1e-6);
}

TEST(PreintTables, ShadedLookupsReduceToUnweighted) {
    TransferFunction tf = spikeTf();
    std::vector<double> lengths = standardLengths(0.5);
    PreintTables plain = buildPreintTables(tf, 64, lengths, lengths.back() / 4.0);
    PreintTables t = buildPreintTables(tf, 64, lengths, lengths.back() / 4.0, {}, true);
    const ShadeEnds unit;  // k_d = 1, k_s = 0 at both ends
    const double K = 0.37;
    const ShadeEnds constK{K, K, 0.0, 0.0};
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    WorstError worstTable, worstLength, worstScale;
    for (int i = 0; i < 3000; ++i) {
        double sf = uni(rng) * 1.2 - 0.1, sb = uni(rng) * 1.2 - 0.1;
        uint32_t j = uint32_t(i % kClipLevels);
        WeightedSegment w = t.lookupWeighted(j, sf, sb);
        dvec4 want = plain.lookup(j, sf, sb);
        double e = maxAbsDiff(shade(w, unit), want);
        worstTable.add(e);
        EXPECT_LE(e, 1e-6) << "level " << j << ", sf, sb = " << sf << ", " << sb;

        double r = i % 5 == 0 ? 0.5 : i % 5 == 1 ? lengths.back() * uni(rng) : 0.5 * uni(rng);
        dvec4 got = t.lookupLengthShaded(sf, sb, r, unit);
        e = maxAbsDiff(got, plain.lookupLength(sf, sb, r));
        worstLength.add(e);
        EXPECT_LE(e, 1e-6) << "sf, sb, r = " << sf << ", " << sb << ", " << r;

        // Constant k_d scales the colour and leaves alpha alone, for table and any length.
        dvec4 scaledTable = shade(w, constK);
        dvec4 scaledLength = t.lookupLengthShaded(sf, sb, r, constK);
        e = worstOf({maxAbsDiff(scaledTable, {K * dvec3(shade(w, unit)), shade(w, unit).w}),
                     maxAbsDiff(scaledLength, {K * dvec3(got), got.w})});
        worstScale.add(e);
        EXPECT_LE(e, 1e-14) << "sf, sb, r = " << sf << ", " << sb << ", " << r;
        EXPECT_EQ(scaledTable.w, shade(w, unit).w);
        EXPECT_EQ(scaledLength.w, got.w);
    }
    std::printf(
        "shaded with unit factors vs unweighted: max abs difference %.3g (table), %.3g (any "
        "length); constant k_d scaling error %.3g\n",
        worstTable.value(), worstLength.value(), worstScale.value());
    // Nodes: the bilinear weights of lookup, applied to both parts.
    double step = 1.0 / 63.0;
    WeightedSegment w = t.lookupWeighted(2, 5 * step, 9 * step);
    EXPECT_EQ(w.front, dvec4(t.texelWeighted(2, 5, 9, 0)));
    EXPECT_EQ(w.back, dvec4(t.texelWeighted(2, 5, 9, 1)));
    WeightedSegment mid = t.lookupWeighted(1, 5.5 * step, 9.5 * step);
    dvec4 back = 0.25 * (dvec4(t.texelWeighted(1, 5, 9, 1)) + dvec4(t.texelWeighted(1, 6, 9, 1)) +
                         dvec4(t.texelWeighted(1, 5, 10, 1)) + dvec4(t.texelWeighted(1, 6, 10, 1)));
    EXPECT_LT(maxAbsDiff(mid.back, back), 1e-12);
    WeightedSegment clamped = t.lookupWeighted(0, -3.0, 9.0);
    EXPECT_EQ(clamped.front, dvec4(t.texelWeighted(0, 0, 63, 0)));
    EXPECT_EQ(clamped.back, dvec4(t.texelWeighted(0, 0, 63, 1)));
}

TEST(PreintTables, ShadedConstantSlab) {
    TransferFunction tf({{0.0, {1.0, 0.5, 0.2}, 0.0}, {1.0, {0.2, 0.5, 1.0}, 8.0}}, {0.0, 1.0});
    std::vector<double> lengths = standardLengths(0.5);
    const uint32_t n = 65;
    PreintTables t = buildPreintTables(tf, n, lengths, lengths.back() / 4.0, {}, true);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const ShadeEnds k{0.2, 0.9, 0.05, 0.6};
    WorstError worstBack, worstExact, worstRemainder;
    for (uint32_t i = 0; i < n; i += 4) {
        double s = double(i) / (n - 1);
        dvec4 v = tf.eval(s);
        dvec3 c(v);
        // k_dF = 0, k_dB = 1: the back integral, analytic for a constant slab.
        for (uint32_t j = 0; j < t.levels(); ++j) {
            double ab = backOpacityOfSlab(v.w, lengths[j]);
            dvec4 got = shade(t.lookupWeighted(j, s, s), {0.0, 1.0, 0.0, 0.0});
            double e = maxAbsDiff(got, {c * ab, 1.0 - std::exp(-v.w * lengths[j])});
            worstBack.add(e);
            EXPECT_LE(e, 1e-6) << "s = " << s << ", level " << j;
            got = shade(t.lookupWeighted(j, s, s), {0.0, 0.0, 0.0, 1.0});
            EXPECT_NEAR(got.x, ab, 1e-6);
        }
        // Clipped lengths with unit factors: transmittance exp(-tau r).
        std::vector<double> rs = {1e-6, 1e-3, lengths[6] * 0.5, lengths[6], lengths[6] * 1.5,
                                  0.1,  0.25, 0.3333,           0.4999};
        for (int m = 0; m < 30; ++m) rs.push_back(0.5 * (1.0 - 2e-4) * uni(rng));
        for (double r : rs) {
            dvec4 got = t.lookupLengthShaded(s, s, r, ShadeEnds{});
            double a = -std::expm1(-v.w * r);
            EXPECT_NEAR(1.0 - got.w, std::exp(-v.w * r), 1e-6) << "s = " << s << ", r = " << r;
            EXPECT_LE(maxAbsDiff(got, {c * a, a}), 1e-6) << "s = " << s << ", r = " << r;
        }
        // Linear k along a clipped slab: C = (k_dF c + k_sF) alpha + ((k_dB - k_dF) c +
        // (k_sB - k_sF)) Ab(r). Exact for r = m l_min (table lengths only); the remainder's
        // single opacity-correction factor shifts the front/back split by |f(y_min) - f(y')|,
        // f(y) = Ab / alpha ~ 1/2 - y / 12, so the error is below dk alpha' y_min / 12.
        auto exact = [&](double r) {
            double a = -std::expm1(-v.w * r), ab = backOpacityOfSlab(v.w, r);
            dvec3 col = (k.kdFront * c + k.ksFront) * a +
                        ((k.kdBack - k.kdFront) * c + (k.ksBack - k.ksFront)) * ab;
            return dvec4(col, a);
        };
        for (int m = 1; m < 64; ++m) {
            double r = lengths.back() * m;
            double e = maxAbsDiff(t.lookupLengthShaded(s, s, r, k), exact(r));
            worstExact.add(e);
            EXPECT_LE(e, 1e-6) << "s = " << s << ", r = " << r;
        }
        double yMin = v.w * lengths.back();
        double dk = std::abs(k.kdBack - k.kdFront) + std::abs(k.ksBack - k.ksFront);  // |c| <= 1
        double tolRemainder = dk * (1.0 - std::exp(-yMin)) * yMin / 12.0 * 1.1 + 1e-6;
        for (double r : rs) {
            double e = maxAbsDiff(t.lookupLengthShaded(s, s, r, k), exact(r));
            worstRemainder.add(e);
            EXPECT_LE(e, tolRemainder) << "s = " << s << ", r = " << r;
        }
    }
    std::printf(
        "shaded constant slab: back part max abs error %.3g, linear k at r = m l_min %.3g, any r "
        "%.3g\n",
        worstBack.value(), worstExact.value(), worstRemainder.value());
}


// vmls builds the tables with the longest length as the largest quadrature step (it was a quarter
// of the shortest; prepared.h, tableQuadratureStep): the sub-steps are bounded by optical depth and
// the colour of each piece is exact, so the coarse step must give the same texels, plain and
// weighted, for the 7 clip levels of the standard scheme and the adaptive lengths alike.
TEST(PreintTables, CoarseQuadratureStepGivesTheSameTexels) {
    TransferFunction tf = spikeTf();
    for (bool weighted : {false, true})
        for (const std::vector<double>& lengths : {standardLengths(0.5), adaptiveLengths(2.6, 0.16)}) {
            PreintTables fine = buildPreintTables(tf, 128, lengths, lengths.back() / 4.0, {}, weighted);
            PreintTables coarse = buildPreintTables(tf, 128, lengths, lengths.front(), {}, weighted);
            ASSERT_EQ(fine.texels.size(), coarse.texels.size());
            WorstError worst;
            for (size_t i = 0; i < fine.texels.size(); ++i)
                worst.add(maxAbsDiff(dvec4(fine.texels[i]), dvec4(coarse.texels[i])));
            std::printf("%s, %zu lengths from %g: max texel difference, step %g vs %g: %.3g\n",
                        weighted ? "weighted" : "plain", lengths.size(), lengths.front(),
                        lengths.front(), lengths.back() / 4.0, worst.value());
            EXPECT_LE(worst.value(), 1e-6);
        }
}

}  // namespace
}  // namespace vmls
