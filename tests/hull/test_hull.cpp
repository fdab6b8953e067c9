// The hull on the CPU: validation errors, the BVH against brute force, and the watertight
// intervals against analytic answers for random rays and rays aimed exactly at vertices and edges.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>

#include "core/progress.h"
#include "support/test_surfaces.h"
#include "hull_test_rays.h"
#include "hull/hull_bins.h"
#include "shared/hull_layout.h"

using namespace vmls;
using namespace vmls::testing;

namespace {

dvec3 randomUnit(std::mt19937& rng) {
    std::normal_distribution<double> n;
    return glm::normalize(dvec3(n(rng), n(rng), n(rng)));
}

std::string errorOf(const HullSurface& s) {
    try {
        Hull h(s, "test.off");
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

constexpr double kR = 1.0, kr = 0.4;

}  // namespace

TEST(HullValidate, OpenSurface) {
    HullSurface s = cubeSurface();
    s.triangles.pop_back();
    std::string e = errorOf(s);
    EXPECT_NE(std::string(e).find("test.off"), std::string::npos) << e;
    EXPECT_NE(std::string(e).find("open: 3 edge(s)"), std::string::npos) << e;
}

TEST(HullValidate, TouchingAlongAnEdgeIsAccepted) {
    // Two cubes touching along one edge only (as tets of a mesh may): that edge has four
    // triangles, two each way, and the in/out pairing still gives the right spans.
    const std::vector<glm::ivec3> voxels{{0, 0, 0}, {1, 1, 0}};
    Hull hull(voxelSurface(voxels));
    for (const dvec3& dir : {glm::normalize(dvec3(1.0, 1.0, 0.01)), glm::normalize(dvec3(1.0, 0.9, 0.2))}) {
        const dvec3 origin(-0.5, -0.45, 0.5);
        std::vector<Interval> got = hullIntervals(hull, origin, dir);
        std::vector<Interval> want = voxelIntervals(voxels, 1.0, origin, dir);
        ASSERT_EQ(got.size(), want.size());
        for (size_t i = 0; i < got.size(); ++i) {
            EXPECT_NEAR(got[i].tIn, want[i].tIn, 1e-9);
            EXPECT_NEAR(got[i].tOut, want[i].tOut, 1e-9);
        }
    }
}

TEST(HullValidate, InconsistentOrientation) {
    HullSurface s = cubeSurface();
    std::swap(s.triangles[3].y, s.triangles[3].z);
    std::string e = errorOf(s);
    EXPECT_NE(std::string(e).find("orientation is inconsistent: 3 edge(s)"), std::string::npos) << e;
}

TEST(HullValidate, InwardOrientation) {
    HullSurface s = torusSurface(kR, kr, 12, 6);
    for (auto& t : s.triangles) std::swap(t.y, t.z);
    EXPECT_NE(std::string(errorOf(s)).find("oriented inwards"), std::string::npos) << errorOf(s);
}

TEST(HullValidate, IndicesEmptyDegenerateNaN) {
    HullSurface s = cubeSurface();
    s.triangles[0].x = 8;
    EXPECT_NE(std::string(errorOf(s)).find("references vertex 8 but there are only 8"), std::string::npos) << errorOf(s);
    EXPECT_NE(std::string(errorOf(HullSurface{})).find("no triangles"), std::string::npos) << errorOf(HullSurface{});
    s = cubeSurface();
    s.triangles[0].y = s.triangles[0].x;
    EXPECT_NE(std::string(errorOf(s)).find("degenerate"), std::string::npos) << errorOf(s);
    s = cubeSurface();
    s.vertices[2].y = std::nan("");
    EXPECT_NE(std::string(errorOf(s)).find("vertex 2 is not finite"), std::string::npos) << errorOf(s);
    EXPECT_NO_THROW(Hull(torusSurface(kR, kr, 12, 6)));
    EXPECT_NO_THROW(Hull(icosphereSurface(1.0, 2)));
    EXPECT_NO_THROW(Hull(voxelSurface(uShapeVoxels())));
}

TEST(HullBox, BoundaryOfItsBoxOrNot) {
    // A cube, and two stacked voxels (a 1 x 1 x 2 box of 4 faces' worth more triangles): boxes.
    EXPECT_TRUE(isBoxBoundary(cubeSurface(), {dvec3(-1.0), dvec3(1.0)}));
    const HullSurface two = voxelSurface({{0, 0, 0}, {0, 0, 1}});
    EXPECT_TRUE(isBoxBoundary(two, {dvec3(0.0), dvec3(1.0, 1.0, 2.0)}));
    // Not: a larger box than the surface's, an L of three voxels (two triangles inside its box),
    // a torus, and the cube turned inside out (its volume negative).
    EXPECT_FALSE(isBoxBoundary(cubeSurface(), {dvec3(-1.0), dvec3(1.0, 1.0, 1.5)}));
    EXPECT_FALSE(isBoxBoundary(voxelSurface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}),
                               {dvec3(0.0), dvec3(2.0, 2.0, 1.0)}));
    EXPECT_FALSE(isBoxBoundary(torusSurface(1.0, 0.4, 24, 12), {dvec3(-1.4, -1.4, -0.4), dvec3(1.4, 1.4, 0.4)}));
    HullSurface inverted = cubeSurface();
    for (glm::uvec3& t : inverted.triangles) std::swap(t.y, t.z);
    EXPECT_FALSE(isBoxBoundary(inverted, {dvec3(-1.0), dvec3(1.0)}));
}

