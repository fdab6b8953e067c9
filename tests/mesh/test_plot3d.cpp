// Tests of the PLOT3D reader and writer and of the curvilinear grid as a tet mesh: the blunt fin
// (its README's numbers), round trips of every layout, multi-block files (one block, the union,
// welded interfaces), IBLANK 0, 1, 2 and fringe values, folded cells, bad files (each error names
// the file and the problem), and the mesh's counts, closed boundary, volume and one-rings.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <random>
#include <string>

#include "core/error.h"
#include "hull/hull.h"
#include "mesh/curvilinear.h"
#include "mesh/plot3d.h"
#include "mesh/tet_mesh.h"
#include "points/ellipsoid_supports.h"
#include "points/octree.h"
#include "reference/mls_reference.h"

namespace fs = std::filesystem;
using namespace vmls;

namespace {

const fs::path kFin = fs::path(VMLS_SHARED_DATA) / "bluntfin_plot3d";
const fs::path kFinXyz = kFin / "bluntfinxyz.bin";
const fs::path kFinQ = kFin / "bluntfinq.bin";
constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

fs::path scratch() {
    fs::path d = fs::path(VMLS_TEST_OUT) / "plot3d";
    fs::create_directories(d);
    return d;
}

/// Passes when f throws an Error whose message contains every one of parts.
template <class F>
testing::AssertionResult failsWith(F f, std::initializer_list<std::string> parts) {
    try {
        f();
    } catch (const Error& e) {
        const std::string m = e.what();
        for (const std::string& part : parts)
            if (m.find(part) == std::string::npos)
                return testing::AssertionFailure() << "the message lacks '" << part << "': " << m;
        return testing::AssertionSuccess();
    }
    return testing::AssertionFailure() << "no vmls::Error was thrown";
}

/// A small warped grid and its q arrays, all values exact in float32 so round trips compare
/// with ==. The warp keeps every cell's Jacobian positive.
struct Synthetic {
    uvec3 dims;
    std::vector<dvec3> points;
    std::array<std::vector<double>, 5> q;
};
Synthetic synthetic(uvec3 dims = {5, 4, 3}) {
    Synthetic s{dims, {}, {}};
    for (uint32_t k = 0; k < dims.z; ++k)
        for (uint32_t j = 0; j < dims.y; ++j)
            for (uint32_t i = 0; i < dims.x; ++i) {
                s.points.emplace_back(i + 0.125 * j, j + 0.0625 * i * k, k + 0.125 * i);
                s.q[0].push_back(1.0 + 0.25 * i + 0.125 * j + 0.0625 * k);
                s.q[1].push_back(0.5 + 0.125 * k);
                s.q[2].push_back(-0.25 + 0.0625 * i);
                s.q[3].push_back(0.125 * j);
                s.q[4].push_back(4.0 + 0.5 * i);
            }
    return s;
}

/// Writes s as name_xyz.bin and name_q.bin (big-endian float32 unless told) in scratch().
std::pair<fs::path, fs::path> writeSynthetic(const std::string& name, const Synthetic& s,
                                             const std::vector<int32_t>& blank = {},
                                             Plot3dLayout layout = {}) {
    fs::path xyz = scratch() / (name + "_xyz.bin"), q = scratch() / (name + "_q.bin");
    layout.iblank = layout.iblank || !blank.empty();
    writePlot3d(xyz, q, s.dims, s.points, blank, s.q, layout, 0.75, 2.5, 1e6, 0.125);
    return {xyz, q};
}

void appendBytes(const fs::path& file, const std::string& bytes) {
    std::ofstream(file, std::ios::binary | std::ios::app) << bytes;
}

/// (a, b, c) / 6 summed over a closed outward surface: the volume it encloses.
double enclosedVolume(const TetMesh& m, const std::vector<Tri>& faces) {
    double v = 0.0;
    for (const Tri& f : faces)
        v += glm::dot(m.points[f[0]], glm::cross(m.points[f[1]], m.points[f[2]])) / 6.0;
    return v;
}

/// The hull of a mesh's boundary faces, as the renderer builds it.
HullSurface hullOf(const TetMesh& m, const std::vector<Tri>& faces) {
    HullSurface h;
    h.vertices = m.points;
    for (const Tri& f : faces) h.triangles.emplace_back(f[0], f[1], f[2]);
    return h;
}

double meshVolume(const TetMesh& m) {
    double v = 0.0;
    for (const Tet& t : m.tets) v += tetVolume(m, t);
    return v;
}

// ---- the blunt fin

TEST(Plot3dRead, BluntFin) {
    CurvilinearGrid g = readPlot3d(kFinXyz, kFinQ, "density");
    EXPECT_EQ(g.dims, uvec3(40, 32, 32));
    EXPECT_EQ(g.points.size(), 40960u);
    EXPECT_EQ(g.format, "plot3d big-endian float32, no iblank");
    EXPECT_EQ(g.valueName, "density");
    EXPECT_TRUE(g.blank.empty());
    EXPECT_NEAR(g.mach, 2.95, 1e-6);  // README: fsmach, alpha, re, time = 2.95, 0, 2.1e6, 1.3911
    EXPECT_EQ(g.alpha, 0.0);
    EXPECT_NEAR(g.reynolds, 2.1e6, 1.0);
    EXPECT_NEAR(g.time, 1.3911, 1e-5);
    Box b = boundingBox(g.points);
    EXPECT_NEAR(b.lo.x, -7.8157, 1e-4);
    EXPECT_NEAR(b.hi.x, 14.3622, 1e-4);
    EXPECT_NEAR(b.lo.y, 0.0, 1e-4);
    EXPECT_NEAR(b.hi.y, 8.3276, 1e-4);
    EXPECT_NEAR(b.lo.z, 0.0, 1e-4);
    EXPECT_NEAR(b.hi.z, 5.7243, 1e-4);
    auto [lo, hi] = std::minmax_element(g.values.begin(), g.values.end());
    EXPECT_NEAR(*lo, 0.1926, 1e-4);
    EXPECT_NEAR(*hi, 4.9775, 1e-4);

    // Derived variables against the README's formula, from the raw arrays.
    std::array<std::vector<double>, 5> q;
    const char* raw[5] = {"density", "momentum_x", "momentum_y", "momentum_z", "energy"};
    for (int a = 0; a < 5; ++a) q[a] = readPlot3d(kFinXyz, kFinQ, raw[a]).values;
    auto [uLo, uHi] = std::minmax_element(q[1].begin(), q[1].end());
    EXPECT_NEAR(*uLo, -2.1835, 1e-4);
    EXPECT_NEAR(*uHi, 5.7903, 1e-4);
    auto [eLo, eHi] = std::minmax_element(q[4].begin(), q[4].end());
    EXPECT_NEAR(*eLo, 0.7690, 1e-4);
    EXPECT_NEAR(*eHi, 25.161, 1e-3);
    CurvilinearGrid p = readPlot3d(kFinXyz, kFinQ, "pressure");
    CurvilinearGrid mach = readPlot3d(kFinXyz, kFinQ, "mach");
    CurvilinearGrid speed = readPlot3d(kFinXyz, kFinQ, "velocity");
    EXPECT_EQ(p.valueName, "pressure");
    EXPECT_GT(*std::min_element(p.values.begin(), p.values.end()), 0.0);
    for (size_t i : {size_t(0), size_t(1234), g.index(20, 16, 16), g.index(39, 31, 31)}) {
        SCOPED_TRACE(i);
        const dvec3 m(q[1][i], q[2][i], q[3][i]);
        const double rho = q[0][i], pressure = 0.4 * (q[4][i] - 0.5 * glm::dot(m, m) / rho);
        EXPECT_NEAR(p.values[i], pressure, 1e-12 * std::abs(pressure));
        EXPECT_NEAR(speed.values[i], glm::length(m) / rho, 1e-12);
        EXPECT_NEAR(mach.values[i], glm::length(m) / rho / std::sqrt(1.4 * pressure / rho), 1e-12);
    }
}

TEST(Plot3dMesh, BluntFin) {
    const CurvilinearGrid g = readPlot3d(kFinXyz, kFinQ, "density");
    CurvilinearMesh c = tetrahedralize(g);
    TetMesh& m = c.mesh;
    // README: 39 exact duplicates, 37,479 cells of 5 tets. Points (i, 1, 0) weld onto (i, 0, 0)
    // for i = 1 .. 39: cells 1 .. 38 of that row lose 2 tets each (their bottom face collapses
    // to an edge, leaving a prism of 3), cell 0 (one collapsed corner) loses 1; none is flat.
    EXPECT_EQ(c.cells, 37479u);
    EXPECT_EQ(c.weldedPoints, 39u);
    EXPECT_EQ(c.blankedPoints, 0u);
    EXPECT_EQ(m.points.size(), 40921u);
    EXPECT_EQ(c.droppedTets, 38u * 2u + 1u);
    EXPECT_EQ(m.tets.size(), 37479u * 5u - 77u);
    for (uint32_t i = 1; i < 40; ++i)
        EXPECT_EQ(c.vertexOf[g.index(i, 1, 0)], c.vertexOf[g.index(i, 0, 0)]) << i;
    EXPECT_EQ(m.file, kFinXyz);
    EXPECT_EQ(m.format, "plot3d big-endian float32, no iblank");
    EXPECT_EQ(m.valueName, "density");
    EXPECT_EQ(m.invertedFixed, 0u);  // tetrahedralize orients every tet itself

    ValidationReport r = validate(m, true);
    EXPECT_EQ(r.inverted, 0u);
    std::vector<Tri> faces = boundaryFaces(m);
    EXPECT_EQ(r.boundaryFaces, faces.size());
    EXPECT_FALSE(findOddBoundaryEdge(faces).found);
    EXPECT_LE(maxFacesPerEdge(faces), 4u);
    // The outer faces of a 40x32x32 grid are 2 (39*31 + 39*31 + 31*31) quads of 2 triangles,
    // less the 2 x 39 triangles of the collapsed k = 0 quads of the row j = 0.
    EXPECT_EQ(faces.size(), 4u * (39 * 31 + 39 * 31 + 31 * 31) - 2u * 39u);
    const double inside = meshVolume(m), enclosed = enclosedVolume(m, faces);
    EXPECT_GT(inside, 0.0);
    EXPECT_GT(enclosed, 0.0);
    EXPECT_NEAR(enclosed, inside, 1e-9 * inside);
    std::cout << "blunt fin: " << m.points.size() << " vertices, " << m.tets.size() << " tets, "
              << c.droppedTets << " dropped, " << c.weldedPoints << " welded, " << faces.size()
              << " boundary faces, volume " << inside << "\n";

    // Welded points share a vertex at their position, whose value is the mean of theirs.
    std::vector<double> sum(m.points.size(), 0.0);
    std::vector<size_t> count(m.points.size(), 0);
    for (size_t p = 0; p < g.points.size(); ++p) {
        const uint32_t v = c.vertexOf[p];
        ASSERT_NE(v, kNone);
        EXPECT_EQ(m.points[v], g.points[p]);
        sum[v] += g.values[p];
        ++count[v];
    }
    size_t merged = 0;
    for (size_t v = 0; v < m.points.size(); ++v) {
        merged += count[v] - 1;
        EXPECT_NEAR(m.values[v], sum[v] / double(count[v]), 1e-12);
    }
    EXPECT_EQ(merged, c.weldedPoints);
}

// ---- layouts

TEST(Plot3dRead, RoundTripEveryLayout) {
    const Synthetic s = synthetic();
    std::vector<int32_t> blank(s.points.size(), 1);
    blank[7] = 0;
    blank[11] = 2;   // a solid wall point: used
    blank[13] = -3;  // a fringe point interpolated from grid 3: used
    for (int bits = 0; bits < 32; ++bits) {
        Plot3dLayout l{(bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0, (bits & 8) != 0,
                       (bits & 16) != 0};
        SCOPED_TRACE(cat("layout ", bits));
        auto [xyz, q] =
            writeSynthetic(cat("layout", bits), s, l.iblank ? blank : std::vector<int32_t>{}, l);
        std::string expect = cat("plot3d ", l.bigEndian ? "big" : "little", "-endian ",
                                 l.doublePrecision ? "float64" : "float32",
                                 l.iblank ? ", iblank" : ", no iblank",
                                 l.fortranRecords ? ", fortran records" : "",
                                 l.blockCount ? ", block count" : "");
        const char* names[5] = {"density", "momentum_x", "momentum_y", "momentum_z", "energy"};
        for (int a = 0; a < 5; ++a) {
            CurvilinearGrid g = readPlot3d(xyz, q, names[a]);
            EXPECT_EQ(g.format, expect);
            EXPECT_EQ(g.dims, s.dims);
            EXPECT_EQ(g.points, s.points);
            EXPECT_EQ(g.values, s.q[a]) << names[a];
            EXPECT_EQ(g.mach, 0.75);
            EXPECT_EQ(g.alpha, 2.5);
            EXPECT_EQ(g.reynolds, 1e6);
            EXPECT_EQ(g.time, 0.125);
            ASSERT_EQ(g.blank.size(), l.iblank ? s.points.size() : 0u);
            for (size_t p = 0; p < g.blank.size(); ++p) EXPECT_EQ(g.blank[p], blank[p]);
        }
    }
}

TEST(Plot3dRead, PrecisionsMayDifferAndZeroPaddingIsIgnored) {
    const Synthetic s = synthetic();
    auto [xyz, q] = writeSynthetic("mixed", s);
    Plot3dLayout dbl;
    dbl.doublePrecision = true;
    writePlot3d(scratch() / "unused_xyz.bin", q, s.dims, s.points, {}, s.q, dbl);
    appendBytes(q, std::string(100, '\0'));
    CurvilinearGrid g = readPlot3d(xyz, q, "energy");
    EXPECT_EQ(g.format, "plot3d big-endian float32, no iblank; q file big-endian float64");
    EXPECT_EQ(g.values, s.q[4]);
}

// ---- IBLANK and the mesh of a synthetic grid

TEST(Plot3dMesh, InteriorRingHasSixNeighbours) {
    const Synthetic s = synthetic();
    auto [xyz, q] = writeSynthetic("rings", s);
    CurvilinearGrid g = readPlot3d(xyz, q, "density");
    CurvilinearMesh c = tetrahedralize(g);
    EXPECT_EQ(c.cells, 4u * 3u * 2u);
    EXPECT_EQ(c.mesh.points.size(), 60u);
    EXPECT_EQ(c.mesh.tets.size(), 5u * 24u);
    EXPECT_EQ(c.droppedTets, 0u);
    EXPECT_EQ(c.weldedPoints, 0u);
    // Conforming: the boundary is the grid's 2 (4*3 + 4*2 + 3*2) outer quads, 2 triangles each.
    const std::vector<Tri> faces = boundaryFaces(c.mesh);
    EXPECT_EQ(faces.size(), 104u);
    EXPECT_NEAR(meshVolume(c.mesh), enclosedVolume(c.mesh, faces), 1e-12);
    const uint32_t v = c.vertexOf[g.index(2, 1, 1)];
    std::vector<uint32_t> expect = {c.vertexOf[g.index(1, 1, 1)], c.vertexOf[g.index(3, 1, 1)],
                                    c.vertexOf[g.index(2, 0, 1)], c.vertexOf[g.index(2, 2, 1)],
                                    c.vertexOf[g.index(2, 1, 0)], c.vertexOf[g.index(2, 1, 2)]};
    std::sort(expect.begin(), expect.end());
    EXPECT_EQ(c.rings[v], expect);
    EXPECT_EQ(c.rings[c.vertexOf[g.index(0, 0, 0)]].size(), 3u);
    EXPECT_EQ(c.rings[c.vertexOf[g.index(4, 3, 2)]].size(), 3u);
}

TEST(Plot3dMesh, BlankedPointsAreLeftOut) {
    const Synthetic s = synthetic();
    CurvilinearGrid probe;
    probe.dims = s.dims;
    const size_t hole = probe.index(2, 1, 1);
    std::vector<int32_t> blank(s.points.size(), 1);
    blank[hole] = 0;
    auto [xyz, q] = writeSynthetic("blanked", s, blank);
    CurvilinearGrid g = readPlot3d(xyz, q, "density");
    EXPECT_FALSE(g.used(hole));
    CurvilinearMesh c = tetrahedralize(g);
    EXPECT_EQ(c.blankedPoints, 1u);
    EXPECT_EQ(c.vertexOf[hole], kNone);
    EXPECT_EQ(c.mesh.points.size(), 59u);
    EXPECT_EQ(std::count(c.mesh.points.begin(), c.mesh.points.end(), s.points[hole]), 0);
    EXPECT_EQ(c.cells, 24u - 8u);  // the 8 cells around the point
    EXPECT_EQ(c.mesh.tets.size(), 5u * 16u);
    // The ring of a neighbour loses the blanked point; every ring entry is a grid edge between
    // two used points, seen from both ends.
    EXPECT_EQ(c.rings[c.vertexOf[g.index(1, 1, 1)]].size(), 5u);
    size_t edges = 0, entries = 0;
    for (uint32_t k = 0; k < 3; ++k)
        for (uint32_t j = 0; j < 4; ++j)
            for (uint32_t i = 0; i < 5; ++i) {
                size_t p = g.index(i, j, k);
                if (!g.used(p)) continue;
                edges += (i + 1 < 5 && g.used(p + 1)) + (j + 1 < 4 && g.used(p + 5)) +
                         (k + 1 < 3 && g.used(p + 20));
            }
    for (const auto& ring : c.rings) entries += ring.size();
    EXPECT_EQ(entries, 2 * edges);
    const std::vector<Tri> faces = boundaryFaces(c.mesh);
    EXPECT_FALSE(findOddBoundaryEdge(faces).found);
    EXPECT_NEAR(meshVolume(c.mesh), enclosedVolume(c.mesh, faces), 1e-12);

    std::vector<int32_t> none(s.points.size(), 0);
    auto [xyz0, q0] = writeSynthetic("allblank", s, none);
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz0, q0, "density"); },
                          {"allblank_xyz.bin", "IBLANK blanks all 60 points"}));
}

