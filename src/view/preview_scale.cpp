// The preview levels, the cost model learned from their changes and the hysteresis between them.
#include "view/preview_scale.h"

#include <algorithm>
#include <cmath>

namespace vmls {
namespace {

constexpr double kLowShare = 0.8;   // a level is moved to when predicted within this share
constexpr int kSlowFrames = 2;      // previews over the budget before going coarser
constexpr int kRoomyFrames = 3;     // previews with room before going finer (at first)
constexpr int kMaxRoomyFrames = 24; // ... after moves finer that proved too slow
constexpr int kFailedWithin = 10;   // a move finer undone within this many previews failed
// The fixed work is kept within [0, 1] x level 0's pixel work: from a noisy pair of frames it
// could otherwise come out as anything, and a larger value makes finer levels look almost free.
constexpr double kMaxFixed = 1.0;

// The pixels of `level` in units of level 0's.
double area(int level) { return std::ldexp(1.0, -level); }

}  // namespace

uint32_t PreviewScale::sizeAt(int level, uint32_t full) {
    const double divisor = 4.0 * std::pow(2.0, 0.5 * double(std::clamp(level, 0, kLevels - 1)));
    return std::max(1u, uint32_t(double(full) / divisor + 1e-9));
}

double PreviewScale::predict(double ms, int from, int to) const {
    return ms * (m_fixed + area(to)) / (m_fixed + area(from));
}

int PreviewScale::fitting(double ms, double limitMs, bool finer) const {
    if (finer) {
        int best = m_level;
        for (int k = m_level - 1; k >= 0; --k)
            if (predict(ms, m_level, k) <= limitMs) best = k;
        return best;
    }
    for (int k = m_level + 1; k < kLevels; ++k)
        if (predict(ms, m_level, k) <= limitMs) return k;
    return kLevels - 1;
}

void PreviewScale::moveTo(int level, double ms) {
    if (level > m_level && m_lastFiner && m_sinceChange < kFailedWithin)
        m_roomyNeeded = std::min(2 * m_roomyNeeded, kMaxRoomyFrames);
    m_lastFiner = level < m_level;
    m_changedFrom = m_level;
    m_changedFromMs = ms;
    m_level = level;
    m_slow = 0;
    m_roomy = 0;
    m_sinceChange = 0;
}

// The two previews around a change usually see the same load, so their ratio is that of the
// levels' costs: (fixed + area(fine)) / (fixed + area(coarse)), solved for the fixed work and
// averaged with what was known. A ratio no fixed work explains (above the pixels' ratio, or
// below 1) means the load changed between the two (a stall, a load that ended): it is dropped.
void PreviewScale::learn(int from, double fromMs, int to, double toMs) {
    const int fine = std::min(from, to), coarse = std::max(from, to);
    const double fineMs = from < to ? fromMs : toMs, coarseMs = from < to ? toMs : fromMs;
    if (fine == coarse || !(fineMs > 0.0) || !(coarseMs > 0.0)) return;
    const double rho = fineMs / coarseMs;
    if (!(rho > 1.0) || rho >= area(fine) / area(coarse)) return;
    const double sample =
        std::min((area(fine) - rho * area(coarse)) / (rho - 1.0), kMaxFixed);
    m_fixed = m_learned ? 0.5 * (m_fixed + sample) : sample;
    m_learned = true;
}

void PreviewScale::update(double ms) {
    if (!std::isfinite(ms) || ms < 0.0) return;
    if (m_changedFrom >= 0) {
        learn(m_changedFrom, m_changedFromMs, m_level, ms);
        m_changedFrom = -1;
    }
    ++m_sinceChange;
    if (m_lastFiner && m_sinceChange >= kFailedWithin) m_roomyNeeded = kRoomyFrames;  // it held
    const double low = kLowShare * m_budgetMs;
    if (ms > m_budgetMs) {
        m_roomy = 0;
        if (m_level < kLevels - 1 && (++m_slow >= kSlowFrames || ms > 2.0 * m_budgetMs))
            moveTo(fitting(ms, low, false), ms);
        return;
    }
    m_slow = 0;
    const int target = fitting(ms, low, true);
    if (target == m_level)
        m_roomy = 0;
    else if (++m_roomy >= m_roomyNeeded)
        moveTo(target, ms);
}

}  // namespace vmls