TEST(HullPairing, InsideOriginMergeAndZeroLength) {
    // Origin inside: the first crossing leaves.
    auto v = pairHits({{1.0, false, 0}, {2.0, true, 1}, {3.0, false, 2}});
    ASSERT_EQ(v.size(), 2u);
    EXPECT_EQ(v[0].tIn, 0.0);
    EXPECT_EQ(v[0].tOut, 1.0);
    // Touching components (leave and enter at 2) merge; a grazing enter+leave at 5 vanishes.
    v = pairHits({{1.0, true, 0}, {2.0, false, 1}, {2.0, true, 2}, {3.0, false, 3},
                  {5.0, false, 4}, {5.0, true, 5}});
    ASSERT_EQ(v.size(), 1u);
    EXPECT_EQ(v[0].tIn, 1.0);
    EXPECT_EQ(v[0].tOut, 3.0);
}

TEST(HullIntervals, CubeEqualsSlabs) {
    Hull hull(cubeSurface());
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    int rays = 20000, hits = 0, inside = 0;
    for (int i = 0; i < rays; ++i) {
        dvec3 o(u(rng), u(rng), u(rng)), d = randomUnit(rng);
        if (i % 4 == 0) o *= 0.3;  // many origins inside
        auto want = boxIntervals(dvec3(-1.0), dvec3(1.0), o, d);
        auto got = hullIntervals(hull, o, d);
        hits += !want.empty();
        inside += !want.empty() && want[0].tIn == 0.0;
        ASSERT_EQ(compareIntervals(got, want, 1e-12), "") << "ray " << i;
    }
    std::printf("cube: %d random rays, %d hit, %d from inside\n", rays, hits, inside);
    EXPECT_GT(hits, rays / 4);
    EXPECT_GT(inside, rays / 20);
}

TEST(HullIntervals, TorusEqualsAnalytic) {
    const uint32_t nu = 48, nv = 24;
    Hull hull(torusSurface(kR, kr, nu, nv));
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int rays = 20000, two = 0, inside = 0, brute = 0;
    for (int i = 0; i < rays; ++i) {
        dvec3 o(2.5 * u(rng), 2.5 * u(rng), 1.0 * u(rng)), d = randomUnit(rng);
        if (i % 3 == 0) d = glm::normalize(dvec3(u(rng), u(rng), 0.2 * u(rng)));  // through the hole
        auto want = torusIntervals(kR, kr, nu, nv, o, d);
        auto got = hullIntervals(hull, o, d);
        two += want.size() >= 2;
        inside += !want.empty() && want[0].tIn == 0.0;
        ASSERT_EQ(compareIntervals(got, want, 1e-9), "") << "ray " << i;
        if (i % 20 == 0) {
            auto a = hullHits(hull, o, d), b = hullHitsBruteForce(hull.surface(), o, d);
            ASSERT_EQ(a.size(), b.size()) << "BVH lost hits on ray " << i;
            ++brute;
        }
    }
    std::printf("torus %ux%u: %d random rays, %d with >= 2 intervals, %d from inside; %d checked "
                "against brute force\n", nu, nv, rays, two, inside, brute);
    EXPECT_GT(two, rays / 100);
    EXPECT_GT(inside, rays / 50);
}

