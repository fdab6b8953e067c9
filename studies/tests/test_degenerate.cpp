// Study 2: degenerate neighbourhoods. Nothing is NaN or infinite; the sets that do not determine
// the linear basis fall back (counted) with a bounded error; duplicates and values offset by 1e6
// keep the GPU as accurate as the data allows.
#include "stability_fixture.h"

using namespace vmls;

class Degenerate : public vmls::testing::StabilityTest {
protected:
    Degenerate() : StabilityTest("degenerate") {}
};

TEST_F(Degenerate, FallbacksKeepEveryEvaluationFiniteAndBounded) {
    StudyResult r = runQuick();
    size_t checked = 0;
    for (const auto& row : r.table.rows()) {
        const std::string what = row.label("part") + " " + row.label("case") + " " + row.label("basis");
        EXPECT_EQ(row.value("cpu_non_finite"), 0.0) << what;
        EXPECT_EQ(row.value("gpu_non_finite"), 0.0) << what;
        if (row.label("part") != "cases" || row.label("basis") != "linear") continue;
        ++checked;
        const std::string c = row.label("case");
        // The GPU decides like the CPU.
        EXPECT_NEAR(row.value("gpu_fallback_share"), row.value("cpu_fallback_share"), 0.01) << what;
        if (c == "lattice (control)" || c == "duplicates") {
            EXPECT_EQ(row.value("cpu_fallback_share"), 0.0) << what;
            EXPECT_LE(row.value("gpu_rms"), 1e-5) << what;
        } else if (c == "coplanar" || c == "collinear" || c == "single sample in reach") {
            EXPECT_EQ(row.value("cpu_fallback_share"), 1.0) << what;  // counted, every one
            EXPECT_LE(row.value("gpu_max"), 0.5) << what;  // |grad f| x the reach: bounded
        } else if (c == "values offset by 1e6") {
            // The GPU sums values relative to the first sample's: its gradient is as good as the
            // double reference's over the same float samples (1e6 + f quantized to 1/16).
            EXPECT_LE(row.value("gpu_gradient_rms"), 1.5 * row.value("cpu_gradient_rms") + 0.02) << what;
        }
    }
    EXPECT_EQ(checked, 6u);
}
