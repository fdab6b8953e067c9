// GPU renderer of a regular-grid MLS volume with the standard preintegrated scheme: owns the GPU
// resources of one scene and dispatches bounded passes until every ray is finished.
#pragma once

#include <memory>
#include <vector>

#include "core/render_stats.h"
#include "gpu/compute_kernel.h"
#include "gpu/gpu_buffer.h"
#include "io/image_io.h"
#include "preint/preint_table.h"
#include "reference/camera.h"
#include "reference/standard_integrator.h"
#include "shared/raycast_layout.h"

namespace vmls {

/// Volume samples of a regular grid on the GPU as a uniform texel buffer (R32F).
class GpuGrid {
public:
    GpuGrid(const GpuContext& ctx, const RegularGrid& grid);
    vk::BufferView view() const { return *m_view; }

private:
    GpuBuffer m_buffer;
    vk::raii::BufferView m_view{nullptr};
};

/// Fills the uniform parameters shared by the ray caster and the probe.
shared::RenderParams makeRenderParams(const RegularGrid& grid, const MlsGridParams& mls,
                                      const PreintTables* tables, const StandardSettings& settings,
                                      const CameraBasis& camera);

/// Loop trips one MLS evaluation may take (index window rows and candidates), for the pass budget.
uint32_t loopTripsPerEvaluation(double support);

class Renderer {
public:
    Renderer(const GpuContext& ctx, const RegularGrid& grid, const MlsGridParams& mls,
             const PreintTables& tables, const StandardSettings& settings);

    /// Renders the image the camera sees; stats.renderMs sums GPU timestamps over passes.
    Image render(const CameraBasis& camera, RenderStats& stats);

    /// Trip budget of one invocation in one pass (below lavapipe's 65,535); tests may lower it.
    void setTripBudget(uint32_t trips) { m_tripBudget = trips; }

private:
    const GpuContext& m_ctx;
    const RegularGrid& m_grid;
    MlsGridParams m_mls;
    const PreintTables& m_tables;
    StandardSettings m_settings;
    GpuGrid m_gpuGrid;
    GpuBuffer m_tableBuffer;
    vk::raii::BufferView m_tableView{nullptr};
    uint32_t m_tripBudget = 60000;
};

/// Evaluates MLS at given points on the GPU with the same code the ray caster uses.
std::vector<shared::ProbeResult> probeMls(const GpuContext& ctx, const RegularGrid& grid,
                                          const MlsGridParams& mls,
                                          const std::vector<dvec3>& points);

}  // namespace vmls
