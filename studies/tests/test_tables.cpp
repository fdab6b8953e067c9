// The quick sweep of study "tables" (bench/stability/tables.toml [quick], Marschner-Lobb): no
// render breaks; small tables cost accuracy and evaluations (Eq. 17 compares table lookups),
// while the tables' quadrature step changes nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "stability_fixture.h"

namespace vmls::testing {
namespace {

class Tables : public StabilityTest {
protected:
    Tables() : StabilityTest("tables") {}
};

TEST_F(Tables, SmallSizeCostsAccuracyAndEvaluations) {
    const StudyResult r = runQuick();
    ASSERT_FALSE(r.table.rows().empty());
    double smallest = INFINITY, largest = 0.0;
    for (const StudyTable::Row& row : r.table.rows()) {
        const std::string what = row.label("scene") + " N " +
                                 std::to_string(row.value("table_size")) + " " +
                                 row.label("step_label");
        EXPECT_EQ(row.value("nonfinite_pixels"), 0.0) << what;
        EXPECT_EQ(row.value("unfinished_rays"), 0.0) << what;
        smallest = std::min(smallest, row.value("table_size"));
        largest = std::max(largest, row.value("table_size"));
    }
    auto at = [&](double n, double fraction) -> const StudyTable::Row& {
        for (const StudyTable::Row& row : r.table.rows())
            if (row.value("table_size") == n && row.value("step_fraction") == fraction) return row;
        ADD_FAILURE() << "no row for N " << n << ", step fraction " << fraction;
        return r.table.rows().front();
    };
    const StudyTable::Row& small = at(smallest, 0.25);
    const StudyTable::Row& large = at(largest, 0.25);
    EXPECT_GE(small.value("rmse"), 2.0 * large.value("rmse"));
    EXPECT_GE(small.value("evaluations"), 1.1 * large.value("evaluations"));
    EXPECT_LE(at(64, 0.25).value("rmse"), 1.1 * large.value("rmse")) << "64 x 64 tables suffice";
    // The quadrature step: every step gives the default step's image to 1%.
    for (const StudyTable::Row& row : r.table.rows()) {
        const StudyTable::Row& d = at(row.value("table_size"), 0.25);
        EXPECT_NEAR(row.value("rmse"), d.value("rmse"), 0.01 * d.value("rmse"))
            << "N " << row.value("table_size") << ", " << row.label("step_label");
        EXPECT_LE(row.value("texel_error"), 1e-6) << row.label("step_label");
    }
}

}  // namespace
}  // namespace vmls::testing