// ---- bad files

TEST(Plot3dBad, MissingOrShortFile) {
    auto [xyz, q] = writeSynthetic("good", synthetic());
    EXPECT_TRUE(failsWith([&] { readPlot3d(scratch() / "no_such_xyz.bin", q, "density"); },
                          {"cannot open PLOT3D grid file", "no_such_xyz.bin"}));
    fs::path shortFile = scratch() / "short_xyz.bin";
    std::ofstream(shortFile, std::ios::binary) << std::string(8, '\1');
    EXPECT_TRUE(failsWith([&] { readPlot3d(shortFile, q, "density"); },
                          {"short_xyz.bin", "too short for a PLOT3D header", "has 8"}));
    fs::path zero = scratch() / "zero_xyz.bin";
    fs::copy_file(xyz, zero, fs::copy_options::overwrite_existing);
    std::fstream(zero, std::ios::binary | std::ios::in | std::ios::out).write("\0\0\0\0", 4);
    EXPECT_TRUE(failsWith([&] { readPlot3d(zero, q, "density"); },
                          {"zero_xyz.bin", "implausible PLOT3D dimensions 0x4x3"}));
}

TEST(Plot3dBad, TruncatedXyz) {
    auto [xyz, q] = writeSynthetic("trunc", synthetic());
    fs::resize_file(xyz, 700);
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q, "density"); },
                          {"trunc_xyz.bin is truncated: dims 5x4x3 need 732 bytes",
                           "the file has 700"}));
}