TEST(HullIntervals, UShapeAndIcosphere) {
    auto voxels = uShapeVoxels();
    Hull u(voxelSurface(voxels));
    Hull sphere(icosphereSurface(1.0, 3));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> x(-1.0, 4.0);
    int nonconvex = 0;
    for (int i = 0; i < 10000; ++i) {
        dvec3 o(x(rng), x(rng), x(rng) * 0.5), d = randomUnit(rng);
        auto want = voxelIntervals(voxels, 1.0, o, d);
        nonconvex += want.size() >= 2;
        ASSERT_EQ(compareIntervals(hullIntervals(u, o, d), want, 1e-12), "") << "ray " << i;
        // Convex: at most one interval, and rays from outside cross an even number of times.
        dvec3 so = 3.0 * randomUnit(rng);
        auto hits = hullHits(sphere, so, d);
        ASSERT_EQ(hits.size() % 2, 0u);
        ASSERT_LE(pairHits(hits).size(), 1u);
    }
    std::printf("U shape: %d of 10000 rays with two or more intervals\n", nonconvex);
    EXPECT_GT(nonconvex, 100);
}

// Rays exactly through vertices and edge points, from 124 lattice directions: exact ties in the
// edge functions (projected coordinates exactly 0). No gaps (the intervals equal the analytic
// ones) and no doubles (no two crossings at one point in one direction).
TEST(HullWatertight, CubeAndUShapeVerticesAndEdges) {
    int rays = 0;
    for (int shape = 0; shape < 2; ++shape) {
        auto voxels = uShapeVoxels();
        HullSurface s = shape == 0 ? cubeSurface() : voxelSurface(voxels);
        Hull hull(s);
        for (const TestRay& r : aimedRays(s)) {
            auto hits = hullHits(hull, r.origin, r.dir);
            ASSERT_FALSE(depthInconsistent(hits)) << "shape " << shape << " ray " << rays;
            // Exact arithmetic here (small dyadic numbers), so the result is exactly that of the
            // symbolically perturbed ray: the origin moved by eps along the ray-space x axis and
            // eps^2 along y. Rays lying in a face plane are thus decided consistently.
            RaySpace space = makeRaySpace(r.origin, r.dir);
            dvec3 o = r.origin;
            o[space.kx] += 1e-7;
            o[space.ky] += 1e-11;
            // (The perturbed ray may cut a sliver of length ~1e-7 off a corner where the ray
            // itself only touches it, or pass a concave corner with a gap of ~1e-7: the mesh's
            // crossings there coincide, giving no interval or none of the gap.)
            auto want = coarse(shape == 0 ? boxIntervals(dvec3(-1.0), dvec3(1.0), o, r.dir)
                                              : voxelIntervals(voxels, 1.0, o, r.dir),
                                   1e-6);
            ASSERT_EQ(compareIntervals(pairHits(hits), want, 1e-6), "")
                << "shape " << shape << " origin " << r.origin.x << " " << r.origin.y << " "
                << r.origin.z << " dir " << r.dir.x << " " << r.dir.y << " " << r.dir.z;
            ++rays;
        }
    }
    std::printf("cube + U shape: %d rays aimed exactly at vertices and edge points\n", rays);
    EXPECT_GT(rays, 10000);
}

TEST(HullWatertight, TorusVerticesAndEdges) {
    const uint32_t nu = 16, nv = 8;
    // Vertices on a 2^-16 grid: targets, origins and directions are exact (in float too).
    HullSurface s = quantized(torusSurface(kR, kr, nu, nv), std::ldexp(1.0, -16));
    Hull hull(s);
    int rays = 0, compared = 0;
    for (const TestRay& r : aimedRays(s)) {
        auto hits = hullHits(hull, r.origin, r.dir);
        ASSERT_FALSE(depthInconsistent(hits)) << "ray " << rays;
        auto got = pairHits(hits);
        auto brute = pairHits(hullHitsBruteForce(s, r.origin, r.dir));
        ASSERT_EQ(compareIntervals(got, brute, 0.0), "") << "ray " << rays;
        // The analytic torus has the unquantized vertices (1.5e-5 away): compare what is longer
        // than the slivers that difference can make at grazing incidence.
        auto want = coarse(torusIntervals(kR, kr, nu, nv, r.origin, r.dir), 2e-3);
        auto mine = coarse(got, 2e-3);
        ASSERT_EQ(compareIntervals(mine, want, 2e-3), "") << "ray " << rays;
        compared += !want.empty();
        ++rays;
    }
    std::printf("torus %ux%u: %d rays aimed exactly at vertices and edge points, %d compared "
                "non-empty\n", nu, nv, rays, compared);
    EXPECT_GT(rays, 100000);
}

