// The hull on the GPU against the double-precision CPU reference: every ray of an oblique torus
// image, rays through the hole, rays aimed exactly at vertices and edges, a 200K-triangle torus
// at grazing angles within the loop-trip cap, overflow flags, and timings.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <numbers>

#include "gpu/gpu_fixture.h"
#include "support/error_measure.h"
#include "support/test_surfaces.h"
#include "hull_test_rays.h"
#include "render/hull_gpu.h"

using namespace vmls;
using namespace vmls::testing;

namespace {

class GpuHull : public GpuTest {};

constexpr double kR = 1.0, kr = 0.4;

CameraBasis camera(dvec3 eye, dvec3 target, double fovDeg, uint32_t w, uint32_t h) {
    CameraParams c;
    c.eye = vec3(eye);  // float-exact, as the GPU has it
    c.target = target;
    c.up = dvec3(0.0, 0.0, 1.0);
    c.fov = fovDeg;
    c.width = w;
    c.height = h;
    return makeCameraBasis(c);
}

std::vector<Interval> gpuIntervals(const shared::HullRayIntervals& r) {
    std::vector<Interval> v;
    for (uint32_t i = 0; i < r.info.x && i < VMLS_HULL_MAX_INTERVALS; ++i)
        v.push_back({r.intervals[i].x, r.intervals[i].y});
    return v;
}

struct Agreement {
    size_t rays = 0, mismatched = 0, flagged = 0;
    WorstError maxRel;
    std::string first;
};

// Compares counts and endpoints (relative tolerance in t, against max(t, 1)).
void compare(const std::vector<Interval>& gpu, const std::vector<Interval>& cpu, double tol,
             Agreement& a, const std::string& what) {
    a.rays++;
    std::string why;
    if (gpu.size() != cpu.size()) {
        why = cat(gpu.size(), " intervals, CPU ", cpu.size());
    } else {
        for (size_t i = 0; i < gpu.size(); ++i)
            for (auto [g, c] : {std::pair{gpu[i].tIn, cpu[i].tIn}, {gpu[i].tOut, cpu[i].tOut}}) {
                double rel = relativeError(g, c, 1.0);
                a.maxRel.add(rel);
                if (!(rel <= tol) && why.empty()) why = cat("t ", g, " vs CPU ", c);
            }
    }
    if (!why.empty() && a.mismatched++ == 0) a.first = what + ": " + why;
}

std::vector<shared::HullRay> toGpu(const std::vector<TestRay>& rays) {
    std::vector<shared::HullRay> out;
    for (const auto& r : rays) out.push_back({vec4(vec3(r.origin), 0.0f), vec4(vec3(r.dir), 0.0f)});
    return out;
}

}  // namespace

// Acceptance: every ray of a 128 x 128 image of the nonconvex torus, seen obliquely.
TEST_F(GpuHull, TorusImageEqualsCpu) {
    // Float vertices: the GPU and the double reference intersect the same surface.
    Hull hull(quantized(torusSurface(kR, kr, 64, 32)));
    HullGpu gpu(ctx(), hull);
    CameraBasis cam = camera({2.4, -2.9, 0.8}, {0.0, 0.0, 0.0}, 45.0, 128, 128);
    HullGpuResult res = gpu.intervals(cam, true);
    ASSERT_EQ(res.rays.size(), 128u * 128u);
    Agreement a;
    size_t hist[4] = {0, 0, 0, 0};
    WorstError maxDirError;
    for (size_t i = 0; i < res.rays.size(); ++i) {
        const auto& e = res.echoed[i];
        // The GPU's camera rays are those of CameraBasis (lib/camera.glsl), to float rounding.
        maxDirError.add(glm::length(dvec3(e.dir) -
                                    cam.rayDirection(uint32_t(i % 128), uint32_t(i / 128))));
        // The CPU follows the exact float ray the GPU made.
        auto cpu = hullIntervals(hull, dvec3(e.origin), dvec3(e.dir));
        if (res.rays[i].info.y != 0) a.flagged++;
        compare(gpuIntervals(res.rays[i]), cpu, 1e-5, a, cat("pixel ", i % 128, ",", i / 128));
        hist[std::min<size_t>(cpu.size(), 3)]++;
    }
    std::printf("torus 64x32 (4096 triangles), 128x128 rays: %zu mismatches, max relative t error "
                "%.2e; rays with 0/1/2/3+ intervals: %zu/%zu/%zu/%zu; GPU %.1f ms, max trips %u\n",
                a.mismatched, a.maxRel.value(), hist[0], hist[1], hist[2], hist[3], res.gpuMs,
                res.maxTrips);
    EXPECT_EQ(a.mismatched, 0u) << a.first;
    EXPECT_EQ(a.flagged, 0u);
    EXPECT_LT(maxDirError.value(), 1e-6);
    EXPECT_GT(hist[2], 500u);  // the oblique view sees through the hole
}

