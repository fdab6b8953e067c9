// The poor-cells study's quick sweep (bench/stability/poor_cells.toml): slivers ruin the gradient
// of the linear interpolant in the cell, tet_linear's interpolated vertex gradients hide it in
// the cell but carry it to the mesh, and MLS over the same vertices does not see cells at all.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stability_fixture.h"

namespace vmls::testing {
namespace {

using Row = StudyTable::Row;

/// The row of (mesh, bin, method); fails the test when missing.
const Row& find(const StudyResult& r, const std::string& mesh, const std::string& bin,
                const std::string& method) {
    for (const Row* row : r.table.where("mesh", mesh))
        if (row->label("bin") == bin && row->label("method") == method) return *row;
    ADD_FAILURE() << "no row for " << mesh << " / " << bin << " / " << method;
    static const Row empty;
    return empty;
}

double angle(const Row& row) { return row.value("angle_error_deg"); }

}  // namespace

class PoorCells : public StabilityTest {
protected:
    PoorCells() : StabilityTest("poor_cells") {}
};

TEST_F(PoorCells, SliversBreakTheCellGradientNotMls) {
    const StudyResult r = runQuick();
    ASSERT_FALSE(r.table.rows().empty());
    for (const Row& row : r.table.rows()) {
        for (const auto& [column, v] : row.values)
            EXPECT_TRUE(std::isfinite(v)) << row.label("mesh") << " / " << row.label("bin")
                                          << " / " << row.label("method") << ": " << column;
        EXPECT_EQ(row.value("non_finite"), 0.0) << row.label("mesh") << " / " << row.label("bin");
        if (row.label("method") == "tet_linear" && row.label("bin") == "all")
            EXPECT_EQ(row.value("fallback_share"), 0.0) << row.label("mesh");  // tet found
    }
    const std::string good = "q 1.414", none = "no bound", jittered = "q 1.414 jittered 0.5",
                      control = "q 1.414 jittered 0.5 re-meshed (Delaunay)";

    // TetGen's bound holds; the Delaunay of random points has needles (radius-edge > 3).
    EXPECT_LT(find(r, good, "all", "tet_linear").value("mesh_max_radius_edge"), 3.0);
    EXPECT_GT(find(r, none, "r/e > 3", "tet_linear").value("tet_share"), 0.02);

    // On every mesh with MLS, its normals beat tet_linear's and its values stay close.
    for (const std::string& mesh : {good, none, jittered}) {
        const Row& t = find(r, mesh, "all", "tet_linear");
        const Row& m = find(r, mesh, "all", "mls");
        EXPECT_LT(angle(m), angle(t) - 5.0) << mesh;
        EXPECT_LT(m.value("value_rms"), 1.25 * t.value("value_rms")) << mesh;
    }

    // Slivers of the jittered mesh: the cell gradient fails there; the interpolated vertex
    // gradients and MLS do not notice the holding cell.
    const std::string sliver = "dihedral < 5", sound = "dihedral > 15";
    EXPECT_GT(find(r, jittered, sliver, "tet_linear").value("points"), 100.0);
    EXPECT_GT(angle(find(r, jittered, sliver, "tet_linear cell gradient")),
              angle(find(r, jittered, sound, "tet_linear cell gradient")) + 10.0);
    EXPECT_LT(std::abs(angle(find(r, jittered, sliver, "tet_linear")) -
                       angle(find(r, jittered, sound, "tet_linear"))),
              5.0);
    EXPECT_LT(std::abs(angle(find(r, jittered, sliver, "mls")) -
                       angle(find(r, jittered, sound, "mls"))),
              5.0);

    // But the vertex gradients carry the slivers into the whole mesh: on the same vertices,
    // Delaunay cells give tet_linear better normals than the jittered cells.
    EXPECT_GT(angle(find(r, jittered, "all", "tet_linear")),
              angle(find(r, control, "all", "tet_linear")) + 1.5);
    EXPECT_GE(r.findings.size(), 4u);
}

}  // namespace vmls::testing
