// CPU reference renderer for small images: the same scene, camera and scheme as the GPU renderer,
// in double precision, multithreaded over rows.
#pragma once

#include "io/image_io.h"
#include "preint/preint_table.h"
#include "reference/camera.h"
#include "reference/standard_integrator.h"
#include "core/render_stats.h"

namespace vmls {

/// Renders every pixel with integrateStandard; stats.renderMs is host wall time.
Image renderReference(const RegularGrid& grid, const MlsGridParams& mls, const PreintTables& tables,
                      const StandardSettings& settings, const CameraBasis& camera,
                      RenderStats& stats);

}  // namespace vmls