TEST(HullBvh, BuildFigures) {
    std::mt19937 rng(4);
    for (auto [nu, nv] : {std::pair<uint32_t, uint32_t>{100, 50}, {500, 100}, {1000, 500}}) {
        HullSurface s = torusSurface(kR, kr, nu, nv);
        double t0 = nowMs();
        Hull hull(s);
        double total = nowMs() - t0;
        const auto& st = hull.stats();
        std::printf("BVH of %zu triangles: build %.1f ms (SAH), validate %.1f ms, total %.1f ms; "
                    "%u nodes, %u leaves, depth %u, %.2f MB on the GPU (%zu B/triangle)\n",
                    s.triangles.size(), st.buildMs, st.validateMs, total, st.nodes, st.leaves,
                    st.depth, double(st.gpuBytes) / 1e6, st.gpuBytes / s.triangles.size());
        EXPECT_LE(st.depth, kHullMaxDepth);
        EXPECT_EQ(hull.gpuData().bytes(), st.gpuBytes);
        // The BVH finds what brute force finds.
        for (int i = 0; i < 20; ++i) {
            dvec3 o = 3.0 * randomUnit(rng), d = glm::normalize(-o + 0.5 * randomUnit(rng));
            ASSERT_EQ(hullHits(hull, o, d).size(), hullHitsBruteForce(s, o, d).size());
        }
    }
}

TEST(HullIo, ReadsOff) {
    std::string path = ::testing::TempDir() + "cube.off";
    HullSurface c = cubeSurface();
    {
        std::ofstream f(path);
        f << "OFF\n# a cube\n" << c.vertices.size() << " 6 0\n";
        for (auto& v : c.vertices) f << v.x << " " << v.y << " " << v.z << "\n";
        for (size_t q = 0; q < 6; ++q) {
            auto a = c.triangles[2 * q], b = c.triangles[2 * q + 1];
            f << "4 " << a.x << " " << a.y << " " << a.z << " " << b.z << "\n";
        }
    }
    HullSurface s = readOff(path);
    EXPECT_EQ(s.triangles.size(), 12u);
    Hull hull(s, path);
    auto v = hullIntervals(hull, dvec3(0.1, 0.2, -5.0), dvec3(0, 0, 1));
    ASSERT_EQ(v.size(), 1u);
    EXPECT_DOUBLE_EQ(v[0].tIn, 4.0);
    EXPECT_DOUBLE_EQ(v[0].tOut, 6.0);
}

TEST(HullPart, HoldsExactlyTheTrianglesReachingItsRegion) {
    // A data-parallel brick's part of a hull: the triangles whose boxes overlap the region, with
    // a BVH over them; none reaching it: no part.
    const HullSurface torus = torusSurface(1.0, 0.4, 48, 16);
    const Box region{dvec3(-0.2, -2.0, -1.0), dvec3(0.6, 0.1, 1.0)};
    const std::unique_ptr<Hull> part = Hull::part(torus, region);
    ASSERT_NE(part, nullptr);
    auto boxOf = [](const HullSurface& s, const glm::uvec3& t) {
        Box b{s.vertices[t.x], s.vertices[t.x]};
        for (int k = 1; k < 3; ++k) {
            b.lo = glm::min(b.lo, s.vertices[t[k]]);
            b.hi = glm::max(b.hi, s.vertices[t[k]]);
        }
        return b;
    };
    auto reaches = [&](const Box& b) {
        return glm::all(glm::lessThanEqual(b.lo, region.hi)) &&
               glm::all(glm::greaterThanEqual(b.hi, region.lo));
    };
    size_t expected = 0;
    for (const glm::uvec3& t : torus.triangles) expected += reaches(boxOf(torus, t));
    const HullSurface& s = part->surface();
    EXPECT_EQ(s.triangles.size(), expected);
    EXPECT_LT(s.triangles.size(), torus.triangles.size());
    for (const glm::uvec3& t : s.triangles) EXPECT_TRUE(reaches(boxOf(s, t)));
    EXPECT_EQ(Hull::part(torus, {dvec3(5.0), dvec3(6.0)}), nullptr);
    // The whole region: every triangle.
    EXPECT_EQ(Hull::part(torus, {dvec3(-9.0), dvec3(9.0)})->surface().triangles.size(),
              torus.triangles.size());
}

