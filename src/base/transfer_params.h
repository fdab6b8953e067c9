// The [transfer] section: the piecewise-linear transfer function's control points and the
// isosurfaces merged into it as narrow peaks.
#pragma once

#include <vector>

#include "core/math.h"

namespace vmls {

/// One control point of the piecewise-linear transfer function.
struct TransferPoint {
    double s = 0.0;            // scalar value
    dvec3 color{0.0};          // emitted colour c(s), linear RGB
    double tau = 0.0;          // extinction per unit length (sample-spacing units), >= 0
};

/// [[transfer.iso]]: an isosurface as a narrow triangular peak of the transfer function.
struct IsoPeak {
    double value = 0.0;  // isovalue s
    dvec3 color{1.0};    // colour at the peak
    double tau = 1.0;    // extinction at the peak (per unit), >= 0
    double width = 0.0;  // half-width of the peak in scalar units, > 0 (0: 1% of the range)
};

/// [transfer]: points = [[s, r, g, b, tau], ...], s ascending. Empty = default ramp over range.
struct TransferParams {
    std::vector<TransferPoint> points;
    std::vector<IsoPeak> isos;  // merged into points as narrow peaks (mergeIsoPeaks)
};

}  // namespace vmls
