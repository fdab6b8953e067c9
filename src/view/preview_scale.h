// The resolution of the window's previews while the view moves: one of a few fixed sizes, picked
// from the device time of the previews with hysteresis, so that a passing load costs a few coarse
// frames and no more.
#pragma once

#include <cstdint>

namespace vmls {

/// The GPU time a preview aims at, ms: previews at 10 frames/s or more, with the host's share.
inline constexpr double kPreviewBudgetMs = 80.0;

/// Picks the preview's level from the GPU time (RenderStats::renderMs) of the previews shown.
///
/// Levels are 1/4 of the window per axis (level 0) down to 1/16 (the coarsest) in steps of
/// sqrt 2, each with half the pixels of the one above. A preview costs fixed work plus work per
/// pixel, both scaled by whatever load the device has; their proportion does not depend on the
/// load, so the controller learns it from the frames on either side of each change (until then
/// it takes the cost as all per pixel, which overestimates a finer level) and predicts any
/// level's time from the current one's.
///
/// It goes coarser after two previews over the budget (or one over twice it) and finer after
/// three previews with room, in both cases to the finest level predicted within 0.8 x budget.
/// Between 0.8 x budget and the budget nothing changes, and a level moved to is predicted to fit:
/// the scale does not flip back and forth, and once a load has passed the previews' times fall
/// and it returns to the finest level that fits. A move finer that proves too slow doubles the
/// previews with room it waits for next time (up to 24).
class PreviewScale {
public:
    /// Levels: 0 (1/4 per axis) to kLevels - 1 (1/16).
    static constexpr int kLevels = 5;

    /// At level 0 with the given budget (ms of GPU time per preview).
    explicit PreviewScale(double budgetMs = kPreviewBudgetMs) : m_budgetMs(budgetMs) {}

    /// The preview's size along an axis of `full` pixels at the current level (at least 1).
    uint32_t of(uint32_t full) const { return sizeAt(m_level, full); }
    /// The size along an axis of `full` pixels at `level` (clamped to the levels; at least 1).
    static uint32_t sizeAt(int level, uint32_t full);
    /// The current level.
    int level() const { return m_level; }
    /// The learned fixed work of a preview, in units of level 0's work per pixel summed over its
    /// pixels (0 until the first change: all work per pixel).
    double fixedShare() const { return m_fixed; }
    /// The predicted GPU time at `to` of a preview that took `ms` at `from`.
    double predict(double ms, int from, int to) const;

    /// Adapts the level to a preview rendered at the current level that took `gpuMs` on the
    /// device. Non-finite or negative times are ignored.
    void update(double gpuMs);

private:
    // The finest level whose predicted time fits `limitMs`, from a frame of `ms` at the current
    // level, among levels finer (finer = true) or coarser than the current one; the current level
    // when none finer fits, the coarsest when none coarser does.
    int fitting(double ms, double limitMs, bool finer) const;
    void moveTo(int level, double ms);
    void learn(int from, double fromMs, int to, double toMs);

    double m_budgetMs;
    int m_level = 0;
    double m_fixed = 0.0;         // fixed work, see fixedShare()
    bool m_learned = false;       // m_fixed comes from a change, not the prior
    int m_slow = 0;               // consecutive previews over the budget
    int m_roomy = 0;              // consecutive previews with a finer level predicted to fit
    int m_roomyNeeded = 3;        // ... before moving finer
    int m_sinceChange = 0;        // previews since the last change
    bool m_lastFiner = false;     // the last change went finer
    int m_changedFrom = -1;       // the level before the last change, until the next preview
    double m_changedFromMs = 0.0; // ... and the time of its last preview
};

}  // namespace vmls
