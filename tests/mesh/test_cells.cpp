// Mixed linear cells split into tets: volumes, conformity across shared faces under every
// numbering, cell counts by type, and the errors of bad cell lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "core/error.h"
#include "mesh/cells.h"
#include "mesh/tet_mesh.h"

namespace vmls {
namespace {

double totalVolume(const TetMesh& m) {
    double v = 0.0;
    for (const Tet& t : m.tets) v += tetVolume(m, t);
    return v;
}

/// A 2 x 1 x 1 block of unit hexahedra (12 points, VTK hexahedron order), the points numbered by
/// `label` (a permutation), with values f = x + 2y + 3z.
TetMesh twoHexes(const std::vector<uint32_t>& label) {
    TetMesh m;
    m.file = "two_hexes";
    m.points.resize(12);
    auto id = [](int i, int j, int k) { return uint32_t(i + 3 * (j + 2 * k)); };
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 3; ++i) m.points[label[id(i, j, k)]] = dvec3(i, j, k);
    for (const dvec3& p : m.points) m.values.push_back(p.x + 2 * p.y + 3 * p.z);
    VtkCells cells;
    for (int i = 0; i < 2; ++i) {
        const uint32_t corners[8] = {id(i, 0, 0),     id(i + 1, 0, 0), id(i + 1, 1, 0),
                                     id(i, 1, 0),     id(i, 0, 1),     id(i + 1, 0, 1),
                                     id(i + 1, 1, 1), id(i, 1, 1)};
        cells.types.push_back(12);
        for (uint32_t c : corners) cells.connectivity.push_back(label[c]);
        cells.offsets.push_back(cells.connectivity.size());
    }
    addVtkCells(m, cells, "two_hexes");
    return m;
}

TEST(Cells, HexahedraConformUnderEveryNumbering) {
    std::vector<uint32_t> label(12);
    std::iota(label.begin(), label.end(), 0u);
    std::mt19937 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        TetMesh m = twoHexes(label);
        EXPECT_EQ(m.tets.size(), 12u);
        EXPECT_NEAR(totalVolume(m), 2.0, 1e-12);
        for (const Tet& t : m.tets) EXPECT_GT(tetVolume(m, t), 0.0);
        // Conforming: the shared face is split the same way by both cells, so it is no boundary
        // face; the boundary is the 10 outer unit squares, 2 triangles each.
        EXPECT_EQ(boundaryFaces(m).size(), 20u);
        EXPECT_NO_THROW(validate(m, true));
        EXPECT_EQ(m.cellCounts.at(12), 2u);
        std::shuffle(label.begin(), label.end(), rng);
    }
}

/// One cell of `type` over `points`, in the mesh's numbering.
TetMesh oneCell(uint32_t type, std::vector<dvec3> points) {
    TetMesh m;
    m.file = "cell";
    m.points = std::move(points);
    m.values.assign(m.points.size(), 1.0);
    VtkCells cells;
    cells.types = {type};
    for (uint32_t i = 0; i < m.points.size(); ++i) cells.connectivity.push_back(i);
    cells.offsets.push_back(cells.connectivity.size());
    addVtkCells(m, cells, "cell");
    return m;
}

TEST(Cells, EveryLinearSolidKeepsItsVolume) {
    // Voxel: VTK orders it x fastest, not around the faces.
    TetMesh voxel = oneCell(11, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                                 {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}});
    EXPECT_NEAR(totalVolume(voxel), 1.0, 1e-12);
    EXPECT_EQ(boundaryFaces(voxel).size(), 12u);
    TetMesh wedge = oneCell(13, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}});
    EXPECT_NEAR(totalVolume(wedge), 0.5, 1e-12);
    EXPECT_EQ(wedge.tets.size(), 3u);
    EXPECT_EQ(boundaryFaces(wedge).size(), 8u);
    TetMesh pyramid = oneCell(14, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}});
    EXPECT_NEAR(totalVolume(pyramid), 1.0 / 3.0, 1e-12);
    EXPECT_EQ(boundaryFaces(pyramid).size(), 6u);
    TetMesh tet = oneCell(10, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
    EXPECT_NEAR(totalVolume(tet), 1.0 / 6.0, 1e-12);
    for (const TetMesh* m : {&voxel, &wedge, &pyramid, &tet})
        for (const Tet& t : m->tets) EXPECT_GT(tetVolume(*m, t), 0.0);
}