TEST(Plot3dBad, TruncatedQ) {
    auto [xyz, q] = writeSynthetic("truncq", synthetic());
    fs::resize_file(q, 1000);
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q, "density"); },
                          {"truncq_q.bin is truncated: dims 5x4x3 need 1228 bytes", "has 1000"}));
}

TEST(Plot3dBad, TrailingBytes) {
    auto [xyz, q] = writeSynthetic("tail", synthetic());
    appendBytes(q, std::string("\0\0\0\0\1\0", 6));
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q, "density"); },
                          {"tail_q.bin", "nonzero bytes after the data", "byte 1232 is not zero"}));
    // A grid file has nothing after its data, not even zeros.
    auto [xyz2, q2] = writeSynthetic("tailxyz", synthetic());
    appendBytes(xyz2, std::string(4, '\0'));
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz2, q2, "density"); },
                          {"tailxyz_xyz.bin", "736 bytes fit no layout of dims 5x4x3"}));
}

TEST(Plot3dBad, WrongDimensions) {
    auto [xyz, q] = writeSynthetic("dims", synthetic());
    writeSynthetic("dims_other", synthetic({5, 4, 2}));
    fs::path other = scratch() / "dims_other_q.bin";
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, other, "density"); },
                          {"dims_other_q.bin", "wrong dimensions: q file 5x4x2 but grid 5x4x3"}));
}

