// The decomposition of data-parallel rendering: bricks tile the domain, are balanced by samples,
// come front to back along every ray in visibility order, and span cuts at their faces hand
// each ray's one-process intervals to the bricks end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "core/error.h"
#include "distributed/decomposition.h"
#include "distributed/brick_volume.h"
#include "render/scene_renderer.h"
#include "scene/grid_loading.h"
#include "scene/value_ranges.h"
#include "volume/raw_volume.h"

namespace vmls {
namespace {

bool inside(const dvec3& p, const Box& b) {
    return glm::all(glm::greaterThanEqual(p, b.lo)) && glm::all(glm::lessThan(p, b.hi));
}

double volume(const Box& b) {
    const dvec3 s = b.hi - b.lo;
    return s.x * s.y * s.z;
}

TEST(Decomposition, GridBricksTileTheDomainBalancedByCells) {
    const glm::uvec3 dims(41, 30, 17);
    for (int n = 1; n <= 9; ++n) {
        const Decomposition d = Decomposition::ofGrid(dims, dvec3(-1.0), dvec3(0.05), n);
        ASSERT_EQ(d.bricks().size(), size_t(n));
        double sum = 0.0;
        uint64_t most = 0, least = UINT64_MAX;
        for (const Brick& b : d.bricks()) {
            sum += volume(b.own);
            const glm::uvec3 c = b.cellHi - b.cellLo;
            const uint64_t cells = uint64_t(c.x) * c.y * c.z;
            most = std::max(most, cells);
            least = std::min(least, cells);
        }
        const glm::uvec3 cells = dims - glm::uvec3(1u);
        EXPECT_NEAR(sum, volume({dvec3(-1.0), dvec3(-1.0) + dvec3(cells) * 0.05}), 1e-9) << n;
        // Whole cell layers: the largest brick within a layer or two of the smallest.
        EXPECT_LE(double(most) / double(least), n == 1 ? 1.0 : 1.6) << n;
    }
}

TEST(Decomposition, TooManyRanksIsAClearError) {
    try {
        Decomposition::ofGrid(glm::uvec3(3), dvec3(0.0), dvec3(1.0), 9);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("fewer than the 9 bricks"), std::string::npos) << e.what();
    }
    EXPECT_THROW(Decomposition::ofPoints({dvec3(0.0), dvec3(1.0)}, {dvec3(0.0), dvec3(1.0)}, 3),
                 Error);
}

TEST(Decomposition, PointBricksHoldEqualCounts) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<dvec3> p(10007);
    for (dvec3& x : p) x = dvec3(u(rng), u(rng) * u(rng), 3.0 * u(rng));
    const Box box{dvec3(0.0), dvec3(1.0, 1.0, 3.0)};
    for (int n : {2, 3, 5, 8}) {
        const Decomposition d = Decomposition::ofPoints(p, box, n);
        std::vector<size_t> count(size_t(n), 0);
        for (const dvec3& x : p)
            for (size_t b = 0; b < d.bricks().size(); ++b)
                if (inside(x, d.bricks()[b].own)) count[b]++;
        for (size_t c : count) EXPECT_NEAR(double(c), double(p.size()) / n, 2.0) << n;
    }
}

TEST(Decomposition, VisibilityOrderIsFrontToBackAlongEveryRay) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    const Decomposition d = Decomposition::ofGrid(glm::uvec3(33, 20, 27), dvec3(-1.0),
                                                  dvec3(2.0 / 32.0), 7);
    for (int trial = 0; trial < 200; ++trial) {
        // Eyes outside and inside the domain.
        const dvec3 eye(u(rng), u(rng), u(rng));
        const std::vector<int> order = d.visibilityOrder(eye);
        std::vector<int> position(order.size());
        for (size_t i = 0; i < order.size(); ++i) position[size_t(order[i])] = int(i);
        const dvec3 dir = glm::normalize(dvec3(u(rng), u(rng), u(rng)));
        int last = -1;
        for (double t = 0.0; t < 8.0; t += 1e-3) {
            const dvec3 x = eye + t * dir;
            for (size_t b = 0; b < d.bricks().size(); ++b)
                if (inside(x, d.bricks()[b].own)) {
                    EXPECT_GE(position[b], last) << "trial " << trial;
                    last = position[b];
                }
        }
    }
}