TEST(Cells, CollapsedHexahedronIsAWedge) {
    // CFD codes write wedges as hexahedra with repeated points: the empty pieces are dropped.
    TetMesh m;
    m.file = "collapsed";
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
    m.values.assign(6, 0.0);
    VtkCells cells;
    cells.types = {12};
    cells.connectivity = {0, 1, 2, 2, 3, 4, 5, 5};
    cells.offsets.push_back(8);
    addVtkCells(m, cells, "collapsed");
    EXPECT_NEAR(totalVolume(m), 0.5, 1e-12);
    EXPECT_NO_THROW(validate(m, true));
}

TEST(Cells, OtherCellsAreCountedAndSkipped) {
    TetMesh m;
    m.file = "mixed";
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.values.assign(4, 0.0);
    VtkCells cells;
    cells.types = {10, 5, 1};  // tetra, triangle, vertex
    cells.connectivity = {0, 1, 2, 3, 0, 1, 2, 3};
    cells.offsets = {0, 4, 7, 8};
    addVtkCells(m, cells, "mixed");
    EXPECT_EQ(m.tets.size(), 1u);
    EXPECT_EQ(m.skippedCells, 2u);
    EXPECT_EQ(m.cellCounts.at(5), 1u);
    EXPECT_EQ(vtkCellTypeName(24), "quadratic_tetra");
    EXPECT_EQ(vtkCellTypeName(200), "type 200");
}

TEST(Cells, VerticesOnlyAreScatteredPoints) {
    TetMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}};
    m.values.assign(2, 0.0);
    VtkCells cells;
    cells.types = {1, 1};
    cells.connectivity = {0, 1};
    cells.offsets = {0, 1, 2};
    EXPECT_NO_THROW(addVtkCells(m, cells, "verts"));
    EXPECT_TRUE(m.scattered());
    EXPECT_FALSE(hasLinearSolids(m.cellCounts));
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(Cells, BadCellListsAreNamed) {
    TetMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.values.assign(4, 0.0);
    VtkCells wrongCount;
    wrongCount.types = {12};
    wrongCount.connectivity = {0, 1, 2, 3};
    wrongCount.offsets = {0, 4};
    EXPECT_EQ(errorOf([&] { addVtkCells(m, wrongCount, "f.vtu"); }),
              "f.vtu: cell 0 (hexahedron) has 4 points; a hexahedron has 8");
    VtkCells outOfRange;
    outOfRange.types = {10};
    outOfRange.connectivity = {0, 1, 2, 9};
    outOfRange.offsets = {0, 4};
    EXPECT_EQ(errorOf([&] { addVtkCells(m, outOfRange, "f.vtu"); }),
              "f.vtu: cell 0 (tetra) point 3 has index 9, but there are only 4 points (indices 0 .. "
              "3)");
    VtkCells badOffsets;
    badOffsets.types = {10};
    badOffsets.connectivity = {0, 1, 2, 3};
    badOffsets.offsets = {0, 7};
    EXPECT_NE(errorOf([&] { addVtkCells(m, badOffsets, "f.vtu"); }).find("past the 4 connectivity"),
              std::string::npos);
    VtkCells flat;
    flat.types = {5, 9};
    flat.connectivity = {0, 1, 2, 0, 1, 2, 3};
    flat.offsets = {0, 3, 7};
    EXPECT_EQ(errorOf([&] { addVtkCells(m, flat, "f.vtu"); }),
              "f.vtu: no cell is a linear solid (1 triangle, 1 quad); vmls renders tetra, "
              "hexahedron, voxel, wedge and pyramid cells, or the points of a file of vertices "
              "only");
}

}  // namespace
}  // namespace vmls
