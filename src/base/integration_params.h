// The [integration] section: the scheme that integrates along rays (Sec. 4) and its lengths, in
// units of the length unit (the smallest grid spacing, or the median nearest-neighbour distance).
#pragma once

#include <cstdint>
#include <optional>

#include "base/options.h"

namespace vmls {

/// Largest l_max / l_min: the subdivision stack is log2 of it + 1 deep (and one table per level).
constexpr double kMaxAdaptiveRatio = 4096.0;

/// [integration]: lengths in units.
struct IntegrationParams {
    Scheme scheme = Scheme::Standard;
    double targetRmse = 0.01;     // auto: the RMSE against the truth to meet, in (0, 1]
    double step = 0.5;            // standard-scheme step, > 0
    double opacityCutoff = 0.99;  // early ray termination threshold, in (0, 1]
    uint32_t tableSize = 512;     // N of the N x N preintegration tables, >= 2
    std::optional<double> tableStep;  // quadrature step of the tables, units, in [1e-5, 100];
                                      // default: the longest table length
    double lMin = 0.16;           // adaptive: shortest interval, > 0
    double lMax = 2.0;            // adaptive: longest interval, >= lMin, lMax/lMin <= 4096
                                  // (2, not the paper's 2.6: docs/stability.md, study 4)
    double epsilon = 0.03;        // adaptive: error threshold of Eq. 17, > 0
    bool extrema = true;          // adaptive: subdivide on a derivative sign change (Eq. 18)
    Subdivision subdivision = Subdivision::Predicted;  // adaptive: how a rejected interval is cut
    bool skipEmpty = true;        // leap over macrocells the transfer function makes transparent
    double truthStep = 0.01;      // truth: the very small constant step, > 0

    /// The constant step of the standard scheme: step, or truthStep for the truth scheme.
    double standardStep() const { return scheme == Scheme::Truth ? truthStep : step; }
};

}  // namespace vmls
