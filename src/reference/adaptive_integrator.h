// CPU reference of the adaptive preintegration scheme (Sec. 4.2, 4.3, 5), written as the same state
// machine as shaders/raycast_adaptive.comp so that both take the same subdivision decisions.
#pragma once

#include "reference/standard_integrator.h"

namespace vmls {

/// Parameters of the adaptive scheme (lengths in units).
struct AdaptiveSettings {
    double lMin = 0.16;
    double lMax = 2.6;
    double epsilon = 0.03;        // Eq. 17 threshold
    double opacityCutoff = 0.99;  // early termination
    bool extrema = true;          // Eq. 18: subdivide where the directional derivative changes sign
};

/// Integrates one ray: each span inside the field's domain is cut into l_max intervals from the entry point
/// (the last one clipped, then cut into table lengths); an interval is split while Eq. 17 or
/// Eq. 18 asks for it, down to l_min. tables.lengths must be adaptiveLengths(lMax, lMin).
RayResult integrateAdaptive(const Field& field, const PreintTables& tables,
                            const AdaptiveSettings& settings, const Lighting& lighting,
                            const dvec3& eye, const dvec3& dir);

}  // namespace vmls
