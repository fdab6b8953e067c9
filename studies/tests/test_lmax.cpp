// The quick sweep of study "lmax" (bench/stability/lmax.toml [quick], Marschner-Lobb): no render
// breaks, and a too-large l_max misses isosurface crossings that a small one finds (Sec. 6).
#include <gtest/gtest.h>

#include "stability_fixture.h"

namespace vmls::testing {
namespace {

class LMax : public StabilityTest {
protected:
    LMax() : StabilityTest("lmax") {}
};

TEST_F(LMax, TooLargeMissesIsosurfaceCrossings) {
    const StudyResult r = runQuick();
    ASSERT_FALSE(r.table.rows().empty());
    for (const StudyTable::Row& row : r.table.rows()) {
        const std::string what = row.label("scene") + " " + row.label("gradient") + " l_max " +
                                 std::to_string(row.value("l_max"));
        EXPECT_EQ(row.value("nonfinite_pixels"), 0.0) << what;
        EXPECT_EQ(row.value("unfinished_rays"), 0.0) << what;
        EXPECT_GT(row.value("iso_pixels"), 100.0) << what << ": the isosurface must show";
    }
    for (const char* gradient : {"approximate", "analytic"}) {
        const std::vector<const StudyTable::Row*> rows = r.table.where("gradient", gradient);
        ASSERT_GE(rows.size(), 2u) << gradient;
        auto byLMax = [](const StudyTable::Row* a, const StudyTable::Row* b) {
            return a->value("l_max") < b->value("l_max");
        };
        const StudyTable::Row& small = **std::min_element(rows.begin(), rows.end(), byLMax);
        const StudyTable::Row& large = **std::max_element(rows.begin(), rows.end(), byLMax);
        // A short l_max finds nearly every crossing; l_max 32 skips over a share of them.
        EXPECT_LE(small.value("missed_percent"), 0.5) << gradient;
        EXPECT_GE(large.value("missed_percent"), 1.0) << gradient;
        EXPECT_GE(large.value("missed_percent"), 4.0 * small.value("missed_percent")) << gradient;
        EXPECT_GE(large.value("rmse_reconstruction"), 3.0 * small.value("rmse_reconstruction"))
            << gradient;
        // ... and does it for fewer evaluations: the failure is a saving the subdivision missed.
        EXPECT_LT(large.value("evaluations"), small.value("evaluations")) << gradient;
    }
}

}  // namespace
}  // namespace vmls::testing