TEST(Plot3dBad, MixedEndianness) {
    const Synthetic s = synthetic();
    auto [xyz, q] = writeSynthetic("endian", s);
    Plot3dLayout little;
    little.bigEndian = false;
    fs::path leQ = scratch() / "endian_le_q.bin";
    writePlot3d(scratch() / "endian_le_xyz.bin", leQ, s.dims, s.points, {}, s.q, little);
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, leQ, "density"); },
                          {"endian_le_q.bin is little-endian but",
                           "endian_xyz.bin is big-endian"}));
}

TEST(Plot3dBad, UnknownVariable) {
    auto [xyz, q] = writeSynthetic("var", synthetic());
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q, "entropy"); },
                          {"var_q.bin", "unknown PLOT3D variable 'entropy'",
                           "density, momentum_x, momentum_y, momentum_z, energy, velocity, "
                           "pressure, mach"}));
}

TEST(Plot3dBad, NonFiniteCoordinateOrValue) {
    Synthetic s = synthetic();
    CurvilinearGrid probe;
    probe.dims = s.dims;
    s.points[probe.index(3, 2, 1)].y = std::nan("");
    auto [xyz, q] = writeSynthetic("nan", s);
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q, "density"); },
                          {"nan_xyz.bin", "point (i, j, k) = (3, 2, 1)",
                           "non-finite Y coordinate"}));
    // A NaN at a blanked point is no error: the point is not used.
    std::vector<int32_t> blank(s.points.size(), 1);
    blank[probe.index(3, 2, 1)] = 0;
    auto [xyzB, qB] = writeSynthetic("nan_blanked", s, blank);
    EXPECT_NO_THROW(readPlot3d(xyzB, qB, "density"));

    Synthetic t = synthetic();
    t.q[2][probe.index(1, 0, 2)] = std::numeric_limits<double>::infinity();
    auto [xyz2, q2] = writeSynthetic("inf", t);
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz2, q2, "density"); },
                          {"inf_q.bin", "point (i, j, k) = (1, 0, 2)", "non-finite rho*v"}));
}

