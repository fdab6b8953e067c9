// Integrator settings and grids the tests build often: a standard or adaptive scheme with given
// lengths, shading over a volume, and the paper's Marschner-Lobb grid.
#pragma once

#include "base/integrator_settings.h"
#include "base/volume_params.h"
#include "volume/regular_grid.h"

namespace vmls::testing {

/// The standard scheme at `step` (units) with early termination at `opacityCutoff`.
inline IntegratorSettings standardSettings(double step, double opacityCutoff = 0.99) {
    IntegratorSettings s;
    s.integration.scheme = Scheme::Standard;
    s.integration.step = step;
    s.integration.opacityCutoff = opacityCutoff;
    return s;
}

/// The adaptive scheme with l_min, l_max (units) and epsilon (Eq. 17), subdivided as the paper
/// does (bisection; `predicted` switches).
inline IntegratorSettings adaptiveSettings(double lMin, double lMax, double epsilon,
                                           double opacityCutoff = 0.99, bool extrema = true) {
    IntegratorSettings s;
    s.integration.scheme = Scheme::Adaptive;
    s.integration.subdivision = Subdivision::Bisection;
    s.integration.lMin = lMin;
    s.integration.lMax = lMax;
    s.integration.epsilon = epsilon;
    s.integration.opacityCutoff = opacityCutoff;
    s.integration.extrema = extrema;
    return s;
}

/// `s` (adaptive) with the predicted subdivision instead of the paper's bisection.
inline IntegratorSettings predicted(IntegratorSettings s) {
    s.integration.subdivision = Subdivision::Predicted;
    return s;
}

/// `s` shaded with `lighting` over a volume of transfer range `range` and length unit `unit`.
inline IntegratorSettings lit(IntegratorSettings s, const LightingParams& lighting, dvec2 range,
                              double unit) {
    return IntegratorSettings::of(s.integration, lighting, range, unit);
}

/// The default [volume]: Marschner-Lobb on the paper's 41^3 grid over [-1, 1]^3.
inline RegularGrid marschnerLobbGrid() {
    const VolumeParams d;
    return sampleMarschnerLobb(d.dims, d.origin, d.spacing);
}

}  // namespace vmls::testing

namespace vmls {
/// The subdivision's scene-file spelling in test names and messages.
inline void PrintTo(Subdivision s, std::ostream* os) { *os << toString(s); }
}  // namespace vmls
