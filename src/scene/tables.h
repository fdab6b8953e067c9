// The preintegration tables of a scene (Sec. 5): the transfer function with its isosurfaces, the
// lengths the scheme uses, and the quadrature step.
#pragma once

#include <vector>

#include "base/scene.h"
#include "preint/preint_table.h"

namespace vmls {

struct Prepared;

/// The tables' largest quadrature step (Sec. 5), units: the scene's table_step, else the longest
/// table length. The sub-steps are bounded by optical depth 0.25 as well and the colour of each
/// transfer-function piece is exact, so the step never limits accuracy: from 1/16 to 256 times the
/// shortest length the texels agree to 6e-8 (docs/stability.md, table accuracy). It was a quarter
/// of the shortest length, which made the standard scheme's 7 clip levels 2x slower to build.
double tableQuadratureStep(const IntegrationParams& integration, const std::vector<double>& lengths);

/// The preintegration tables of the scene's transfer function for the scheme's lengths; ms is set
/// to the build time. Progress shows on a terminal.
PreintTables buildTables(const Prepared& p, double& ms);

/// The same for a scene whose transfer function, integration or lighting was edited, over the
/// scalar range `range`; with `quiet`, no progress (a background build). Throws Error for
/// scheme = "auto", which must be resolved first (scene/auto_scheme.h).
PreintTables buildTables(const Scene& scene, dvec2 range, double& ms, bool quiet);

/// The scene's tables for the given halving `lengths` and quadrature step (the auto pilot's
/// chain of lengths).
PreintTables buildTables(const Scene& scene, dvec2 range, const std::vector<double>& lengths,
                         double maxStep, double& ms, bool quiet);

}  // namespace vmls
