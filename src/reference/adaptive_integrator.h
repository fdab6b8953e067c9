// CPU reference of the adaptive preintegration scheme (Sec. 4.2, 4.3, 5), written as the same state
// machine as shaders/raycast_adaptive.comp so that both take the same subdivision decisions.
#pragma once

#include "reference/standard_integrator.h"

namespace vmls {

/// Integrates one ray: each span inside the field's domain is cut into l_max intervals from the entry point
/// (the last one clipped, then cut into table lengths); an interval is split while Eq. 17 or
/// Eq. 18 asks for it, down to l_min (settings.integration's l_min, epsilon, extrema and opacity
/// cutoff). tables.lengths must be adaptiveLengths(lMax, lMin). With `skip`, the l_max intervals
/// that lie wholly inside a transparent stretch of macrocells are passed (the others stay where
/// they were), as shaders/raycast_adaptive.comp.
RayResult integrateAdaptive(const Field& field, const PreintTables& tables,
                            const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir,
                            const SkipMask* skip = nullptr);

}  // namespace vmls
