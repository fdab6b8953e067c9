// Tests of the mesh module: the readers on the shared files, the .node/.ele writer round trip,
// scattered points, boundary faces, bad input (each error names the file and the problem), and
// meshing with TetGen (the box of a regular volume, a torus).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/scene_file.h"
#include "mesh/mesh_io.h"
#include "mesh/mesher.h"
#include "mesh/tet_mesh.h"
#include "reference/reconstruction.h"
#include "scene/grid_loading.h"
#include "volume/regular_grid.h"

namespace fs = std::filesystem;
using namespace vmls;

namespace {

const fs::path kShared = fs::path(VMLS_SHARED_DATA);
const fs::path kSmall = kShared / "small_tet_meshes";
const fs::path kTorso = kShared / "utah_torso_tet" / "utahtorso_lowres_voltage_tets.vtk";

fs::path scratch() {
    fs::path d = fs::path(VMLS_TEST_OUT) / "mesh";
    fs::create_directories(d);
    return d;
}

fs::path writeFile(const std::string& name, const std::string& text) {
    fs::path p = scratch() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

/// The message of the Error that f throws ("" when it throws none).
template <class F>
std::string errorOf(F f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

/// A legacy VTK ASCII file with the given points, tets and point values.
std::string vtk(const std::vector<dvec3>& p, const std::vector<Tet>& t,
                const std::vector<std::string>& v,
                int cellType = 10) {
    std::string s = "# vtk DataFile Version 3.0\ntest\nASCII\nDATASET UNSTRUCTURED_GRID\n";
    s += cat("POINTS ", p.size(), " double\n");
    for (const dvec3& x : p) s += cat(x.x, " ", x.y, " ", x.z, "\n");
    s += cat("CELLS ", t.size(), " ", 5 * t.size(), "\n");
    for (const Tet& c : t) s += cat("4 ", c[0], " ", c[1], " ", c[2], " ", c[3], "\n");
    s += cat("CELL_TYPES ", t.size(), "\n");
    for (size_t i = 0; i < t.size(); ++i) s += cat(cellType, "\n");
    s += cat("POINT_DATA ", p.size(), "\nSCALARS f float 1\nLOOKUP_TABLE default\n");
    for (const auto& x : v) s += x + "\n";
    return s;
}

const std::vector<dvec3> kTetPoints = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

/// Cube [0,1]^3 split into 6 tets around the diagonal 0-7 (Kuhn), all positive.
TetMesh cube() {
    TetMesh m;
    for (int c = 0; c < 8; ++c) m.points.emplace_back(c & 1, (c >> 1) & 1, (c >> 2) & 1);
    m.values.assign(8, 0.0);
    const uint32_t paths[6][2] = {{1, 3}, {1, 5}, {2, 3}, {2, 6}, {4, 5}, {4, 6}};
    for (const auto& q : paths) {
        Tet t{0, q[0], q[1], 7};
        if (tetVolume(m, t) < 0) std::swap(t[1], t[2]);
        m.tets.push_back(t);
    }
    m.file = "cube";
    return m;
}

/// Every boundary face points away from `inside` (a point inside a star-shaped mesh).
void expectOutward(const TetMesh& m, const std::vector<Tri>& faces, const dvec3& inside) {
    for (const Tri& f : faces)
        EXPECT_LT(signedVolume(m.points[f[0]], m.points[f[1]], m.points[f[2]], inside), 0.0);
}

std::map<std::pair<uint32_t, uint32_t>, int> edgeUse(const std::vector<Tri>& faces) {
    std::map<std::pair<uint32_t, uint32_t>, int> use;
    for (const Tri& f : faces)
        for (int e = 0; e < 3; ++e)
            ++use[std::minmax(f[e], f[(e + 1) % 3])];
    return use;
}

// ---- readers on the shared files

TEST(MeshRead, TetraMeshAsciiVtk) {
    testing::internal::CaptureStderr();
    TetMesh m = readMesh(kSmall / "tetraMesh.vtk");
    std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(m.points.size(), 55u);
    EXPECT_EQ(m.tets.size(), 160u);
    EXPECT_EQ(m.format, "vtk ascii");
    EXPECT_EQ(m.valueName, "scalars");
    // The README: orientation is mixed, 80 and 80; validate() reorients and says so.
    EXPECT_EQ(m.invertedFixed, 80u);
    EXPECT_NE(err.find("80 of 160 tets were inverted"), std::string::npos) << err;
    for (const Tet& t : m.tets) EXPECT_GT(tetVolume(m, t), 0.0);
    auto [lo, hi] = std::minmax_element(m.values.begin(), m.values.end());
    EXPECT_EQ(*lo, 0.0);
    EXPECT_EQ(*hi, 4.0);
}

// VTK writes the data set's own FIELD data (time values, metadata) after DATASET, before POINTS:
// the reader reads past it, ASCII and BINARY (big-endian doubles and ints, and strings).
TEST(MeshRead, DatasetFieldDataBeforePoints) {
    const std::string dataset = "DATASET UNSTRUCTURED_GRID\n";
    std::string ascii = vtk(kTetPoints, {{0, 1, 2, 3}}, {"0", "1", "2", "3"});
    ascii.insert(ascii.find(dataset) + dataset.size(),
                 "FIELD FieldData 3\nTimeValue 1 1 double\n0.25\nCycle 2 1 int\n3 4\n"
                 "Names 1 2 string\nfirst\nwritten%20by%20VTK\n");
    const TetMesh a = readMesh(writeFile("dataset_field.vtk", ascii));
    EXPECT_EQ(a.points.size(), 4u);
    EXPECT_EQ(a.values, (std::vector<double>{0, 1, 2, 3}));

    std::ifstream in(kSmall / "CylinderLinear.vtk", std::ios::binary);
    std::string binary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = binary.find(dataset);
    ASSERT_NE(at, std::string::npos);
    std::string field = "FIELD FieldData 3\nTimeValue 1 1 double\n";
    const unsigned char time[8] = {0x3f, 0xd0, 0, 0, 0, 0, 0, 0};  // 0.25, big-endian
    field.append(reinterpret_cast<const char*>(time), 8);
    field += "\nCycle 2 1 int\n";
    const unsigned char cycle[8] = {0, 0, 0, 3, 0, 0, 0, 4};
    field.append(reinterpret_cast<const char*>(cycle), 8);
    // Strings: a length with its size in the top two bits (0xc0 | n: one byte), then the bytes.
    field += "\nNames 1 2 string\n";
    field += char(0xc0 | 5);
    field += "first";
    field += char(0xc0 | 9);
    field += "a\nname\x01 x";
    field += "\n";
    binary.insert(at + dataset.size(), field);
    const TetMesh b = readMesh(writeFile("dataset_field_binary.vtk", binary));
    const TetMesh original = readMesh(kSmall / "CylinderLinear.vtk");
    EXPECT_EQ(b.points, original.points);
    EXPECT_EQ(b.tets, original.tets);
    EXPECT_EQ(b.values, original.values);
    EXPECT_EQ(b.valueName, original.valueName);
}

// The structured legacy data sets: STRUCTURED_POINTS keeps its geometry (scene/volume_data makes
// it a grid), RECTILINEAR_GRID gets its points from the coordinates, and readVtk (a mesh) refuses
// both by name.
TEST(MeshRead, StructuredLegacyDatasets) {
    const fs::path sp = writeFile("grid.vtk",
                                  "# vtk DataFile Version 2.0\ngrid\nASCII\nDATASET STRUCTURED_POINTS\n"
                                  "DIMENSIONS 3 2 2\nASPECT_RATIO 0.5 1 2\nORIGIN -1 0 4\n"
                                  "POINT_DATA 12\nSCALARS rho float 1\nLOOKUP_TABLE default\n"
                                  "0 1 2 3 4 5 6 7 8 9 10 11\n");
    const VtkDataset d = readVtkDataset(sp);
    EXPECT_EQ(d.type, "structured_points");
    EXPECT_EQ(d.dims, glm::uvec3(3, 2, 2));
    EXPECT_EQ(d.origin, dvec3(-1, 0, 4));
    EXPECT_EQ(d.spacing, dvec3(0.5, 1, 2));
    EXPECT_EQ(d.mesh.values.size(), 12u);
    EXPECT_EQ(d.mesh.values[11], 11.0);
    EXPECT_EQ(d.mesh.valueName, "rho");
    EXPECT_NE(errorOf([&] { readVtk(sp); }).find("DATASET structured_points is a regular grid"),
              std::string::npos);

    const fs::path rect = writeFile("rect.vtk",
                                    "# vtk DataFile Version 3.0\nr\nASCII\nDATASET RECTILINEAR_GRID\n"
                                    "DIMENSIONS 2 2 2\nX_COORDINATES 2 float\n0 1\n"
                                    "Y_COORDINATES 2 float\n0 3\nZ_COORDINATES 2 double\n-1 1\n"
                                    "POINT_DATA 8\nSCALARS f double\nLOOKUP_TABLE default\n"
                                    "0 1 2 3 4 5 6 7\n");
    const VtkDataset r = readVtkDataset(rect);
    ASSERT_EQ(r.mesh.points.size(), 8u);
    EXPECT_EQ(r.mesh.points[3], dvec3(1, 3, -1));  // i fastest
    EXPECT_EQ(r.mesh.points[4], dvec3(0, 0, 1));

    // Bad structured files: a value count that does not match DIMENSIONS, no DIMENSIONS, a
    // coordinate axis of the wrong length, cells in a structured set.
    const std::string head = "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n";
    EXPECT_NE(errorOf([&] {
                  readVtkDataset(writeFile("count.vtk", head + "DIMENSIONS 2 2 2\nPOINT_DATA 7\n"
                                                               "SCALARS f float\n0 1 2 3 4 5 6\n"));
              }).find("POINT_DATA 7 does not match DIMENSIONS 2 x 2 x 2"),
              std::string::npos);
    EXPECT_NE(errorOf([&] {
                  readVtkDataset(writeFile("nodims.vtk", head + "POINT_DATA 1\nSCALARS f float\n0\n"));
              }).find("without DIMENSIONS"),
              std::string::npos);
    EXPECT_NE(errorOf([&] {
                  readVtkDataset(writeFile(
                      "axis.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET RECTILINEAR_GRID\n"
                                  "DIMENSIONS 2 2 2\nX_COORDINATES 3 float\n0 1 2\n"
                                  "Y_COORDINATES 2 float\n0 1\nZ_COORDINATES 2 float\n0 1\n"
                                  "POINT_DATA 8\nSCALARS f float\n0 1 2 3 4 5 6 7\n"));
              }).find("X_COORDINATES has 3 values for DIMENSIONS 2"),
              std::string::npos);
    // A keyword read out of binary data is quoted printably.
    const std::string junk = errorOf([&] {
        readVtkDataset(writeFile("junk.vtk", head + std::string("DIMENSIONS 1 1 1\n\x01\xfe\x80k\n")));
    });
    EXPECT_NE(junk.find("unknown or unsupported keyword '\\x01\\xfe\\x80k'"), std::string::npos) << junk;
}

TEST(MeshRead, CylinderBinaryVtk) {
    TetMesh m = readMesh(kSmall / "CylinderLinear.vtk");
    EXPECT_EQ(m.points.size(), 465u);
    EXPECT_EQ(m.tets.size(), 1522u);
    EXPECT_EQ(m.format, "vtk binary");
    EXPECT_EQ(m.valueName, "vel_norm");  // the first one-component array (no SCALARS)
    EXPECT_EQ(m.invertedFixed, 0u);
    auto [lo, hi] = std::minmax_element(m.values.begin(), m.values.end());
    EXPECT_NEAR(*lo, 0.0, 1e-12);
    EXPECT_NEAR(*hi, 1.0044, 5e-5);
    Box b = boundingBox(m.points);
    EXPECT_NEAR(b.lo.x, -0.01, 1e-9);
    EXPECT_NEAR(b.hi.z, 0.1, 1e-9);

    // The vector array by name gives its norm, which is what vel_norm holds.
    MeshReadOptions o;
    o.arrayName = "velocity";
    TetMesh v = readMesh(kSmall / "CylinderLinear.vtk", o);
    EXPECT_EQ(v.valueName, "|velocity|");
    for (size_t i = 0; i < m.values.size(); ++i) EXPECT_NEAR(v.values[i], m.values[i], 1e-6);

    o.arrayName = "pressure";
    std::string e = errorOf([&] { readMesh(kSmall / "CylinderLinear.vtk", o); });
    EXPECT_NE(e.find("CylinderLinear.vtk"), std::string::npos) << e;
    EXPECT_NE(e.find("no point array named 'pressure'"), std::string::npos) << e;
    EXPECT_NE(e.find("vel_norm"), std::string::npos) << e;
}

TEST(MeshRead, UtahTorso) {
    TetMesh m = readMesh(kTorso);
    EXPECT_EQ(m.points.size(), 8278u);  // README: 8,278 vertices, 51,419 tets
    EXPECT_EQ(m.tets.size(), 51419u);
    EXPECT_EQ(m.valueName, "voltage");
    EXPECT_EQ(m.invertedFixed, 0u);  // README: all positively oriented
    auto [lo, hi] = std::minmax_element(m.values.begin(), m.values.end());
    EXPECT_NEAR(*lo, -5058.86, 0.01);
    EXPECT_NEAR(*hi, 1780.35, 0.01);
    Box b = boundingBox(m.points);
    EXPECT_NEAR(b.lo.x, -273.95, 0.01);
    EXPECT_NEAR(b.hi.x, 266.52, 0.01);
    EXPECT_NEAR(b.lo.z, 15.0, 0.01);
    EXPECT_NEAR(b.hi.z, 575.0, 0.01);
    std::vector<Tri> faces = boundaryFaces(m);
    EXPECT_EQ(faces.size(), 1500u);  // README: 1,500 boundary faces
    EXPECT_FALSE(findOddBoundaryEdge(faces).found);
    double nn = medianNearestNeighbourDistance(m.points);
    EXPECT_GT(nn, 1.0);
    EXPECT_LT(nn, 100.0);
}

// Renumbering in Morton order keeps every tet (its corners' positions and values, its
// orientation) and every one-ring, and puts neighbours in space near in memory.
TEST(MeshSort, SpatialOrderKeepsTheMesh) {
    TetMesh m = readMesh(kTorso);
    std::vector<std::vector<uint32_t>> rings = vertexRings(m);
    auto corners = [](const TetMesh& mesh, const Tet& t) {
        std::array<double, 16> c{};
        for (int k = 0; k < 4; ++k) {
            const dvec3& p = mesh.points[t[size_t(k)]];
            c[size_t(4 * k)] = p.x;
            c[size_t(4 * k + 1)] = p.y;
            c[size_t(4 * k + 2)] = p.z;
            c[size_t(4 * k + 3)] = mesh.values[t[size_t(k)]];
        }
        return c;
    };
    std::vector<std::array<double, 16>> before;
    double volume = 0.0;
    for (const Tet& t : m.tets) {
        before.push_back(corners(m, t));
        volume += tetVolume(m, t);
    }
    auto spread = [](const TetMesh& mesh) {  // mean distance between consecutive points
        double sum = 0.0;
        for (size_t i = 1; i < mesh.points.size(); ++i) sum += glm::length(mesh.points[i] - mesh.points[i - 1]);
        return sum / double(mesh.points.size() - 1);
    };
    const double spreadBefore = spread(m);
    TetMesh sorted = m;
    sortSpatially(sorted, &rings);
    ASSERT_EQ(sorted.points.size(), m.points.size());
    ASSERT_EQ(sorted.tets.size(), m.tets.size());
    std::vector<std::array<double, 16>> after;
    double volumeAfter = 0.0;
    for (const Tet& t : sorted.tets) {
        after.push_back(corners(sorted, t));
        volumeAfter += tetVolume(sorted, t);
    }
    std::sort(before.begin(), before.end());
    std::sort(after.begin(), after.end());
    EXPECT_EQ(before, after);  // the same tets, each with its corners in the same order
    EXPECT_NEAR(volumeAfter, volume, 1e-9 * std::abs(volume));
    EXPECT_EQ(rings, vertexRings(sorted));
    const double spreadAfter = spread(sorted);
    std::printf("torso: mean distance between consecutive vertices %.1f in the file, %.1f in Morton "
                "order\n", spreadBefore, spreadAfter);
    EXPECT_LT(spreadAfter, 0.5 * spreadBefore);
}

// ---- writer and TetGen loaders, scattered points

TEST(MeshIo, NodeEleRoundTrip) {
    TetMesh m = readMesh(kTorso);
    fs::path base = scratch() / "torso_roundtrip";
    auto written = writeTetGen(m, base);
    ASSERT_EQ(written.size(), 2u);
    for (const fs::path& start : {fs::path(base).concat(".ele"), fs::path(base).concat(".node")}) {
        TetMesh r = readMesh(start);
        EXPECT_EQ(r.format, "tetgen");
        ASSERT_EQ(r.points.size(), m.points.size());
        ASSERT_EQ(r.tets.size(), m.tets.size());
        for (size_t i = 0; i < m.points.size(); ++i) {
            EXPECT_EQ(r.points[i], m.points[i]);  // 17 digits: exact
            EXPECT_EQ(r.values[i], m.values[i]);
        }
        for (size_t t = 0; t < m.tets.size(); ++t) EXPECT_EQ(r.tets[t], m.tets[t]);
    }
}

TEST(MeshIo, TetGenOneBasedFile) {
    // TetGen's own convention starts at 1; the loader's firstnumber handles it.
    writeFile("one_based.node",
              "# comment\n4 3 1 0\n1 0 0 0 10\n2 1 0 0 11\n3 0 1 0 12\n4 0 0 1 13\n");
    writeFile("one_based.ele", "1 4 0\n1 1 2 3 4\n");
    TetMesh m = readMesh(scratch() / "one_based.ele");
    ASSERT_EQ(m.tets.size(), 1u);
    EXPECT_EQ(m.tets[0], (Tet{0, 1, 2, 3}));
    EXPECT_EQ(m.values[3], 13.0);
}

TEST(MeshIo, ScatteredXyzfAndNode) {
    fs::path p = writeFile("points.xyzf",
                           "# x y z f\n0 0 0 1.5\n\n1 0 0 2   # trailing\n0 1 0 -3e2\n"
                                          "0 0 1 +4\n");
    TetMesh m = readMesh(p);
    EXPECT_TRUE(m.scattered());
    ASSERT_EQ(m.points.size(), 4u);
    EXPECT_EQ(m.values[2], -300.0);
    EXPECT_EQ(m.points[3], dvec3(0, 0, 1));
    EXPECT_NEAR(medianNearestNeighbourDistance(m.points), 1.0, 1e-12);

    fs::path node = writeFile("cloud.node", "5 3 2 0\n0 0 0 0 7 1\n1 2 0 0 8 1\n2 0 2 0 9 1\n"
                                            "3 0 0 2 10 1\n4 1 1 1 11 1\n");
    TetMesh n = readMesh(node);
    EXPECT_TRUE(n.scattered());
    EXPECT_EQ(n.points.size(), 5u);
    EXPECT_EQ(n.values[4], 11.0);  // the first attribute
}

TEST(MeshIo, MedianNearestNeighbourOfAGrid) {
    std::vector<dvec3> p;
    for (int k = 0; k < 60; ++k)
        for (int j = 0; j < 60; ++j)
            for (int i = 0; i < 60; ++i) p.emplace_back(0.5 * i, 0.5 * j, 0.5 * k);
    EXPECT_DOUBLE_EQ(medianNearestNeighbourDistance(p), 0.5);
    // The k-d tree against brute force on a random subset.
    KdTree tree(p);
    for (size_t q : {size_t(0), size_t(12345), size_t(215999)}) {
        auto d = tree.nearestSquared(p[q] + dvec3(0.1, 0.07, 0.03), 3, uint32_t(q));
        std::vector<double> all;
        for (size_t i = 0; i < p.size(); ++i)
            if (i != q) {
                dvec3 x = p[i] - (p[q] + dvec3(0.1, 0.07, 0.03));
                all.push_back(glm::dot(x, x));
            }
        std::sort(all.begin(), all.end());
        for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(d[i], all[i]);
    }
}

// ---- boundary faces

TEST(MeshBoundary, SingleTetHasFourOutwardFaces) {
    for (bool flip : {false, true}) {
        TetMesh m;
        m.points = kTetPoints;
        m.values.assign(4, 0);
        m.tets = {flip ? Tet{0, 2, 1, 3} : Tet{0, 1, 2, 3}};
        auto faces = boundaryFaces(m);
        ASSERT_EQ(faces.size(), 4u);
        expectOutward(m, faces, dvec3(0.2));
    }
}

TEST(MeshBoundary, CubeHasTwelveOutwardTriangles) {
    TetMesh m = cube();
    validate(m, true);
    auto faces = boundaryFaces(m);
    ASSERT_EQ(faces.size(), 12u);
    expectOutward(m, faces, dvec3(0.5));
    for (auto [edge, n] : edgeUse(faces)) EXPECT_EQ(n, 2);
}

// ---- bad input: each error names the file and the problem

TEST(MeshBad, InvertedTetIsFixedAndCounted) {
    fs::path p = writeFile("inverted.vtk", vtk({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1,
                                               1}},
                                               {{0, 2, 1, 3}, {1, 2, 3, 4}}, {"0", "1", "2", "3", "4"}));
    testing::internal::CaptureStderr();
    TetMesh m = readMesh(p);
    std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(m.invertedFixed, 1u);
    EXPECT_NE(err.find("inverted.vtk"), std::string::npos) << err;
    EXPECT_NE(err.find("1 of 2 tets were inverted"), std::string::npos) << err;
    for (const Tet& t : m.tets) EXPECT_GT(tetVolume(m, t), 0.0);
}

TEST(MeshBad, ZeroVolumeTetIsRefused) {
    fs::path p = writeFile("flat.vtk", vtk({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}},
                                           {{0, 1, 2, 3}, {0, 1, 2, 4}}, {"0", "1", "2", "3", "4"}));
    std::string e = errorOf([&] { readMesh(p); });
    EXPECT_NE(e.find("flat.vtk"), std::string::npos) << e;
    EXPECT_NE(e.find("1 zero-volume tet"), std::string::npos) << e;
    EXPECT_NE(e.find("tet 1"), std::string::npos) << e;
}

TEST(MeshBad, IndexOutOfRange) {
    fs::path p = writeFile("bad_index.vtk", vtk(kTetPoints, {{0, 1, 2, 9}}, {"0", "1", "2", "3"}));
    std::string e = errorOf([&] { readMesh(p); });
    EXPECT_NE(e.find("bad_index.vtk"), std::string::npos) << e;
    EXPECT_NE(e.find("cell 0 (tetra) point 3 has index 9"), std::string::npos) << e;
    // The same in a .ele file (checked before TetGen's loader, with the line).
    writeFile("bad_index.node", "4 3 1 0\n0 0 0 0 1\n1 1 0 0 1\n2 0 1 0 1\n3 0 0 1 1\n");
    writeFile("bad_index.ele", "1 4 0\n0 0 1 2 7\n");
    e = errorOf([&] { readMesh(scratch() / "bad_index.ele"); });
    EXPECT_NE(e.find("bad_index.ele:2: tet 0 corner 3 has point index 7, but the points are "
                     "numbered 0 .. 3"),
              std::string::npos)
        << e;
}

TEST(MeshBad, DuplicatePoints) {
    fs::path p = writeFile("duplicate.vtk", vtk({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0,
                                                0}},
                                                {{0, 1, 2, 3}}, {"0", "1", "2", "3", "4"}));
    std::string e = errorOf([&] { readMesh(p); });
    EXPECT_NE(e.find("duplicate.vtk"), std::string::npos) << e;
    EXPECT_NE(e.find("1 duplicate point (the first: point 4 repeats point 1"),
              std::string::npos) << e;
}

