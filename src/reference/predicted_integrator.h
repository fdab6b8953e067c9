// CPU reference of the adaptive scheme with predicted subdivision, written as the same state
// machine as shaders/raycast_predicted.comp so that both take the same decisions.
#pragma once

#include "reference/standard_integrator.h"

namespace vmls {

/// Integrates one ray with the adaptive scheme's pieces (l_max intervals from each span's entry,
/// the last one clipped by the exit) and the paper's test (Eq. 17, 18) made once per piece: a
/// piece it accepts is composited as its two Hermite halves; a piece it splits is cut into 2^L
/// equal sub-intervals of a table length, L predicted from how far the test missed (the relative
/// error of an interval falls as its length squared), down to l_min, each composited as its
/// Hermite halves too. No stack: one evaluation per sub-interval end. settings.integration's l_min, epsilon,
/// extrema and opacity cutoff apply; tables.lengths must be adaptiveLengths(lMax, lMin). With
/// `skip`, the l_max intervals wholly inside a transparent stretch are passed, as
/// integrateAdaptive.
RayResult integratePredicted(const Field& field, const PreintTables& tables,
                             const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir,
                             const SkipMask* skip = nullptr);

/// Sub-interval level of a split piece judged at level p0: p0 plus ceil(log4(rho)) (at least
/// one, at most `finest`), rho = (1 - alpha) |C1 - C2| / (eps |C1|) the factor by which Eq. 17
/// missed (clamped to [1, 2^24]; a split by Eq. 18 alone has rho = 1).
uint32_t predictedLevel(uint32_t p0, uint32_t finest, double rho);

}  // namespace vmls