TEST_F(GpuHull, RaysThroughTheHoleGetTwoIntervals) {
    Hull hull(quantized(torusSurface(kR, kr, 64, 32)));
    HullGpu gpu(ctx(), hull);
    std::vector<TestRay> rays;
    for (int i = 0; i < 64; ++i) {
        double phi = 2.0 * std::numbers::pi * i / 64.0;
        for (double z : {-0.3, 0.0, 0.25}) {
            dvec3 o(4.0 * std::cos(phi), 4.0 * std::sin(phi), z);
            dvec3 target(0.05 * std::sin(phi), -0.05 * std::cos(phi), -0.5 * z);
            rays.push_back({o, glm::normalize(target - o)});
        }
    }
    HullGpuResult res = gpu.intervals(toGpu(rays));
    Agreement a;
    for (size_t i = 0; i < rays.size(); ++i) {
        auto g = toGpu({rays[i]})[0];
        auto cpu = hullIntervals(hull, dvec3(g.origin), dvec3(g.dir));
        ASSERT_EQ(cpu.size(), 2u) << "ray " << i;
        ASSERT_EQ(res.rays[i].info.x, 2u) << "ray " << i;
        // The gap between the two is the hole (the tube's inner rim is at 0.6 from the axis).
        EXPECT_GT(res.rays[i].intervals[1].x - res.rays[i].intervals[0].y, 1.1);
        compare(gpuIntervals(res.rays[i]), cpu, 1e-5, a, cat("ray ", i));
    }
    std::printf("%zu rays through the hole: two intervals each on GPU and CPU, max relative t "
                "error %.2e\n", rays.size(), a.maxRel.value());
    EXPECT_EQ(a.mismatched, 0u) << a.first;
}

// Rays exactly through vertices and edge points (float-exact origins and directions): no gaps,
// no doubles on the GPU either; compared with the analytic intervals (cube, U shape) and with the
// CPU (quantized torus).
TEST_F(GpuHull, VerticesAndEdgesWatertight) {
    size_t total = 0, slivers = 0;
    for (int shape = 0; shape < 3; ++shape) {
        auto voxels = uShapeVoxels();
        HullSurface s = shape == 0   ? cubeSurface()
                        : shape == 1 ? voxelSurface(voxels)
                                     : quantized(torusSurface(kR, kr, 16, 8), std::ldexp(1.0, -16));
        Hull hull(s);
        HullGpu gpu(ctx(), hull);
        std::vector<TestRay> rays = aimedRays(s);
        HullGpuResult res = gpu.intervals(toGpu(rays));
        Agreement a;
        for (size_t i = 0; i < rays.size(); ++i) {
            const TestRay& r = rays[i];
            ASSERT_EQ(dvec3(vec3(r.origin)), r.origin);  // exact in float
            std::vector<Interval> want;
            if (shape < 2) {
                // As on the CPU: the analytic answer for the symbolically perturbed ray.
                RaySpace space = makeRaySpace(r.origin, r.dir);
                dvec3 o = r.origin;
                o[space.kx] += 1e-7;
                o[space.ky] += 1e-11;
                want = coarse(shape == 0 ? boxIntervals(dvec3(-1.0), dvec3(1.0), o, r.dir)
                                         : voxelIntervals(voxels, 1.0, o, r.dir),
                              1e-6);
            } else {
                // Float rounding (the products of the torus' coordinates are not exact in float)
                // may decide a ray through a silhouette vertex differently from the exact CPU:
                // touching (no interval) or cutting a sliver (enter and leave at t differing
                // by rounding). Either is consistent; slivers shorter than 1e-5 are set aside.
                auto hits = hullHits(hull, r.origin, r.dir);
                want = coarse(pairHits(hits), 1e-5);
                auto g = gpuIntervals(res.rays[i]);
                slivers += coarse(g, 1e-5).size() != g.size() || want.size() != pairHits(hits).size();
                // Same parity of crossings (the origin's inside/outside status) as the CPU.
                EXPECT_EQ(res.rays[i].info.w % 2, hits.size() % 2) << "ray " << i;
            }
            if (res.rays[i].info.y != 0) a.flagged++;
            compare(shape < 2 ? gpuIntervals(res.rays[i]) : coarse(gpuIntervals(res.rays[i]), 1e-5),
                    want, 1e-5, a,
                    cat("shape ", shape, " origin ", r.origin.x, " ", r.origin.y, " ", r.origin.z,
                        " dir ", r.dir.x, " ", r.dir.y, " ", r.dir.z));
        }
        std::printf("shape %d: %zu rays aimed at vertices and edges on the GPU: %zu mismatches, "
                    "max relative t error %.2e\n", shape, a.rays, a.mismatched, a.maxRel.value());
        EXPECT_EQ(a.mismatched, 0u) << a.first;
        EXPECT_EQ(a.flagged, 0u);
        total += a.rays;
    }
    std::printf("torus: %zu rays with a sliver (< 1e-5) on one side only\n", slivers);
    EXPECT_GT(total, 150000u);
}