TEST(Plot3dBad, NonPositiveDensityOrPressure) {
    Synthetic s = synthetic();
    CurvilinearGrid probe;
    probe.dims = s.dims;
    s.q[0][probe.index(4, 1, 2)] = -1.0;
    auto [xyz, q] = writeSynthetic("negrho", s);
    EXPECT_NO_THROW(readPlot3d(xyz, q, "density"));
    for (const char* v : {"pressure", "velocity", "mach"})
        EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q, v); },
                              {"negrho_q.bin", "density -1 at point (i, j, k) = (4, 1, 2)", v}));
    Synthetic t = synthetic();
    t.q[4][probe.index(0, 3, 0)] = 0.0;  // no internal energy left: p < 0
    auto [xyz2, q2] = writeSynthetic("negp", t);
    EXPECT_NO_THROW(readPlot3d(xyz2, q2, "velocity"));
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz2, q2, "mach"); },
                          {"negp_q.bin", "pressure", "at point (i, j, k) = (0, 3, 0)",
                           "is not positive"}));
}

TEST(Plot3dBad, BlockCountAbsurd) {
    // A block count of 2^31 - 1 in a file of 40 bytes: neither a block count nor dimensions.
    std::string bytes;
    auto i32 = [&](uint32_t v) {
        for (int s = 24; s >= 0; s -= 8) bytes += char((v >> s) & 0xff);
    };
    for (uint32_t v : {0x7fffffffu, 2u, 2u, 2u, 0u, 0u, 0u, 0u, 0u, 0u}) i32(v);
    fs::path xyz = scratch() / "absurd_xyz.bin";
    std::ofstream(xyz, std::ios::binary) << bytes;
    auto [unused, q] = writeSynthetic("absurd_good", synthetic());
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q, "density"); },
                          {"absurd_xyz.bin", "implausible PLOT3D dimensions",
                           "nor is it a block count: 2147483647 blocks need 25769803764 bytes"}));
}

// ---- multi-block files

/// Blocks cut out of one synthetic grid along i: block b holds the columns cuts[b] .. cuts[b+1]
/// (both ends; neighbouring blocks share that plane of points, or more when cuts overlap).
std::vector<Plot3dBlock> cutAlongI(const Synthetic& s,
                                   const std::vector<std::pair<uint32_t, uint32_t>>& ranges) {
    std::vector<Plot3dBlock> blocks;
    for (auto [lo, hi] : ranges) {
        Plot3dBlock b;
        b.dims = {hi - lo + 1, s.dims.y, s.dims.z};
        for (uint32_t k = 0; k < s.dims.z; ++k)
            for (uint32_t j = 0; j < s.dims.y; ++j)
                for (uint32_t i = lo; i <= hi; ++i) {
                    const size_t p = i + s.dims.x * (j + size_t(s.dims.y) * k);
                    b.points.push_back(s.points[p]);
                    for (int a = 0; a < 5; ++a) b.q[a].push_back(s.q[a][p]);
                }
        blocks.push_back(std::move(b));
    }
    return blocks;
}

std::pair<fs::path, fs::path> writeBlocks(const std::string& name,
                                          const std::vector<Plot3dBlock>& blocks,
                                          Plot3dLayout layout = {}) {
    fs::path xyz = scratch() / (name + "_xyz.bin"), q = scratch() / (name + "_q.bin");
    writePlot3d(xyz, q, blocks, layout, 0.75, 2.5, 1e6, 0.125);
    return {xyz, q};
}

