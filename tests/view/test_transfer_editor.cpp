// The transfer-function editor's operations keep a valid transfer function and do what the panel
// promises: a new point leaves the function unchanged until it moves, points keep their order.
#include <gtest/gtest.h>

#include "core/error.h"
#include "preint/transfer_function.h"
#include "view/transfer_editor.h"

namespace vmls {
namespace {

TransferParams threePoints() {
    TransferParams d;
    d.points = {{0.0, dvec3(0.1, 0.2, 0.9), 0.0}, {0.5, dvec3(1.0, 0.8, 0.3), 2.0},
                {1.0, dvec3(0.9, 0.2, 0.1), 0.3}};
    return d;
}

// The editor's function as the renderer gets it (iso peaks merged).
TransferFunction built(const TransferEditor& e) {
    return TransferFunction(mergeIsoPeaks(e.desc().points, e.desc().isos, e.range()), e.range());
}

TEST(TransferEditor, EmptyPointsBecomeTheDefaultRamp) {
    TransferEditor e(TransferParams{}, dvec2(10.0, 20.0));
    ASSERT_EQ(e.points(), 2u);
    EXPECT_EQ(e.point(0).s, 10.0);
    EXPECT_EQ(e.point(1).s, 20.0);
    EXPECT_EQ(e.point(0).tau, 0.0);
    EXPECT_EQ(e.point(1).tau, 1.0);
}

TEST(TransferEditor, AddedPointLeavesTheFunctionUnchanged) {
    TransferEditor e(threePoints(), dvec2(0.0, 1.0));
    TransferFunction before = built(e);
    size_t i = e.addPoint(0.3);
    EXPECT_EQ(i, 1u);
    EXPECT_EQ(e.points(), 4u);
    TransferFunction after = built(e);
    for (double s = 0.0; s <= 1.0; s += 0.01) {
        dvec4 a = before.eval(s), b = after.eval(s);
        EXPECT_NEAR(glm::length(a - b), 0.0, 1e-12) << "at s = " << s;
    }
    // Onto an existing point: no third point at the same value.
    EXPECT_EQ(e.addPoint(0.5), 2u);
    EXPECT_EQ(e.points(), 4u);
}

TEST(TransferEditor, MovedPointsKeepTheirOrderAndTauStaysNonNegative) {
    TransferEditor e(threePoints(), dvec2(0.0, 1.0));
    e.movePoint(1, 5.0, -3.0);  // past its right neighbour, negative extinction
    EXPECT_LT(e.point(1).s, e.point(2).s);
    EXPECT_GT(e.point(1).s, 0.99);
    EXPECT_EQ(e.point(1).tau, 0.0);
    e.movePoint(1, -5.0, 1.5);
    EXPECT_GT(e.point(1).s, e.point(0).s);
    EXPECT_EQ(e.point(1).tau, 1.5);
    EXPECT_NO_THROW(built(e));
    TransferEditor f(threePoints(), dvec2(0.0, 1.0));
    f.movePoint(0, 0.2, 0.1);  // the first point may move inside the range, not out of it
    EXPECT_EQ(f.point(0).s, 0.2);
    f.movePoint(0, -1.0, 0.1);
    EXPECT_EQ(f.point(0).s, 0.0);
    e.movePoint(2, std::nan(""), std::nan(""));  // ignored
    EXPECT_EQ(e.point(2).s, 1.0);
    EXPECT_EQ(e.point(2).tau, 0.3);
}

TEST(TransferEditor, RemoveKeepsTwoPointsAndColoursAreSet) {
    TransferEditor e(threePoints(), dvec2(0.0, 1.0));
    EXPECT_TRUE(e.removePoint(1));
    EXPECT_FALSE(e.removePoint(0));
    EXPECT_FALSE(e.removePoint(7));
    EXPECT_EQ(e.points(), 2u);
    e.setColor(1, dvec3(0.0, 1.0, 0.0));
    EXPECT_EQ(built(e).eval(1.0), dvec4(0.0, 1.0, 0.0, 0.3));
}

TEST(TransferEditor, IsoPeaksAreAddedChangedAndRemoved) {
    TransferEditor e(threePoints(), dvec2(0.0, 1.0));
    size_t i = e.addIso(0.25, dvec3(1.0, 0.0, 0.0), 8.0);
    ASSERT_EQ(e.desc().isos.size(), 1u);
    EXPECT_NEAR(e.desc().isos[i].width, 0.01, 1e-15);
    EXPECT_EQ(built(e).eval(0.25), dvec4(1.0, 0.0, 0.0, 8.0));
    IsoPeak iso = e.desc().isos[i];
    iso.value = 2.0;  // clamped into the range
    iso.tau = -1.0;
    e.setIso(i, iso);
    EXPECT_EQ(e.desc().isos[i].value, 1.0);
    EXPECT_EQ(e.desc().isos[i].tau, 0.0);
    e.removeIso(i);
    EXPECT_TRUE(e.desc().isos.empty());
}

TEST(TransferEditor, PickFindsTheNearestPointWithinTheRadius) {
    TransferEditor e(threePoints(), dvec2(0.0, 1.0));
    EXPECT_EQ(e.pick(0.49, 1.95, 2.0, 0.05), std::optional<size_t>(1));
    EXPECT_EQ(e.pick(0.25, 1.0, 2.0, 0.05), std::nullopt);
}

TEST(TransferEditor, EmptyRangeIsAnError) {
    EXPECT_THROW(TransferEditor(threePoints(), dvec2(1.0, 1.0)), Error);
}

}  // namespace
}  // namespace vmls