// A 200K-triangle torus, rays at grazing angles along the top of the tube: no invocation may be
// cut short by lavapipe's loop cap, and the results still equal the CPU's. A tiny budget must be
// reported, not silently truncate.
TEST_F(GpuHull, FineTorusGrazingWithinLoopCap) {
    Hull hull(quantized(torusSurface(kR, kr, 500, 200)));
    HullGpu gpu(ctx(), hull);
    std::vector<TestRay> rays;
    for (int i = 0; i < 2048; ++i) {
        double y = -1.5 + 3.0 * i / 2048.0;
        // Tangent to the top of the tube (z = r) and just below it, nearly horizontal.
        double z = kr - 1e-4 * (i % 7);
        rays.push_back({{-3.0, y, z}, glm::normalize(dvec3(1.0, 0.001 * (i % 5), -1e-5 * (i % 3)))});
    }
    CameraBasis cam = camera({0.0, -3.5, 0.42}, {0.0, 0.0, 0.39}, 50.0, 64, 64);
    HullGpuResult res = gpu.intervals(toGpu(rays));
    HullGpuResult img = gpu.intervals(cam, true);
    EXPECT_EQ(res.truncated, 0u);
    EXPECT_EQ(img.truncated, 0u);
    Agreement a;
    uint32_t maxHits = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        auto g = toGpu({rays[i]})[0];
        auto cpu = hullHits(hull, dvec3(g.origin), dvec3(g.dir));
        maxHits = std::max(maxHits, uint32_t(cpu.size()));
        EXPECT_EQ(res.rays[i].info.w, cpu.size()) << "ray " << i;
        if (cpu.size() <= VMLS_HULL_MAX_HITS)
            compare(gpuIntervals(res.rays[i]), pairHits(cpu), 1e-4, a, cat("ray ", i));
    }
    for (size_t i = 0; i < img.rays.size(); ++i) {
        const auto& e = img.echoed[i];
        compare(gpuIntervals(img.rays[i]), hullIntervals(hull, dvec3(e.origin), dvec3(e.dir)),
                1e-4, a, cat("pixel ", i));
    }
    std::printf("torus 500x200 (%zu triangles, BVH depth %u): %zu grazing rays + 64x64 image, max "
                "loop trips %u / %u (budget), max hits %u, %zu mismatches, max relative t error "
                "%.2e\n", hull.surface().triangles.size(), hull.stats().depth, rays.size(),
                std::max(res.maxTrips, img.maxTrips), 60000u, maxHits, a.mismatched,
                a.maxRel.value());
    EXPECT_EQ(a.mismatched, 0u) << a.first;
    EXPECT_LT(std::max(res.maxTrips, img.maxTrips), 30000u);

    gpu.setTripBudget(400);
    HullGpuResult cut = gpu.intervals(toGpu(rays));
    std::printf("with a budget of 400 trips: %u of %zu rays flagged truncated\n", cut.truncated,
                rays.size());
    EXPECT_GT(cut.truncated, 0u);
    for (const auto& r : cut.rays) EXPECT_LE(r.info.z, 400u);
}

