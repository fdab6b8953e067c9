// The quick sweep of study "termination" (bench/stability/termination.toml [quick], the bucky
// ball's opaque isosurfaces): no render breaks; an early cutoff saves evaluations for error,
// 0.99 stays within a few percent of no termination, and epsilon trades error for evaluations.
#include <gtest/gtest.h>

#include <algorithm>

#include "stability_fixture.h"

namespace vmls::testing {
namespace {

class Termination : public StabilityTest {
protected:
    Termination() : StabilityTest("termination") {}
};

TEST_F(Termination, CutoffAndEpsilonTradeErrorForCost) {
    const StudyResult r = runQuick();
    ASSERT_FALSE(r.table.rows().empty());
    std::vector<double> cutoffs, epsilons;
    for (const StudyTable::Row& row : r.table.rows()) {
        const std::string what = row.label("scene") + " " + row.label("cutoff_label") + " " +
                                 row.label("epsilon_label");
        EXPECT_EQ(row.value("nonfinite_pixels"), 0.0) << what;
        EXPECT_EQ(row.value("unfinished_rays"), 0.0) << what;
        cutoffs.push_back(row.value("opacity_cutoff"));
        epsilons.push_back(row.value("epsilon"));
    }
    auto at = [&](double cutoff, double eps) -> const StudyTable::Row& {
        for (const StudyTable::Row& row : r.table.rows())
            if (row.value("opacity_cutoff") == cutoff && row.value("epsilon") == eps) return row;
        ADD_FAILURE() << "no row for cutoff " << cutoff << ", epsilon " << eps;
        return r.table.rows().front();
    };
    const double loCut = *std::min_element(cutoffs.begin(), cutoffs.end());
    const double loEps = *std::min_element(epsilons.begin(), epsilons.end());
    const double hiEps = *std::max_element(epsilons.begin(), epsilons.end());
    for (double eps : {loEps, 0.03, hiEps}) {
        const StudyTable::Row& early = at(loCut, eps);
        const StudyTable::Row& def = at(0.99, eps);
        const StudyTable::Row& never = at(1.0, eps);
        EXPECT_GE(early.value("rmse"), 1.05 * never.value("rmse")) << "epsilon " << eps;
        EXPECT_LT(early.value("evaluations"), never.value("evaluations")) << "epsilon " << eps;
        EXPECT_LE(def.value("rmse"), 1.03 * never.value("rmse")) << "epsilon " << eps;
        EXPECT_LT(def.value("evaluations"), never.value("evaluations")) << "epsilon " << eps;
    }
    for (double cutoff : {loCut, 0.99, 1.0}) {
        EXPECT_LT(at(cutoff, loEps).value("rmse"), at(cutoff, 0.03).value("rmse")) << cutoff;
        EXPECT_LT(at(cutoff, 0.03).value("rmse"), at(cutoff, hiEps).value("rmse")) << cutoff;
        EXPECT_GT(at(cutoff, loEps).value("evaluations"), at(cutoff, 0.03).value("evaluations"));
        EXPECT_GT(at(cutoff, 0.03).value("evaluations"), at(cutoff, hiEps).value("evaluations"));
    }
}

}  // namespace
}  // namespace vmls::testing