TEST(Plot3dMultiBlock, RoundTripEveryLayout) {
    std::vector<Plot3dBlock> blocks = cutAlongI(synthetic(), {{0, 2}, {2, 4}});
    blocks.push_back(cutAlongI(synthetic({3, 2, 2}), {{0, 2}})[0]);
    for (Plot3dBlock& b : blocks) b.blank.assign(b.points.size(), 1);
    blocks[1].blank[3] = 0;
    blocks[1].blank[4] = 2;
    blocks[2].blank[1] = -1;
    for (int bits = 0; bits < 32; ++bits) {
        Plot3dLayout l{(bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0, (bits & 8) != 0,
                       (bits & 16) != 0};
        SCOPED_TRACE(cat("layout ", bits));
        auto [xyz, q] = writeBlocks(cat("mlayout", bits), blocks, l);
        const std::string expect =
            cat("plot3d ", l.bigEndian ? "big" : "little", "-endian ",
                l.doublePrecision ? "float64" : "float32", l.iblank ? ", iblank" : ", no iblank",
                l.fortranRecords ? ", fortran records" : "", ", block count, 3 blocks");
        const CurvilinearGrid all = readPlot3d(xyz, q, "momentum_x");
        EXPECT_EQ(all.format, expect);
        EXPECT_EQ(all.fileBlocks, 3u);
        ASSERT_EQ(all.moreBlocks.size(), 2u);
        for (uint32_t b = 0; b < 3; ++b) {
            SCOPED_TRACE(cat("block ", b + 1));
            const CurvilinearGrid& g = b == 0 ? all : all.moreBlocks[b - 1];
            const CurvilinearGrid one = readPlot3d(xyz, q, "momentum_x", b + 1);
            for (const CurvilinearGrid* r : {&g, &one}) {
                EXPECT_EQ(r->block, b + 1);
                EXPECT_EQ(r->dims, blocks[b].dims);
                EXPECT_EQ(r->points, blocks[b].points);
                EXPECT_EQ(r->values, blocks[b].q[1]);
                EXPECT_EQ(r->blank, l.iblank ? blocks[b].blank : std::vector<int32_t>{});
                EXPECT_EQ(r->mach, 0.75);
                EXPECT_EQ(r->time, 0.125);
            }
            EXPECT_TRUE(one.moreBlocks.empty());
            EXPECT_EQ(one.fileBlocks, 3u);
            EXPECT_EQ(one.format, expect);
        }
    }
}

TEST(Plot3dMultiBlock, UnionWeldsTheInterfaceIntoOneConformingMesh) {
    // The synthetic 5x4x3 grid as blocks i = 0..1 and 1..4: block 2's (0, j, k) is the grid's
    // (1, j, k), of the other parity, so block 2's split is mirrored to match at the interface.
    const Synthetic s = synthetic();
    for (uint32_t cut : {1u, 2u}) {
        SCOPED_TRACE(cat("cut at i = ", cut));
        auto [xyz, q] = writeBlocks(cat("union", cut), cutAlongI(s, {{0, cut}, {cut, 4}}));
        const CurvilinearGrid g = readPlot3d(xyz, q, "density");
        ASSERT_EQ(g.moreBlocks.size(), 1u);
        const CurvilinearMesh c = tetrahedralize(g);
        EXPECT_EQ(c.weldedPoints, 12u);  // the interface plane, 4 x 3 points
        EXPECT_EQ(c.mesh.points.size(), 60u);
        EXPECT_EQ(c.cells, 24u);
        EXPECT_EQ(c.mesh.tets.size(), 120u);
        EXPECT_EQ(c.foldedCells, 0u);
        EXPECT_EQ(c.duplicateCells, 0u);
        // Conforming: the same 104 outer triangles as the single-block grid, none inside.
        const std::vector<Tri> faces = boundaryFaces(c.mesh);
        EXPECT_EQ(faces.size(), 104u);
        EXPECT_NEAR(meshVolume(c.mesh), enclosedVolume(c.mesh, faces), 1e-12);
        // An interface point's ring has its neighbours from both blocks: 6 in the interior.
        const size_t second = g.points.size();  // block 2's grid indices follow block 1's
        const uint32_t v = c.vertexOf[g.index(cut, 1, 1)];
        EXPECT_EQ(c.vertexOf[second + g.moreBlocks[0].index(0, 1, 1)], v);
        EXPECT_EQ(c.rings[v].size(), 6u);
        EXPECT_NO_THROW(Hull(hullOf(c.mesh, faces), "union"));

        // One block alone: its own cells.
        const CurvilinearMesh one = tetrahedralize(readPlot3d(xyz, q, "density", 2));
        EXPECT_EQ(one.cells, (4u - cut) * 3u * 2u);
        EXPECT_EQ(one.weldedPoints, 0u);
    }
}

TEST(Plot3dMultiBlock, TheBluntFinInTwoBlocksIsTheSameMesh) {
    // The blunt fin cut at i = 19 into blocks i = 0..19 and 19..39 (written as a fixture for the
    // CLI too): the union welds the interface plane back and gives the single block's mesh.
    std::array<std::vector<double>, 5> q;
    const char* raw[5] = {"density", "momentum_x", "momentum_y", "momentum_z", "energy"};
    for (int a = 0; a < 5; ++a) q[a] = readPlot3d(kFinXyz, kFinQ, raw[a]).values;
    const CurvilinearGrid fin = readPlot3d(kFinXyz, kFinQ, "density");
    std::vector<Plot3dBlock> blocks;
    for (auto [lo, hi] : {std::pair<uint32_t, uint32_t>{0, 19}, {19, 39}}) {
        Plot3dBlock b;
        b.dims = {hi - lo + 1, fin.dims.y, fin.dims.z};
        for (uint32_t k = 0; k < fin.dims.z; ++k)
            for (uint32_t j = 0; j < fin.dims.y; ++j)
                for (uint32_t i = lo; i <= hi; ++i) {
                    b.points.push_back(fin.points[fin.index(i, j, k)]);
                    for (int a = 0; a < 5; ++a) b.q[a].push_back(q[a][fin.index(i, j, k)]);
                }
        blocks.push_back(std::move(b));
    }
    auto [xyz, qf] = writeBlocks("bluntfin_2blocks", blocks);
    const CurvilinearGrid g = readPlot3d(xyz, qf, "density");
    EXPECT_EQ(g.format, "plot3d big-endian float32, no iblank, block count, 2 blocks");
    const CurvilinearMesh whole = tetrahedralize(fin), both = tetrahedralize(g);
    EXPECT_EQ(both.weldedPoints, whole.weldedPoints + 32u * 32u);
    EXPECT_EQ(both.mesh.points.size(), whole.mesh.points.size());
    EXPECT_EQ(both.mesh.tets.size(), whole.mesh.tets.size());
    EXPECT_EQ(both.droppedTets, whole.droppedTets);
    const std::vector<Tri> faces = boundaryFaces(both.mesh);
    EXPECT_EQ(faces.size(), boundaryFaces(whole.mesh).size());
    EXPECT_NEAR(meshVolume(both.mesh), meshVolume(whole.mesh), 1e-9 * meshVolume(whole.mesh));
}

TEST(Plot3dMultiBlock, BlocksSharingACellLayerKeepItOnce) {
    // Blocks i = 0..2 and 1..4 share the cells between i = 1 and 2: 6 cells twice.
    auto [xyz, q] = writeBlocks("layer", cutAlongI(synthetic(), {{0, 2}, {1, 4}}));
    const CurvilinearMesh c = tetrahedralize(readPlot3d(xyz, q, "density"));
    EXPECT_EQ(c.weldedPoints, 24u);
    EXPECT_EQ(c.duplicateCells, 6u);
    EXPECT_EQ(c.mesh.tets.size(), 120u);
    EXPECT_EQ(boundaryFaces(c.mesh).size(), 104u);
}

TEST(Plot3dMultiBlock, OverlappingOversetBlocksAreTheirUnion) {
    // Block 2 is block 1 moved by half a cell: no point coincides; fringe points (-1) at its
    // first column are used, and the hull of the union is valid (two overlapping closed shells).
    const Synthetic s = synthetic();
    std::vector<Plot3dBlock> blocks = cutAlongI(s, {{0, 4}, {0, 4}});
    for (dvec3& x : blocks[1].points) x += dvec3(0.5, 0.25, 0.125);
    blocks[1].blank.assign(blocks[1].points.size(), 1);
    for (size_t p = 0; p < blocks[1].points.size(); p += 5) blocks[1].blank[p] = -1;
    Plot3dLayout layout;
    layout.iblank = true;
    auto [xyz, q] = writeBlocks("overset", blocks, layout);
    const CurvilinearGrid g = readPlot3d(xyz, q, "density");
    const CurvilinearMesh c = tetrahedralize(g);
    EXPECT_EQ(c.weldedPoints, 0u);
    EXPECT_EQ(c.blankedPoints, 0u);
    EXPECT_EQ(c.cells, 48u);
    EXPECT_EQ(c.mesh.tets.size(), 240u);
    const std::vector<Tri> faces = boundaryFaces(c.mesh);
    EXPECT_EQ(faces.size(), 208u);
    EXPECT_NO_THROW(Hull(hullOf(c.mesh, faces), "overset"));
}

TEST(Plot3dBad, MultiBlockBlockOutOfRange) {
    auto [xyz, q] = writeBlocks("range", cutAlongI(synthetic(), {{0, 2}, {2, 4}}));
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q, "density", 3); },
                          {"range_xyz.bin", "block = 3 but the file has 2 block(s)"}));
    EXPECT_NO_THROW(readPlot3d(xyz, q, "density", 2));
}

