// The anisotropy study's quick sweep (bench/stability/anisotropy.toml): balls of k = 12 fail on a
// stretched curvilinear grid from a small aspect ratio on, ellipsoids do not, at an octree cost.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "stability_fixture.h"

namespace vmls::testing {
namespace {

using Row = StudyTable::Row;

/// The row of `shape` at `aspect`, or null.
const Row* at(const StudyResult& r, const std::string& shape, double aspect) {
    for (const Row* row : r.table.where("shape", shape))
        if (row->value("aspect") == aspect) return row;
    return nullptr;
}

}  // namespace

class Anisotropy : public StabilityTest {
protected:
    Anisotropy() : StabilityTest("anisotropy") {}
};

TEST_F(Anisotropy, BallsFailOnStretchedCellsEllipsoidsDoNot) {
    const StudyResult r = runQuick();
    const std::string balls = "balls", ellipsoids = "ellipsoids (limit 100)",
                      limited = "ellipsoids (limit 10)";
    ASSERT_FALSE(r.table.rows().empty());
    for (const Row& row : r.table.rows()) {
        for (const auto& [column, v] : row.values)
            EXPECT_TRUE(std::isfinite(v)) << row.label("shape") << " " << column;
        EXPECT_EQ(row.value("non_finite"), 0.0) << row.label("shape") << " at aspect "
                                                 << row.value("aspect");
    }
    const Row* first = at(r, ellipsoids, 1.0);
    ASSERT_NE(first, nullptr);
    std::map<double, bool> seen;
    for (const Row* e : r.table.where("shape", ellipsoids)) {
        const double aspect = e->value("aspect");
        const Row* b = at(r, balls, aspect);
        const Row* l = at(r, limited, aspect);
        ASSERT_TRUE(b && l) << "aspect " << aspect;
        seen[aspect] = true;
        // Ellipsoids stretch with the cells: the same error and no fallback at every aspect, for
        // an octree that is larger than the balls'.
        EXPECT_EQ(e->value("fallback_share"), 0.0) << "aspect " << aspect;
        EXPECT_NEAR(e->value("rms_error"), first->value("rms_error"),
                    0.05 * first->value("rms_error"))
            << "aspect " << aspect;
        EXPECT_GT(e->value("octree_bytes"), b->value("octree_bytes")) << "aspect " << aspect;
        if (aspect <= 2.0) {
            // Balls still hold samples of the neighbouring layers: no fallbacks.
            EXPECT_LE(b->value("fallback_share"), 0.01) << "aspect " << aspect;
            EXPECT_LT(b->value("rms_error"), 2.0 * e->value("rms_error")) << "aspect " << aspect;
        }
        if (aspect >= 5.0) {
            // Balls fail: their k neighbours lie in one layer of thin cells.
            EXPECT_GT(b->value("fallback_share"), 0.1) << "aspect " << aspect;
            EXPECT_GT(b->value("rms_error"), 5.0 * e->value("rms_error")) << "aspect " << aspect;
        }
        // The anisotropy limit costs nothing below it and fails far above it.
        if (aspect <= 5.0)
            EXPECT_NEAR(l->value("rms_error"), e->value("rms_error"), 0.05 * e->value("rms_error"))
                << "aspect " << aspect;
        if (aspect >= 100.0)
            EXPECT_GT(l->value("rms_error"), 5.0 * e->value("rms_error")) << "aspect " << aspect;
    }
    EXPECT_TRUE(seen[1.0] && seen[5.0] && seen[100.0]) << "the quick sweep lost an aspect";
    EXPECT_GE(r.findings.size(), 3u);
}

}  // namespace vmls::testing
