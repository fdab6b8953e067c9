// Study 3: far from the origin. The image of a translated volume stays within tolerance of the
// untranslated one up to the documented offset (docs/stability.md), and is never NaN.
#include "stability_fixture.h"

using namespace vmls;

class FarFromOrigin : public vmls::testing::StabilityTest {
protected:
    FarFromOrigin() : StabilityTest("far_from_origin") {}
};

TEST_F(FarFromOrigin, CentredFrameHoldsTheImageUpToTheDocumentedOffset) {
    StudyResult r = runQuick();
    size_t centred = 0, worldBroken = 0;
    for (const auto& row : r.table.rows()) {
        EXPECT_EQ(row.value("non_finite"), 0.0) << row.label("series") << " at " << row.value("offset");
        EXPECT_EQ(row.value("unfinished"), 0.0);
        if (row.label("frame") == "centred") {
            ++centred;
            // docs/stability.md: within 1e-3 up to 1e11 world units (and beyond).
            if (row.value("offset") <= 1e11) EXPECT_LE(row.value("rmse"), 1e-3) << row.label("series") << " at " << row.value("offset");
        } else if (row.value("offset") >= 1e5 && row.value("rmse") > 1e-3) {
            ++worldBroken;
        }
    }
    EXPECT_GT(centred, 0u);
    // World coordinates in float break by 1e5 on both scenes: the rebasing is what holds.
    EXPECT_GE(worldBroken, 2u);
}