TEST(Plot3dBad, TruncatedMultiBlock) {
    auto [xyz, q] = writeBlocks("mtrunc", cutAlongI(synthetic(), {{0, 2}, {2, 4}}));
    // 4 + 24 bytes of header and 2 x 36 x 12 of coordinates: 892.
    fs::resize_file(xyz, 800);
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q, "density"); },
                          {"mtrunc_xyz.bin is truncated: dims 2 blocks 3x4x3, 3x4x3 need 892 "
                           "bytes, the file has 800"}));
    auto [xyz2, q2] = writeBlocks("mtruncq", cutAlongI(synthetic(), {{0, 2}, {2, 4}}));
    fs::resize_file(q2, 1000);
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz2, q2, "density"); },
                          {"mtruncq_q.bin is truncated: dims 2 blocks 3x4x3, 3x4x3 need",
                           "the file has 1000"}));
}

TEST(Plot3dBad, MultiBlockCountsOrDimsDiffer) {
    auto [xyz, q] = writeBlocks("mcount", cutAlongI(synthetic(), {{0, 2}, {2, 4}}));
    auto [xyz3, q3] = writeBlocks("mcount3", cutAlongI(synthetic(), {{0, 1}, {1, 2}, {2, 4}}));
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q3, "density"); },
                          {"mcount3_q.bin", "wrong block count: q file 3 block(s) but grid 2"}));
    auto [xyzD, qD] = writeBlocks("mdims", cutAlongI(synthetic(), {{0, 1}, {1, 4}}));
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, qD, "density"); },
                          {"mdims_q.bin",
                           "wrong dimensions: q file block 1 2x4x3 but grid 3x4x3"}));
}

// ---- IBLANK values other than 0 and 1

TEST(Plot3dMesh, WallAndFringePointsAreUsed) {
    const Synthetic s = synthetic();
    CurvilinearGrid probe;
    probe.dims = s.dims;
    std::vector<int32_t> blank(s.points.size(), 1);
    blank[probe.index(0, 0, 0)] = 2;   // a solid wall point
    blank[probe.index(2, 1, 1)] = -2;  // a fringe point, interpolated from grid 2
    blank[probe.index(4, 3, 2)] = -7;  // a fringe point naming a grid the file does not have
    auto [xyz, q] = writeSynthetic("fringe", s, blank);
    const CurvilinearGrid g = readPlot3d(xyz, q, "density");
    EXPECT_EQ(g.blank[probe.index(2, 1, 1)], -2);
    for (size_t p = 0; p < g.points.size(); ++p) EXPECT_TRUE(g.used(p)) << p;
    const CurvilinearMesh c = tetrahedralize(g);
    EXPECT_EQ(c.blankedPoints, 0u);
    EXPECT_EQ(c.cells, 24u);
    EXPECT_EQ(c.mesh.tets.size(), 120u);
    EXPECT_EQ(c.mesh.points.size(), 60u);
}

// ---- folded cells