TEST(MeshBad, NanValue) {
    fs::path p = writeFile("nan_value.vtk", vtk(kTetPoints, {{0, 1, 2, 3}}, {"0", "1", "nan",
                                                "3"}));
    std::string e = errorOf([&] { readMesh(p); });
    EXPECT_NE(e.find("nan_value.vtk"), std::string::npos) << e;
    EXPECT_NE(e.find("the value of point 2 is nan"), std::string::npos) << e;
    fs::path q = writeFile("inf_point.xyzf", "0 0 0 1\n1 0 inf 2\n");
    e = errorOf([&] { readMesh(q); });
    EXPECT_NE(e.find("inf_point.xyzf: point 1 has a non-finite coordinate"),
              std::string::npos) << e;
}

TEST(MeshBad, NonManifoldBoundary) {
    // Three tets on one triangle (0, 1, 2): a face may be in at most two tets.
    fs::path p = writeFile("nonmanifold.vtk",
                           vtk({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0.2, 0.2,
                               2}},
                               {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2, 5}},
                               {"0", "1", "2", "3", "4", "5"}));
    std::string e = errorOf([&] { readMesh(p); });
    EXPECT_NE(e.find("nonmanifold.vtk"), std::string::npos) << e;
    EXPECT_NE(e.find("non-manifold mesh: the face (0, 1, 2) is shared by 3 tets"),
              std::string::npos)
        << e;
    // An open surface (one triangle) has edges in one face each: odd, named.
    OddEdge odd = findOddBoundaryEdge({{0, 1, 2}});
    EXPECT_TRUE(odd.found);
    EXPECT_EQ(odd.faces, 1u);
    Surface open;
    open.points = kTetPoints;
    open.triangles = {{0, 1, 2}, {0, 1, 3}, {1, 2, 3}};
    open.file = "open.off";
    e = errorOf([&] { meshSurface(open, {}); });
    EXPECT_NE(e.find("open.off: the surface is not closed: edge"), std::string::npos) << e;
}

