// CPU reference renderer for small images: the same scene, camera and scheme as the GPU renderer,
// in double precision, multithreaded over rows.
#pragma once

#include <vector>

#include "base/camera.h"
#include "base/rendering.h"
#include "reference/integrator.h"

namespace vmls {

/// Renders every pixel with integrateRay; stats.renderMs is host wall time.
Rendering renderReference(const RegularGrid& grid, const ReconstructionParams& mls,
                          const PreintTables& tables, const IntegratorSettings& settings,
                          const CameraBasis& camera);

/// The same for any field (scattered samples, several spans per ray).
Rendering renderReference(const Field& field, const PreintTables& tables,
                          const IntegratorSettings& settings, const CameraBasis& camera);

}  // namespace vmls