/// The blunt fin with its last grid point (39, 31, 31) moved through its cell to the far side of
/// the opposite corner (38, 30, 30): that cell folds, the others stay as they were.
std::pair<fs::path, fs::path> writeFoldedFin() {
    CurvilinearGrid g = readPlot3d(kFinXyz, kFinQ, "density");
    std::array<std::vector<double>, 5> q;
    const char* raw[5] = {"density", "momentum_x", "momentum_y", "momentum_z", "energy"};
    for (int a = 0; a < 5; ++a) q[a] = readPlot3d(kFinXyz, kFinQ, raw[a]).values;
    dvec3& corner = g.points[g.index(39, 31, 31)];
    const dvec3 opposite = g.points[g.index(38, 30, 30)];
    corner = opposite + 0.5 * (opposite - corner);
    const fs::path xyz = scratch() / "bluntfin_folded_xyz.bin",
                   qf = scratch() / "bluntfin_folded_q.bin";
    writePlot3d(xyz, qf, g.dims, g.points, {}, q, {}, g.mach, g.alpha, g.reynolds, g.time);
    return {xyz, qf};
}

TEST(Plot3dMesh, AFoldedCellIsLeftOutWithAWarning) {
    auto [xyz, q] = writeFoldedFin();
    const CurvilinearGrid g = readPlot3d(xyz, q, "density");
    testing::internal::CaptureStderr();
    CurvilinearMesh c = tetrahedralize(g);
    const std::string warning = testing::internal::GetCapturedStderr();
    EXPECT_EQ(c.foldedCells, 1u);
    EXPECT_EQ(c.cells, 37479u);
    EXPECT_EQ(c.mesh.tets.size(), 37478u * 5u - 77u);
    EXPECT_EQ(c.foldedWhere, "block 1 (i, j, k) = (38, 30, 30)");
    EXPECT_NE(warning.find("bluntfin_folded_xyz.bin: 1 of 37479 cells are folded or inverted"),
              std::string::npos)
        << warning;
    EXPECT_NE(warning.find("block 1 (i, j, k) = (38, 30, 30)"), std::string::npos) << warning;
    // The moved point stays a sample; the mesh and its boundary are valid, and so is the hull
    // that rays use.
    EXPECT_EQ(c.mesh.points.size(), 40921u);
    EXPECT_NE(c.vertexOf[g.index(39, 31, 31)], kNone);
    const ValidationReport r = validate(c.mesh, true);
    EXPECT_EQ(r.inverted, 0u);
    const std::vector<Tri> faces = boundaryFaces(c.mesh);
    EXPECT_NO_THROW(Hull(hullOf(c.mesh, faces), "folded fin"));
    EXPECT_NEAR(meshVolume(c.mesh), enclosedVolume(c.mesh, faces), 1e-9 * meshVolume(c.mesh));
}

TEST(Plot3dBad, MostCellsFoldedIsRefused) {
    // Points in the wrong order (i and j coordinates swapped every other k plane): each cell
    // between two planes is turned inside out; that is no grid.
    Synthetic s = synthetic({4, 4, 4});
    for (size_t p = 0; p < s.points.size(); ++p)
        if ((p / 16) % 2 == 1) std::swap(s.points[p].x, s.points[p].y);
    auto [xyz, q] = writeSynthetic("mostfolded", s);
    EXPECT_TRUE(failsWith([&] { tetrahedralize(readPlot3d(xyz, q, "density")); },
                          {"mostfolded_xyz.bin", "cells are folded or inverted",
                           "no usable grid"}));
}

}  // namespace

// On the blunt fin's own cells (up to 100:1 near the walls) with a smooth analytic field that has
// a thin layer at the plate and the fin, as a flow does: ellipsoids fitted to the grid's
// one-rings reconstruct it better than balls of the same neighbour count.
TEST(Plot3dMesh, EllipsoidsBeatBallsOnTheBluntFinGrid) {
    const CurvilinearGrid g = readPlot3d(kFinXyz, kFinQ, "density");
    CurvilinearMesh c = tetrahedralize(g);
    auto field = [](const dvec3& x) {
        return std::tanh(x.z / 0.05) + 0.5 * std::tanh((x.y - 0.5) / 0.1) + 0.2 * std::sin(0.4 * x.x);
    };
    PointSet balls;
    balls.positions = c.mesh.points;
    for (const dvec3& x : balls.positions) balls.values.push_back(float(field(x)));
    PointSet ellipsoids = balls;
    assignSupports(balls, 1.2, 12);
    const SupportStats s = assignEllipsoids(ellipsoids, c.rings, {});
    const RedundantOctree ballTree = RedundantOctree::build(balls);
    const RedundantOctree ellipsoidTree = RedundantOctree::build(ellipsoids);
    ReconstructionParams params;
    double ballSq = 0.0, ellipsoidSq = 0.0;
    size_t ballFallbacks = 0, ellipsoidFallbacks = 0;
    const size_t n = 20000;
    for (const dvec3& x : pointsInTets(c.mesh, n, 51)) {
        const FieldSample b = mlsPoints(balls, ballTree, params, x);
        const FieldSample el = mlsPoints(ellipsoids, ellipsoidTree, params, x);
        ballSq += (b.value - field(x)) * (b.value - field(x));
        ellipsoidSq += (el.value - field(x)) * (el.value - field(x));
        ballFallbacks += b.fallback;
        ellipsoidFallbacks += el.fallback;
    }
    const double ballRms = std::sqrt(ballSq / double(n)), ellipsoidRms = std::sqrt(ellipsoidSq / double(n));
    std::printf("blunt fin grid, analytic layered field, 20000 points in cells: RMS error balls "
                "%.4g (%zu fallbacks), ellipsoids %.4g (%zu fallbacks), ratio %.3f; ellipsoid "
                "aspect mean %.1f; octree bytes balls %zu, ellipsoids %zu\n",
                ballRms, ballFallbacks, ellipsoidRms, ellipsoidFallbacks, ellipsoidRms / ballRms,
                s.meanAspect, ballTree.stats.bytes, ellipsoidTree.stats.bytes);
    EXPECT_LT(ellipsoidRms, 0.2 * ballRms);
    EXPECT_LT(ellipsoidFallbacks, ballFallbacks / 20);
}