TEST(MeshBad, EmptyMesh) {
    fs::path p = writeFile("empty.vtk",
                           "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                                        "POINTS 0 float\n");
    std::string e = errorOf([&] { readMesh(p); });
    EXPECT_NE(e.find("empty.vtk: the mesh is empty"), std::string::npos) << e;
    // Cells, but none a solid (VTK_QUAD = 9): nothing to render a volume from.
    fs::path q = writeFile("no_tets.vtk", vtk(kTetPoints, {{0, 1, 2, 3}}, {"0", "1", "2", "3"},
                                              9));
    e = errorOf([&] { readMesh(q); });
    EXPECT_NE(e.find("no_tets.vtk: no cell is a linear solid (1 quad)"),
              std::string::npos)
        << e;
    fs::path r = writeFile("empty.xyzf", "# nothing\n\n");
    e = errorOf([&] { readMesh(r); });
    EXPECT_NE(e.find("empty.xyzf: the mesh is empty"), std::string::npos) << e;
}

TEST(MeshBad, TruncatedBinaryVtk) {
    std::ifstream in(kSmall / "CylinderLinear.vtk", std::ios::binary);
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(data.size(), 60000u);
    for (size_t cut : {size_t(5000), size_t(30000), data.size() - 100}) {
        fs::path p = writeFile("truncated.vtk", data.substr(0, cut));
        std::string e = errorOf([&] { readMesh(p); });
        EXPECT_NE(e.find("truncated.vtk"), std::string::npos) << e;
        EXPECT_TRUE(e.find(": truncated") != std::string::npos ||
                    e.find("(truncated file?)") != std::string::npos)
            << e;
    }
}

TEST(MeshBad, MalformedAsciiNumber) {
    std::ifstream in(kSmall / "tetraMesh.vtk");
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t at = data.find("5.52579");  // the third point, line 9
    ASSERT_NE(at, std::string::npos);
    data.replace(at, 7, "5.5.579");
    fs::path p = writeFile("malformed.vtk", data);
    std::string e = errorOf([&] { readMesh(p); });
    EXPECT_NE(e.find("malformed.vtk:9: malformed number '5.5.579' in POINTS"),
              std::string::npos) << e;
    fs::path q = writeFile("malformed.xyzf", "0 0 0 1\n1 0 0 2x\n");
    e = errorOf([&] { readMesh(q); });
    EXPECT_NE(e.find("malformed.xyzf:2: malformed number '2x'"), std::string::npos) << e;
    fs::path r = writeFile("short_line.xyzf", "0 0 0 1\n1 0 0\n");
    e = errorOf([&] { readMesh(r); });
    EXPECT_NE(e.find("short_line.xyzf:2: expected 4 numbers"), std::string::npos) << e;
}

TEST(MeshBad, TruncatedOrMalformedTetGenFiles) {
    // TetGen's own loader reads past the end of these (a crash); the pre-check names them.
    writeFile("short.node", "4 3 1 0\n0 0 0 0 1\n1 1 0 0 1\n");
    std::string e = errorOf([&] { readMesh(scratch() / "short.node"); });
    EXPECT_NE(e.find("short.node: truncated: the header announces 4 points, but only 2 lines"),
              std::string::npos)
        << e;
    writeFile("short.ele", "3 4 0\n0 0 1 2 3\n");
    writeFile("short.node", "4 3 1 0\n0 0 0 0 1\n1 1 0 0 1\n2 0 1 0 1\n3 0 0 1 1\n");
    e = errorOf([&] { readMesh(scratch() / "short.ele"); });
    EXPECT_NE(e.find("short.ele: truncated: the header announces 3 tets"), std::string::npos) << e;
    writeFile("malformed.node", "4 3 1 0\n0 0 0 0 1\n1 1 0 0 1\n2 0 1.2.3 0 1\n3 0 0 1 1\n");
    e = errorOf([&] { readMesh(scratch() / "malformed.node"); });
    EXPECT_NE(e.find("malformed.node:4: malformed number '1.2.3'"), std::string::npos) << e;
}

TEST(MeshBad, NotAMeshFile) {
    fs::path p = writeFile("garbage.vtk", std::string("\x01\x02\x03 binary junk\n", 17));
    std::string e = errorOf([&] { readMesh(p); });
    EXPECT_NE(e.find("garbage.vtk: not a legacy VTK file"), std::string::npos) << e;
    e = errorOf([&] { readMesh(scratch() / "does_not_exist.vtk"); });
    EXPECT_NE(e.find("cannot open mesh file"), std::string::npos) << e;
    e = errorOf([&] { readMesh(scratch() / "x.obj"); });
    EXPECT_NE(e.find("unknown mesh format '.obj'"), std::string::npos) << e;
    // A huge announced count must fail cleanly, not allocate.
    fs::path q = writeFile("huge.vtk",
                           "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\n"
                                       "POINTS 4000000000000 double\n\x01\x02");
    e = errorOf([&] { readMesh(q); });
    EXPECT_NE(e.find("huge.vtk"), std::string::npos) << e;
}

// ---- meshing with TetGen

TEST(Mesher, BoxValuesAreTrilinearSamples) {
    Scene scene = loadScene(fs::path(VMLS_SOURCE_DIR) / "tests/data/ml_tiny.toml");
    RegularGrid grid = loadRegularGrid(scene.volume, scene.file);
    MeshingOptions o;
    o.targetTets = 5000;
    o.seedPoints = 50;
    TetMesh m = meshBox(grid.box(), o, "box", trilinearValue(grid), "trilinear");
    EXPECT_GT(m.tets.size(), 500u);
    EXPECT_LT(m.tets.size(), 50000u);
    MeshStats s = computeStats(m);
    Box b = grid.box();
    EXPECT_NEAR(s.totalVolume, (b.hi.x - b.lo.x) * (b.hi.y - b.lo.y) * (b.hi.z - b.lo.z), 1e-9);
    EXPECT_EQ(s.negativeVolume, 0u);
    EXPECT_LE(s.maxRadiusEdge, 1.414 * 1.2);  // TetGen meets q1.414 up to boundary effects
    for (size_t i = 0; i < m.points.size(); ++i)
        EXPECT_NEAR(m.values[i], trilinearGrid(grid, m.points[i]).value, 1e-12);
    // Written and read back, it is the same mesh.
    fs::path base = scratch() / "box";
    writeTetGen(m, base);
    TetMesh r = readMesh(fs::path(base).concat(".ele"));
    ASSERT_EQ(r.tets.size(), m.tets.size());
    for (size_t i = 0; i < m.points.size(); ++i) EXPECT_EQ(r.values[i], m.values[i]);
}

TEST(Mesher, TargetTetCountIsTheRightOrder) {
    Scene scene = loadScene(fs::path(VMLS_SOURCE_DIR) / "tests/data/ml_tiny.toml");
    RegularGrid grid = loadRegularGrid(scene.volume, scene.file);
    for (size_t n : {size_t(2000), size_t(20000)}) {
        MeshingOptions o;
        o.targetTets = n;
        TetMesh m = meshBox(grid.box(), o, "box", trilinearValue(grid), "trilinear");
        EXPECT_GT(double(m.tets.size()), 0.5 * double(n)) << n;
        EXPECT_LT(double(m.tets.size()), 2.0 * double(n)) << n;
    }
}

// The Delaunay mesh of a point set keeps every point, in order, and fills its convex hull (here
// a unit cube through its corners); duplicate points are an error naming the mesh.
TEST(Mesher, DelaunayOfPointsKeepsThemAndFillsTheHull) {
    std::vector<dvec3> points;
    for (int c = 0; c < 8; ++c) points.emplace_back(c & 1, (c >> 1) & 1, (c >> 2) & 1);
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    for (int i = 0; i < 500; ++i) points.emplace_back(u(rng), u(rng), u(rng));
    TetMesh m = delaunayMesh(points, "cloud");
    ASSERT_EQ(m.points, points);
    MeshStats s = computeStats(m);
    EXPECT_NEAR(s.totalVolume, 1.0, 1e-12);
    EXPECT_EQ(s.negativeVolume, 0u);
    std::vector<bool> used(points.size(), false);
    for (const Tet& t : m.tets)
        for (uint32_t v : t) used[v] = true;
    for (size_t i = 0; i < used.size(); ++i) EXPECT_TRUE(used[i]) << "point " << i;
    points.push_back(points[20]);
    std::string e = errorOf([&] { delaunayMesh(points, "twice"); });
    EXPECT_NE(e.find("twice"), std::string::npos) << e;
}

TEST(Mesher, TorusIsClosedNonconvexWithTheRightVolume) {
    const double R = 1.0, r = 0.4;
    Surface s = makeTorus(R, r, 64);
    for (auto [edge, n] : edgeUse(s.triangles)) EXPECT_EQ(n, 2);
    fs::path off = scratch() / "torus.off";
    writeOff(s, off);
    Surface back = readSurface(off);
    EXPECT_EQ(back.triangles, s.triangles);

    MeshingOptions o;
    o.maxVolume = 0.002;
    TetMesh m = meshSurface(back, o);
    applyField(m, namedField("torus", boundingBox(m.points), R), "torus");
    MeshStats st = computeStats(m);
    double exact = 2.0 * std::numbers::pi * std::numbers::pi * R * r * r;
    EXPECT_NEAR(st.totalVolume, exact, 0.03 * exact);
    EXPECT_GT(m.tets.size(), 1000u);
    auto faces = boundaryFaces(m);
    for (auto [edge, n] : edgeUse(faces)) EXPECT_EQ(n, 2);
    // Outward: the face normals point away from the core circle.
    for (const Tri& f : faces) {
        dvec3 a = m.points[f[0]], b = m.points[f[1]], c = m.points[f[2]];
        dvec3 centre = (a + b + c) / 3.0;
        dvec3 core = glm::normalize(dvec3(centre.x, centre.y, 0.0)) * R;
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), centre - core), 0.0);
    }
    // Nonconvex: the centre of the hole is inside the bounding box but in no tet.
    for (const Tet& t : m.tets) {
        const auto& p = m.points;
        dvec3 o0(0.0);
        bool inside = signedVolume(o0, p[t[1]], p[t[2]], p[t[3]]) >= 0 &&
                      signedVolume(p[t[0]], o0, p[t[2]], p[t[3]]) >= 0 &&
                      signedVolume(p[t[0]], p[t[1]], o0, p[t[3]]) >= 0 &&
                      signedVolume(p[t[0]], p[t[1]], p[t[2]], o0) >= 0;
        EXPECT_FALSE(inside);
    }
    // Field: distance to the core; at most r, except that the flat facets inside the hole bulge
    // past the circle of radius R - r by (R - r)(1 - cos(pi / segments)).
    EXPECT_GE(st.minValue, 0.0);
    EXPECT_LE(st.maxValue, r + (R - r) * (1.0 - std::cos(std::numbers::pi / 64)) + 1e-12);
    EXPECT_GT(st.maxValue, 0.99 * r);
}