// The tile lists of a view hold every triangle that the ray of one of the tile's pixels crosses
// (brute force in double), for views from outside, from inside the tube, from a point on the
// surface's plane, and for an image whose sides are no multiple of the tile.
TEST(HullBins, ListsHoldEveryCrossedTriangle) {
    Hull hull(quantized(torusSurface(kR, kr, 48, 24)));
    const HullGpuData data = hull.gpuData();
    const size_t n = hull.triangleOrder().size();
    std::vector<uint32_t> leafOf(n);
    for (size_t k = 0; k < n; ++k) leafOf[hull.triangleOrder()[k]] = uint32_t(k);
    struct View {
        dvec3 eye, target;
        double fov;
        uint32_t w, h;
    };
    const View views[] = {{{2.4, -2.9, 0.8}, {0.0, 0.0, 0.0}, 45.0, 61, 47},
                          {{1.0, 0.0, 0.1}, {0.0, 1.0, 0.0}, 90.0, 64, 64},   // inside the tube
                          {{0.0, -1.0, 0.4}, {0.3, 0.0, 0.4}, 60.0, 40, 33},  // on the top's plane
                          {{0.2, -6.0, 3.0}, {0.0, 0.0, 0.0}, 12.0, 96, 80}};
    for (const View& v : views) {
        CameraParams c;
        c.eye = v.eye;
        c.target = v.target;
        c.fov = v.fov;
        c.width = v.w;
        c.height = v.h;
        const CameraBasis cam = makeCameraBasis(c);
        const HullTileBins bins = binHullTriangles(data.triangles, cam, 1u << 30);
        ASSERT_EQ(bins.walked, 0u);
        size_t crossings = 0, missing = 0, outside = 0;
        for (uint32_t j = 0; j < v.h; ++j)
            for (uint32_t i = 0; i < v.w; ++i) {
                const size_t t = size_t(j / VMLS_HULL_BIN_TILE) * bins.tilesX + i / VMLS_HULL_BIN_TILE;
                const uint32_t first = bins.texels[2 * t], count = bins.texels[2 * t + 1];
                const auto begin = bins.texels.begin() + first, end = begin + count;
                ASSERT_TRUE(std::is_sorted(begin, end));
                const auto hits = hullHitsBruteForce(hull.surface(), cam.eye, cam.rayDirection(i, j));
                for (const HullHit& hit : hits) {
                    crossings++;
                    if (!std::binary_search(begin, end, leafOf[hit.triangle])) missing++;
                }
                if (!hits.empty() && !(i >= bins.x0 && i < bins.x1 && j >= bins.y0 && j < bins.y1))
                    outside++;
            }
        const size_t tiles = size_t(bins.tilesX) * bins.tilesY;
        std::printf("view from (%g, %g, %g), %ux%u: %zu crossings, %zu not listed, %zu outside the "
                    "rectangle; %.1f triangles per tile of %zu\n",
                    v.eye.x, v.eye.y, v.eye.z, v.w, v.h, crossings, missing, outside,
                    double(bins.listed) / double(tiles), n);
        EXPECT_GT(crossings, 100u);
        EXPECT_EQ(missing, 0u);
        EXPECT_EQ(outside, 0u);
    }
    // From outside, a tile lists a small share of the triangles; a tile past the cap walks.
    CameraParams c;
    c.eye = dvec3(2.4, -2.9, 0.8);
    c.target = dvec3(0.0);
    c.width = c.height = 64;
    const HullTileBins bins = binHullTriangles(data.triangles, makeCameraBasis(c), 1u << 30);
    EXPECT_LT(double(bins.listed) / double(bins.tilesX * bins.tilesY), 0.1 * double(n));
    uint32_t longest = 0;
    for (size_t t = 0; t < size_t(bins.tilesX) * bins.tilesY; ++t)
        longest = std::max(longest, bins.texels[2 * t + 1]);
    const HullTileBins capped = binHullTriangles(data.triangles, makeCameraBasis(c), longest - 1);
    EXPECT_GT(capped.walked, 0u);
    EXPECT_LT(capped.listed, bins.listed);
    for (size_t t = 0; t < size_t(bins.tilesX) * bins.tilesY; ++t)
        EXPECT_EQ(capped.texels[2 * t + 1] == VMLS_HULL_BIN_WALK, bins.texels[2 * t + 1] == longest);
}
