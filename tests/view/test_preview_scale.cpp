// The preview scale's controller fed with synthetic GPU times: fixed work plus work per pixel,
// times a load, as previews on a shared device cost; no window and no device.
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "view/preview_scale.h"

namespace vmls {
namespace {

constexpr uint32_t kWindow = 512;

// A preview's GPU time at `level`: `fixedMs` plus `perPixelMs` for each of its pixels.
struct CostModel {
    double fixedMs = 20.0;
    double perPixelMs = 0.005;
    double at(int level) const {
        double side = double(PreviewScale::sizeAt(level, kWindow));
        return fixedMs + perPixelMs * side * side;
    }
};

// Feeds `frames` previews whose time is cost.at(level) x load(frame) x noise(frame); returns
// the level each preview was rendered at.
std::vector<int> run(PreviewScale& scale, const CostModel& cost, int frames,
                     const std::function<double(int)>& load,
                     const std::function<double(int)>& noise = [](int) { return 1.0; }) {
    std::vector<int> levels;
    for (int i = 0; i < frames; ++i) {
        levels.push_back(scale.level());
        scale.update(cost.at(scale.level()) * load(i) * noise(i));
    }
    return levels;
}

int changes(const std::vector<int>& levels, size_t from = 0) {
    int n = 0;
    for (size_t i = from + 1; i < levels.size(); ++i) n += levels[i] != levels[i - 1];
    return n;
}

// The finest level whose cost fits 0.8 x budget: where the scale settles without a load.
int finestFitting(const CostModel& cost, double budgetMs) {
    for (int k = 0; k < PreviewScale::kLevels; ++k)
        if (cost.at(k) <= 0.8 * budgetMs) return k;
    return PreviewScale::kLevels - 1;
}

TEST(PreviewScale, FixedSizesFromAQuarterToASixteenth) {
    EXPECT_EQ(PreviewScale::sizeAt(0, 512), 128u);
    EXPECT_EQ(PreviewScale::sizeAt(1, 512), 90u);
    EXPECT_EQ(PreviewScale::sizeAt(2, 512), 64u);
    EXPECT_EQ(PreviewScale::sizeAt(3, 512), 45u);
    EXPECT_EQ(PreviewScale::sizeAt(4, 512), 32u);
    EXPECT_EQ(PreviewScale::sizeAt(9, 512), 32u);  // clamped to the coarsest
    EXPECT_EQ(PreviewScale::sizeAt(4, 8), 1u);     // never empty
    PreviewScale scale;
    EXPECT_EQ(scale.level(), 0);
    EXPECT_EQ(scale.of(512), 128u);
}

TEST(PreviewScale, StaysAtAQuarterWhenFast) {
    PreviewScale scale(80.0);
    CostModel cheap{2.0, 1e-5};  // a real GPU: about 2 ms a preview
    std::vector<int> levels = run(scale, cheap, 100, [](int) { return 1.0; });
    for (int l : levels) EXPECT_EQ(l, 0);
}

TEST(PreviewScale, SettlesAtTheFinestLevelThatFits) {
    PreviewScale scale(80.0);
    CostModel cost;  // 128: 102 ms, 90: 60.5, 64: 40.5, 45: 30.1, 32: 25.1
    ASSERT_EQ(finestFitting(cost, 80.0), 1);
    std::vector<int> levels = run(scale, cost, 60, [](int) { return 1.0; });
    EXPECT_EQ(levels.back(), 1);
    EXPECT_LE(changes(levels), 1);  // one move down from level 0, then none
    EXPECT_GT(scale.fixedShare(), 0.1);  // learned from that move: 20 ms of 102 are fixed
    EXPECT_LT(scale.fixedShare(), 0.4);
}

// The experiment in numbers: two busy processes on the cores for the first frames make
// every preview three times as slow; afterwards the scale comes back within a few frames.
TEST(PreviewScale, ReturnsToTheNormalLevelAfterALoad) {
    PreviewScale scale(80.0);
    CostModel cost;
    const int normal = finestFitting(cost, 80.0);
    run(scale, cost, 20, [](int) { return 1.0; });
    ASSERT_EQ(scale.level(), normal);
    const int loadFrames = 15;
    std::vector<int> levels = run(scale, cost, 80, [&](int i) { return i < loadFrames ? 3.0 : 1.0; });
    // Under the load it went coarser: the previews stay near the budget.
    EXPECT_GT(levels[loadFrames - 1], normal);
    // Back at the normal level within a few previews of the load's end, and there it stays.
    int back = -1;
    for (size_t i = loadFrames; i < levels.size(); ++i)
        if (levels[i] == normal) {
            back = int(i) - loadFrames;
            break;
        }
    ASSERT_GE(back, 0) << "the scale did not return to level " << normal;
    EXPECT_LE(back, 6);
    EXPECT_EQ(changes(levels, size_t(loadFrames + back)), 0);
    EXPECT_EQ(levels.back(), normal);
}

TEST(PreviewScale, ReturnsAfterOneVerySlowFrame) {
    PreviewScale scale(80.0);
    CostModel cost;
    run(scale, cost, 20, [](int) { return 1.0; });
    const int normal = scale.level();
    // One preview stalls for 0.6 s (the host swapped, another process took the device).
    std::vector<int> levels = run(scale, cost, 30, [](int i) { return i == 0 ? 10.0 : 1.0; });
    EXPECT_GT(levels[1], normal);  // went coarser at once
    EXPECT_EQ(levels[8], normal);
    EXPECT_EQ(changes(levels, 8), 0);
}

TEST(PreviewScale, RecoversFromTheFloorWithoutALearnedModel) {
    // The first previews already run under a load heavy enough for the coarsest level; the first
    // change teaches the fixed share, and the scale climbs when the load goes.
    PreviewScale scale(80.0);
    CostModel cost{30.0, 0.004};  // 128: 95.5, 90: 62.4, 64: 46.4, 45: 38.1, 32: 34.1
    const int normal = finestFitting(cost, 80.0);
    std::vector<int> levels = run(scale, cost, 60, [](int i) { return i < 20 ? 4.0 : 1.0; });
    EXPECT_EQ(levels[19], PreviewScale::kLevels - 1);
    EXPECT_EQ(levels.back(), normal);
    int back = -1;
    for (size_t i = 20; i < levels.size(); ++i)
        if (levels[i] == normal) {
            back = int(i) - 20;
            break;
        }
    ASSERT_GE(back, 0);
    EXPECT_LE(back, 10);
}

TEST(PreviewScale, DoesNotOscillateWithNoisyTimes) {
    PreviewScale scale(80.0);
    CostModel cost;
    // +-15%, deterministic: a shared machine's jitter.
    auto noise = [](int i) { return 1.0 + 0.15 * std::sin(1.7 * i) * std::cos(0.37 * i); };
    std::vector<int> levels = run(scale, cost, 300, [](int) { return 1.0; }, noise);
    EXPECT_LE(changes(levels, 20), 2);
    EXPECT_EQ(levels.back(), finestFitting(cost, 80.0));
}

// A level that costs about the budget, give or take 10% from frame to frame: without the gap
// between the two bounds the scale would leave it and come back over and over.
TEST(PreviewScale, DoesNotOscillateWhenALevelCostsAboutTheBudget) {
    for (double fixedMs : {0.0, 20.0, 40.0}) {
        CostModel cost;
        cost.fixedMs = fixedMs;
        double side = double(PreviewScale::sizeAt(1, kWindow));
        cost.perPixelMs = (80.0 - fixedMs) / (side * side);
        uint32_t state = 12345u;
        auto noise = [&state](int) {
            state = state * 1664525u + 1013904223u;
            return 0.9 + 0.2 * double(state >> 8) / double(1u << 24);
        };
        PreviewScale scale(80.0);
        std::vector<int> levels = run(scale, cost, 400, [](int) { return 1.0; }, noise);
        EXPECT_LE(changes(levels, 40), 1) << "fixed " << fixedMs << " ms";
    }
}

TEST(PreviewScale, DoesNotOscillateBetweenTwoLevelsNearTheBudget) {
    // Every level's cost sits just off a threshold: level 1 costs a little over the budget,
    // level 2 a little under 0.8 x budget would allow level 1 if the model were too optimistic.
    for (double fixedMs : {0.0, 10.0, 30.0, 50.0}) {
        for (double level1Ms : {70.0, 79.0, 81.0, 90.0, 120.0}) {
            CostModel cost;
            cost.fixedMs = fixedMs;
            double side = double(PreviewScale::sizeAt(1, kWindow));
            cost.perPixelMs = std::max(level1Ms - fixedMs, 1.0) / (side * side);
            PreviewScale scale(80.0);
            std::vector<int> levels = run(scale, cost, 200, [](int) { return 1.0; });
            EXPECT_LE(changes(levels, 30), 0) << "fixed " << fixedMs << " ms, level 1 "
                                             << level1Ms << " ms";
            EXPECT_LE(cost.at(levels.back()), 80.0 + 1e-9)
                << "settled over the budget: fixed " << fixedMs << ", level 1 " << level1Ms;
        }
    }
}

TEST(PreviewScale, StaysAtTheFloorWhenEvenItIsSlow) {
    PreviewScale scale(80.0);
    CostModel slow{300.0, 0.01};
    std::vector<int> levels = run(scale, slow, 30, [](int) { return 1.0; });
    EXPECT_EQ(levels.back(), PreviewScale::kLevels - 1);
    EXPECT_EQ(changes(levels, 5), 0);
}

TEST(PreviewScale, IgnoresTimesThatAreNotTimes) {
    PreviewScale scale(80.0);
    for (int i = 0; i < 10; ++i) {
        scale.update(std::nan(""));
        scale.update(-1.0);
        scale.update(INFINITY);
    }
    EXPECT_EQ(scale.level(), 0);
}

TEST(PreviewScale, PredictsFromTheFixedShare) {
    PreviewScale scale(80.0);
    // Without a learned share the cost is all per pixel: half the pixels, half the time.
    EXPECT_DOUBLE_EQ(scale.predict(100.0, 0, 1), 50.0);
    EXPECT_DOUBLE_EQ(scale.predict(50.0, 1, 0), 100.0);
    EXPECT_DOUBLE_EQ(scale.predict(40.0, 2, 2), 40.0);
}

}  // namespace
}  // namespace vmls
