// Study 1: MLS support too small. Every configuration stays finite (CPU, GPU probe, GPU image);
// fallbacks are counted where the support is too small for the basis, and none at the defaults.
#include "stability_fixture.h"

using namespace vmls;

class Support : public vmls::testing::StabilityTest {
protected:
    Support() : StabilityTest("support") {}
};

TEST_F(Support, SmallSupportsFallBackAndNothingIsNaN) {
    StudyResult r = runQuick();
    ASSERT_FALSE(r.table.rows().empty());
    for (const auto& row : r.table.rows()) {
        const std::string what = row.label("data") + " " + row.label("basis") + " support " +
                                 std::to_string(row.value("support"));
        EXPECT_EQ(row.value("non_finite"), 0.0) << what;
        EXPECT_EQ(row.value("gpu_non_finite"), 0.0) << what;
        EXPECT_EQ(row.value("image_non_finite_pixels"), 0.0) << what;
        EXPECT_EQ(row.value("unfinished"), 0.0) << what;
        // The GPU (float) makes the same fallback decisions as the CPU (double), to 1%.
        EXPECT_NEAR(row.value("gpu_fallback_share"), row.value("fallback_share"), 0.01) << what;
        const double s = row.value("support");
        if (s <= 0.5) EXPECT_GT(row.value("fallback_share"), 0.03) << what;  // too small: counted
        if (row.label("data") == "marschner_lobb" && s >= 2.4)
            EXPECT_EQ(row.value("fallback_share"), 0.0) << what;  // the default grid support
        if (row.label("data") == "torso" && s >= 3.0)
            EXPECT_EQ(row.value("fallback_share"), 0.0) << what;
    }
}