TEST(SpanClip, BricksTakeWholeIntervalsEndToEnd) {
    // Cut at every brick's faces, a span splits into pieces that meet end to end, each cut at a
    // sample k * step (or at the span's own ends), whatever the split.
    const Decomposition d = Decomposition::ofGrid(glm::uvec3(41), dvec3(-1.0), dvec3(0.05), 6);
    const Box domain{dvec3(-1.0), dvec3(1.0)};
    const double step = double(float(0.5) * float(0.05));
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 500; ++trial) {
        const dvec3 eye = dvec3(3.0 * u(rng), 3.0 * u(rng), 3.0 + u(rng));
        const dvec3 dir = glm::normalize(dvec3(0.3 * u(rng), 0.3 * u(rng), 0.0) - eye);
        double tIn = 0.0, tOut = 0.0;
        if (!intersectBox(domain, eye, dir, tIn, tOut) || tIn >= tOut) continue;
        // The box's span, and spans that start and end inside it (a nonconvex hull's).
        const double l = tOut - tIn;
        for (const dvec2 span : {dvec2(tIn, tOut), dvec2(tIn + 0.31 * l, tIn + 0.47 * l),
                                 dvec2(tIn + 0.6 * l, tOut)}) {
            std::vector<dvec2> pieces;
            for (const Brick& b : d.bricks())
                for (const dvec2& s : clipSpans({span}, SpanClip{domain, b.own, step}, eye, dir))
                    pieces.push_back(s);
            std::sort(pieces.begin(), pieces.end(), [](dvec2 a, dvec2 b) { return a.x < b.x; });
            ASSERT_FALSE(pieces.empty());
            EXPECT_EQ(pieces.front().x, span.x) << "trial " << trial;
            EXPECT_EQ(pieces.back().y, span.y) << "trial " << trial;
            for (size_t i = 1; i < pieces.size(); ++i) {
                EXPECT_EQ(pieces[i].x, pieces[i - 1].y) << "trial " << trial;
                EXPECT_EQ(pieces[i].x, sampleAtOrBeyond(pieces[i].x, step));
            }
        }
    }
}

TEST(GridParts, ValueRangesMergedOverBricksEqualTheWholeGrids) {
    // Each rank adds its brick's samples (with ghosts) to a builder over the whole grid; merged
    // raw ranges finish into exactly the whole grid's ranges.
    RegularGrid whole = sampleMarschnerLobb(glm::uvec3(41, 33, 29), dvec3(-1.0), dvec3(0.05));
    ReconstructionParams mls;
    const std::shared_ptr<const ValueRangeGrid> one = gridValueRanges(whole, mls);
    for (int n : {2, 5}) {
        const Decomposition d = Decomposition::ofGrid(whole.dims, whole.origin, whole.spacing, n);
        ValueRangeBuilder merged = gridRangeBuilder(whole);
        for (const Brick& b : d.bricks()) {
            glm::uvec3 lo, hi;
            brickSampleBox(whole, b, 0.025, mls.support, true, lo, hi);
            VolumeParams desc;
            desc.source = VolumeSource::MarschnerLobb;
            desc.dims = whole.dims;
            desc.origin = whole.origin;
            desc.spacing = whole.spacing;
            const RegularGrid part = loadRegularGridBox(desc, "test.toml", lo, hi);
            ValueRangeBuilder mine = gridRangeBuilder(whole);
            addGridSamples(mine, part, mls);
            for (size_t c = 0; c < mine.rawRanges().size(); ++c) {
                vec2& r = merged.rawRanges()[c];
                r = vec2(std::min(r.x, mine.rawRanges()[c].x), std::max(r.y, mine.rawRanges()[c].y));
            }
        }
        const std::shared_ptr<const ValueRangeGrid> parts = finishGridRanges(merged, whole, mls);
        ASSERT_EQ(parts->ranges.size(), one->ranges.size());
        size_t differ = 0;
        for (size_t c = 0; c < one->ranges.size(); ++c)
            differ += parts->ranges[c] != one->ranges[c];
        EXPECT_EQ(differ, 0u) << n << " bricks";
    }
}

