// Tests of the PLOT3D reader and writer and of the curvilinear grid as a tet mesh: the blunt fin
// (its README's numbers), round trips of every layout, IBLANK, bad files (each error names the
// file and the problem), and the mesh's counts, closed boundary, volume and one-rings.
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
                                             const std::vector<uint8_t>& blank = {},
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
    std::vector<uint8_t> blank(s.points.size(), 1);
    blank[7] = 0;
    blank[11] = 2;  // overset boundary: used
    for (int bits = 0; bits < 32; ++bits) {
        Plot3dLayout l{(bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0, (bits & 8) != 0,
                       (bits & 16) != 0};
        SCOPED_TRACE(cat("layout ", bits));
        auto [xyz, q] =
            writeSynthetic(cat("layout", bits), s, l.iblank ? blank : std::vector<uint8_t>{}, l);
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
            for (size_t p = 0; p < g.blank.size(); ++p) EXPECT_EQ(g.blank[p], blank[p] != 0);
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
    std::vector<uint8_t> blank(s.points.size(), 1);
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

    std::vector<uint8_t> none(s.points.size(), 0);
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
    std::vector<uint8_t> blank(s.points.size(), 1);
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

TEST(Plot3dBad, MultiBlock) {
    // Two blocks, 2x2x2 and 3x2x2, big-endian float32 without records: nblocks, dims, coordinates.
    std::string bytes;
    auto i32 = [&](uint32_t v) {
        for (int s = 24; s >= 0; s -= 8) bytes += char((v >> s) & 0xff);
    };
    for (uint32_t v : {2u, 2u, 2u, 2u, 3u, 2u, 2u}) i32(v);
    for (int p = 0; p < 3 * (8 + 12); ++p) i32(std::bit_cast<uint32_t>(float(p) * 0.5f));
    fs::path xyz = scratch() / "multi_xyz.bin";
    std::ofstream(xyz, std::ios::binary) << bytes;
    auto [unused, q] = writeSynthetic("multi_good", synthetic());
    EXPECT_TRUE(failsWith([&] { readPlot3d(xyz, q, "density"); },
                          {"multi_xyz.bin", "multi-block PLOT3D (2 blocks) is not supported"}));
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