TEST_F(GpuHull, HitsPastTheNearOnesStaySorted) {
    // 7 separate cubes along z: 14 crossings, past the 8 the shader keeps in registers, so hits
    // 9..14 go through its second list. Rays from below, from inside the 4th cube, and with the
    // cubes at the far end; every interval as the geometry gives it.
    std::vector<glm::ivec3> voxels;
    for (int k = 0; k < 7; ++k) voxels.push_back({0, 0, 2 * k});
    Hull hull(voxelSurface(voxels));
    HullGpu gpu(ctx(), hull);
    std::vector<shared::HullRay> rays = {{vec4(0.3f, 0.6f, -1.0f, 0.0f), vec4(0, 0, 1, 0)},
                                         {vec4(0.3f, 0.6f, 6.5f, 0.0f), vec4(0, 0, 1, 0)},
                                         {vec4(0.7f, 0.2f, 20.0f, 0.0f), vec4(0, 0, -1, 0)}};
    HullGpuResult res = gpu.intervals(rays);
    const auto& below = res.rays[0];
    EXPECT_EQ(below.info.w, 14u);
    EXPECT_EQ(below.info.y, 0u);
    ASSERT_EQ(below.info.x, 7u);
    for (uint32_t i = 0; i < 7; ++i) {
        EXPECT_FLOAT_EQ(below.intervals[i].x, 1.0f + 2.0f * float(i));
        EXPECT_FLOAT_EQ(below.intervals[i].y, 2.0f + 2.0f * float(i));
    }
    const auto& inside = res.rays[1];
    EXPECT_EQ(inside.info.y, 0u);
    ASSERT_EQ(inside.info.x, 4u);
    EXPECT_EQ(inside.intervals[0].x, 0.0f);
    EXPECT_FLOAT_EQ(inside.intervals[0].y, 0.5f);
    EXPECT_FLOAT_EQ(inside.intervals[3].y, 6.5f);
    const auto& above = res.rays[2];
    ASSERT_EQ(above.info.x, 7u);
    for (uint32_t i = 0; i < 7; ++i) {
        EXPECT_FLOAT_EQ(above.intervals[i].x, 7.0f + 2.0f * float(i));
        EXPECT_FLOAT_EQ(above.intervals[i].y, 8.0f + 2.0f * float(i));
    }
    EXPECT_EQ(res.overflowed, 0u);
}

TEST_F(GpuHull, OverflowIsFlaggedAndNearIntervalsKept) {
    // 20 separate cubes along z: 40 crossings, 20 intervals, over both limits.
    std::vector<glm::ivec3> voxels;
    for (int k = 0; k < 20; ++k) voxels.push_back({0, 0, 2 * k});
    HullSurface s = voxelSurface(voxels);
    Hull hull(s);
    HullGpu gpu(ctx(), hull);
    std::vector<shared::HullRay> rays = {{vec4(0.3f, 0.6f, -1.0f, 0.0f), vec4(0, 0, 1, 0)},
                                         {vec4(0.3f, 0.6f, 18.5f, 0.0f), vec4(0, 0, 1, 0)}};
    HullGpuResult res = gpu.intervals(rays);
    const auto& r = res.rays[0];
    EXPECT_EQ(r.info.w, 40u);
    EXPECT_NE(r.info.y & VMLS_HULL_FLAG_HIT_OVERFLOW, 0u);
    ASSERT_EQ(r.info.x, 16u);  // the 32 nearest hits: exactly the first 16 cubes
    for (uint32_t i = 0; i < 16; ++i) {
        EXPECT_FLOAT_EQ(r.intervals[i].x, 1.0f + 2.0f * float(i));
        EXPECT_FLOAT_EQ(r.intervals[i].y, 2.0f + 2.0f * float(i));
    }
    EXPECT_EQ(res.overflowed, 1u);
    // Inside the 10th cube: the first interval starts at 0, 11 in all, no overflow.
    EXPECT_EQ(res.rays[1].info.y, 0u);
    ASSERT_EQ(res.rays[1].info.x, 11u);
    EXPECT_EQ(res.rays[1].intervals[0].x, 0.0f);
    EXPECT_FLOAT_EQ(res.rays[1].intervals[0].y, 0.5f);
}

TEST_F(GpuHull, LargeImageNoRayCutShort) {
    for (auto [nu, nv] : {std::pair<uint32_t, uint32_t>{100, 50}, {500, 200}}) {
        Hull hull(quantized(torusSurface(kR, kr, nu, nv)));
        HullGpu gpu(ctx(), hull);
        CameraBasis cam = camera({2.2, -2.6, 1.7}, {0.0, 0.0, 0.0}, 40.0, 512, 512);
        HullGpuResult res = gpu.intervals(cam);
        uint64_t trips = 0;
        for (const auto& r : res.rays) trips += r.info.z;
        std::printf("512x512 hull intervals, torus of %zu triangles (%.1f MB on the GPU): GPU %.1f "
                    "ms in %u tiles (binned on the host in %.1f ms, %u of 4096 screen tiles walk), "
                    "mean loop trips %.0f, max %u, %s\n",
                    hull.surface().triangles.size(), double(gpu.bytes()) / 1e6, res.gpuMs,
                    res.tiles, res.binMs, res.walkedTiles, double(trips) / double(res.rays.size()),
                    res.maxTrips, ctx().deviceName().c_str());
        EXPECT_EQ(res.truncated, 0u);
        EXPECT_EQ(res.overflowed, 0u);
    }
}