TEST(GridParts, RawBoxEqualsTheCropOfTheWholeFile) {
    const std::filesystem::path file =
        std::filesystem::temp_directory_path() / "vmls_test_raw_box.raw";
    VolumeParams desc;
    desc.source = VolumeSource::Raw;
    desc.file = file;
    desc.dims = glm::uvec3(7, 5, 6);
    desc.dtype = DType::U16;
    desc.bigEndian = true;
    desc.headerBytes = 3;
    {
        std::FILE* f = std::fopen(file.c_str(), "wb");
        ASSERT_TRUE(f);
        std::fputs("hdr", f);
        for (int i = 0; i < 7 * 5 * 6; ++i) {
            std::fputc((i * 37) >> 8, f);
            std::fputc((i * 37) & 255, f);
        }
        std::fclose(f);
    }
    const RegularGrid whole = readRawVolume(desc, "test.toml");
    const glm::uvec3 lo(2, 1, 3), hi(5, 4, 5);
    const RegularGrid part = readRawVolumeBox(desc, "test.toml", lo, hi);
    ASSERT_EQ(part.dims, hi - lo + glm::uvec3(1u));
    EXPECT_EQ(part.origin, desc.origin + dvec3(lo) * desc.spacing);
    size_t differ = 0;
    for (uint32_t k = 0; k < part.dims.z; ++k)
        for (uint32_t j = 0; j < part.dims.y; ++j)
            for (uint32_t i = 0; i < part.dims.x; ++i)
                differ += part.values[part.index(i, j, k)] !=
                          whole.values[whole.index(lo.x + i, lo.y + j, lo.z + k)];
    EXPECT_EQ(differ, 0u);
    std::filesystem::remove(file);
}

TEST(Decomposition, SentAsWordsItIsTheSameSplit) {
    // The reading rank sends its split of a mesh's vertices to the others as numbers: the same
    // bricks and, for any eye, the same visibility order.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<dvec3> p(2000);
    for (dvec3& x : p) x = dvec3(u(rng), 0.5 * u(rng), 0.25 * u(rng));
    const Box box{dvec3(-1.0, -0.5, -0.25), dvec3(1.0, 0.5, 0.25)};
    for (int n : {1, 3, 8}) {
        for (const Decomposition& d :
             {Decomposition::ofPoints(p, box, n),
              Decomposition::ofGrid(glm::uvec3(21, 11, 9), dvec3(-1.0), dvec3(0.1), n)}) {
            const Decomposition e = Decomposition::fromWords(d.toWords());
            ASSERT_EQ(e.bricks().size(), d.bricks().size());
            for (size_t b = 0; b < d.bricks().size(); ++b) {
                EXPECT_EQ(e.bricks()[b].own.lo, d.bricks()[b].own.lo);
                EXPECT_EQ(e.bricks()[b].own.hi, d.bricks()[b].own.hi);
                EXPECT_EQ(e.bricks()[b].cellLo, d.bricks()[b].cellLo);
                EXPECT_EQ(e.bricks()[b].cellHi, d.bricks()[b].cellHi);
            }
            for (int k = 0; k < 20; ++k) {
                const dvec3 eye(3.0 * u(rng), 3.0 * u(rng), 3.0 * u(rng));
                EXPECT_EQ(e.visibilityOrder(eye), d.visibilityOrder(eye));
            }
        }
    }
    std::vector<double> words = Decomposition::ofPoints(p, box, 4).toWords();
    words.pop_back();
    EXPECT_THROW(Decomposition::fromWords(words), Error);
}

}  // namespace
}  // namespace vmls