TEST(Mesher, StlAsciiAndBinary) {
    Surface s = makeTorus(1.0, 0.3, 12);
    std::string ascii = "solid t\n";
    std::string binary(80, ' ');
    uint32_t n = uint32_t(s.triangles.size());
    binary.append(reinterpret_cast<const char*>(&n), 4);
    for (const Tri& t : s.triangles) {
        ascii += " facet normal 0 0 0\n  outer loop\n";
        float rec[12] = {};
        for (int k = 0; k < 3; ++k) {
            const dvec3& p = s.points[t[k]];
            ascii += cat("   vertex ", float(p.x), " ", float(p.y), " ", float(p.z), "\n");
            for (int a = 0; a < 3; ++a) rec[3 + 3 * k + a] = float(p[a]);
        }
        ascii += "  endloop\n endfacet\n";
        binary.append(reinterpret_cast<const char*>(rec), 48);
        binary.append(2, '\0');
    }
    ascii += "endsolid t\n";
    for (const auto& [name, text] : {std::pair{"t_ascii.stl", ascii}, std::pair{"t_bin.stl",
         binary}}) {
        Surface r = readSurface(writeFile(name, text));
        EXPECT_EQ(r.points.size(), s.points.size()) << name;  // corners merged
        EXPECT_EQ(r.triangles.size(), s.triangles.size()) << name;
        EXPECT_FALSE(findOddBoundaryEdge(r.triangles).found) << name;
    }
}

}  // namespace