// Camera rays that test their tile's list give exactly what the walk gives (the lists hold every
// triangle a ray may cross, in the walk's order): counts, flags, hits and every interval's bits,
// for views from outside, inside the tube, on the surface and through an image whose sides are
// no multiple of the tile, at full budget and with tiles past the cap walking. Also the
// crossings a brick keeps (hits within a clip box).
TEST_F(GpuHull, TileListsEqualTheWalk) {
    Hull hull(quantized(torusSurface(kR, kr, 100, 50)));
    HullGpu gpu(ctx(), hull);
    struct View {
        dvec3 eye, target;
        double fov;
        uint32_t w, h;
    };
    const View views[] = {{{2.2, -2.6, 1.7}, {0.0, 0.0, 0.0}, 40.0, 512, 512},
                          {{1.0, 0.0, 0.1}, {0.0, 1.0, 0.0}, 90.0, 64, 64},
                          {{0.0, -1.0, 0.4}, {0.3, 0.0, 0.4}, 60.0, 77, 45},
                          {{0.2, -6.0, 3.0}, {0.0, 0.0, 0.0}, 12.0, 203, 131}};
    for (const View& v : views) {
        CameraBasis cam = camera(v.eye, v.target, v.fov, v.w, v.h);
        for (bool clip : {false, true}) {
            const Box box{dvec3(-2.0, -2.0, -0.1), dvec3(0.3, 2.0, 1.0)};
            gpu.setTileLists(false);
            HullGpuResult walk = clip ? gpu.hits(cam, box) : gpu.intervals(cam);
            gpu.setTileLists(true);
            HullGpuResult lists = clip ? gpu.hits(cam, box) : gpu.intervals(cam);
            ASSERT_EQ(walk.rays.size(), lists.rays.size());
            size_t differ = 0, crossed = 0;
            for (size_t i = 0; i < walk.rays.size(); ++i) {
                const auto &a = walk.rays[i], &b = lists.rays[i];
                crossed += a.info.w > 0;
                bool same = a.info.x == b.info.x && a.info.y == b.info.y && a.info.w == b.info.w;
                for (uint32_t k = 0; same && k < std::min<uint32_t>(a.info.x, VMLS_HULL_MAX_INTERVALS); ++k)
                    same = std::memcmp(&a.intervals[k], &b.intervals[k], sizeof(a.intervals[k])) == 0;
                if (!same && differ++ == 0)
                    ADD_FAILURE() << "pixel " << i % v.w << "," << i / v.w << ": " << a.info.x
                                  << " intervals by the walk, " << b.info.x << " by the list";
            }
            std::printf("%ux%u from (%g, %g, %g)%s: %zu rays cross, %zu differ; walk %.1f ms, "
                        "lists %.1f ms (%zu of %zu rays dispatched, %.1f triangles per tile, %u "
                        "tiles walk)\n",
                        v.w, v.h, v.eye.x, v.eye.y, v.eye.z, clip ? ", clipped" : "", crossed,
                        differ, walk.gpuMs, lists.gpuMs, lists.dispatched, lists.rays.size(),
                        double(lists.listed) / std::max(1.0, double((v.w + 7) / 8 * ((v.h + 7) / 8))),
                        lists.walkedTiles);
            EXPECT_GT(crossed, 100u);
            EXPECT_EQ(differ, 0u);
            EXPECT_EQ(lists.truncated, 0u);
        }
    }
    // Lists of at most 4 triangles: most tiles walk, the results are the same.
    CameraBasis cam = camera(views[0].eye, views[0].target, 40.0, 128, 128);
    gpu.setTileListCap(4);
    gpu.setTileLists(true);
    HullGpuResult capped = gpu.intervals(cam);
    gpu.setTileListCap(256);
    gpu.setTileLists(false);
    HullGpuResult walk = gpu.intervals(cam);
    EXPECT_GT(capped.walkedTiles, 100u);
    EXPECT_GT(capped.listed, 0u);
    size_t differ = 0;
    for (size_t i = 0; i < walk.rays.size(); ++i)
        differ += std::memcmp(&walk.rays[i].info.x, &capped.rays[i].info.x, 8) != 0 ||
                  std::memcmp(&walk.rays[i].info.w, &capped.rays[i].info.w, 4) != 0 ||
                  std::memcmp(walk.rays[i].intervals, capped.rays[i].intervals,
                              8 * std::min<uint32_t>(walk.rays[i].info.x, VMLS_HULL_MAX_INTERVALS)) != 0;
    EXPECT_EQ(differ, 0u);
}
