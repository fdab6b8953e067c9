// CPU reference renderer for small images: the same scene, camera and scheme as the GPU renderer,
// in double precision, multithreaded over rows.
#pragma once

#include <vector>

#include "core/render_stats.h"
#include "io/image_io.h"
#include "reference/camera.h"
#include "reference/integrator.h"

namespace vmls {

/// An image with what it cost: MLS evaluations per pixel (row-major like the image) and totals.
struct Rendering {
    Image image;
    std::vector<uint32_t> evaluations;
    RenderStats stats;
};

/// Renders every pixel with integrateRay; stats.renderMs is host wall time.
Rendering renderReference(const RegularGrid& grid, const ReconstructionParams& mls,
                          const PreintTables& tables, const IntegratorSettings& settings,
                          const CameraBasis& camera);

/// The same for any field (scattered samples, several spans per ray).
Rendering renderReference(const Field& field, const PreintTables& tables,
                          const IntegratorSettings& settings, const CameraBasis& camera);

/// Fills the totals of stats (rays, evaluations, mean/max per ray, lane occupancy for groups of
/// 8 horizontally neighbouring pixels, as a GPU subgroup of 8 sees them) from per-pixel counts.
void summarizeEvaluations(const std::vector<uint32_t>& evaluations, uint32_t width,
                          RenderStats& stats);

}  // namespace vmls
