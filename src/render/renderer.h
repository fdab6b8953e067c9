// GPU renderer of a regular grid or of scattered samples (mesh vertices, points), reconstructed by
// MLS or a reference method, with the standard, truth or adaptive preintegrated
// scheme: owns the GPU resources of one scene and renders the image in tiles of rows, each in
// bounded passes until every ray of the tile is finished.
#pragma once

#include <memory>
#include <vector>

#include "base/camera.h"
#include "base/integrator_settings.h"
#include "base/reconstruction_params.h"
#include "base/rendering.h"
#include "gpu/compute_kernel.h"
#include "gpu/gpu_buffer.h"
#include "points/octree.h"
#include "points/point_set.h"
#include "preint/preint_table.h"
#include "shared/raycast_layout.h"
#include "skip/value_ranges.h"
#include "volume/regular_grid.h"

namespace vmls {

/// Volume samples of a regular grid on the GPU as uniform texel buffers (R32F): one, or, past
/// what one holds (maxTexelBufferElements, or `partLimit` samples where tests set it), up to
/// VMLS_VOLUME_PARTS parts of 2^partShift() samples each (lib/bindings.glsl volumeSample).
class GpuGrid {
public:
    GpuGrid(const GpuContext& ctx, const RegularGrid& grid, size_t partLimit = 0);
    /// Binds the parts (the unused part bindings to part 0).
    void bind(ComputeKernel& kernel) const;
    /// 0: one texel buffer; else log2 of the samples per part (VMLS_SC_VOLUME_SHIFT).
    uint32_t partShift() const { return m_shift; }
    size_t parts() const { return m_parts.size(); }
    /// Device bytes of the samples.
    uint64_t bytes() const;

private:
    struct Part {
        GpuBuffer buffer;
        vk::raii::BufferView view{nullptr};
    };
    std::vector<Part> m_parts;
    uint32_t m_shift = 0;
};

/// The tets and vertex gradients of method = "tet_linear" (the octree then lists tets).
struct TetTexels {
    std::vector<glm::uvec4> tets;          // vertex indices
    std::vector<vec4> vertexGradients;     // xyz world units
};

/// Scattered samples and their redundant octree on the GPU as uniform texel buffers (positions
/// and values RGBA32F, radii R32F, ellipsoids' metrics RGBA32F, nodes RG32UI, references R32UI);
/// without points (or without ellipsoids), one-texel placeholders, since every kernel declares
/// the bindings.
class GpuPoints {
public:
    /// Positions are uploaded relative to `origin` (world; see renderOrigin).
    GpuPoints(const GpuContext& ctx, const PointSet* points, const RedundantOctree* octree,
              const TetTexels* tets = nullptr, const dvec3& origin = dvec3(0.0));
    void bind(ComputeKernel& kernel) const;
    /// Device bytes of the samples, supports, octree and tets.
    uint64_t bytes() const;

private:
    GpuBuffer m_samples, m_balls, m_metrics, m_nodes, m_refs, m_tets, m_gradients;
    vk::raii::BufferView m_samplesView{nullptr}, m_ballsView{nullptr}, m_metricsView{nullptr},
        m_nodesView{nullptr}, m_refsView{nullptr}, m_tetsView{nullptr}, m_gradientsView{nullptr};
};

/// The octree's part of the uniform parameters, and the length unit of the points.
void describePoints(shared::RenderParams& params, const PointSet& points,
                    const RedundantOctree& octree, const dvec3& origin = dvec3(0.0));

/// The world position the GPU's coordinates are relative to: the centre of the domain, so that
/// float positions keep their digits however far the volume lies from 0 (subtracted in double on
/// the host). Method "analytic" evaluates the Marschner-Lobb function at world positions and
/// keeps 0.
dvec3 renderOrigin(const Box& domain, const ReconstructionParams& mls);

/// Fills the uniform parameters shared by the ray casters and the probe; positions relative to
/// `origin` (world).
shared::RenderParams makeRenderParams(const RegularGrid& grid, const ReconstructionParams& mls,
                                      const PreintTables* tables,
                                      const IntegratorSettings& settings,
                                      const CameraBasis& camera,
                                      const dvec3& origin = dvec3(0.0));

/// Loop trips one MLS evaluation may take (index window rows and candidates), for the pass budget.
uint32_t loopTripsPerEvaluation(const ReconstructionParams& mls);

/// The 2^3 grid of zeros bound where a kernel works on scattered samples.
RegularGrid placeholderGrid();

class Renderer {
public:
    Renderer(const GpuContext& ctx, const RegularGrid& grid, const ReconstructionParams& mls,
             const PreintTables& tables, const IntegratorSettings& settings);
    /// Scattered samples (mesh vertices, points) by MLS through the octree; rays integrate over
    /// `domain` or the spans given by setSpans. The references must outlive the renderer.
    /// With `tets` (method = "tet_linear") the octree lists tets instead of samples.
    Renderer(const GpuContext& ctx, const PointSet& points, const RedundantOctree& octree,
             const Box& domain, const ReconstructionParams& mls, const PreintTables& tables,
             const IntegratorSettings& settings, const TetTexels* tets = nullptr);

    /// Renders the image the camera sees; stats.renderMs sums GPU timestamps over all passes.
    Rendering render(const CameraBasis& camera);

    /// The tables given at construction were rebuilt in place for a new transfer function (same
    /// size, lengths and weighting): uploads them again for the next render.
    void reloadTables();

    /// Compiles the ray caster's pipeline for rays with spans (setSpans) or without, if not yet
    /// done; render() calls it, a caller may call it early (on another thread) to take the
    /// compile out of the first frame.
    ComputeKernel& prepareKernel(bool spans);

    /// Loop-trip budget of one invocation in one pass (below lavapipe's 65,535); tests may change it.
    void setTripBudget(uint32_t trips) { m_tripBudget = trips; }
    /// Rays per tile (ray states are allocated for one tile); tests may lower it.
    void setTileRays(uint32_t rays) { m_tileRays = rays; }
    /// Uploads the grid again in parts of at most `samples` (0: as many as a texel buffer
    /// holds), so that tests split small volumes as large ones are.
    void setVolumePartLimit(size_t samples);
    size_t volumeParts() const { return m_gpuGrid->parts(); }
    /// Device bytes of the volume: its samples and neighbour structure (a grid's parts, or the
    /// points' samples, supports, octree and tets), without tables, ray states or the hull.
    uint64_t volumeBytes() const { return m_gpuGrid->bytes() + m_gpuPoints.bytes(); }
    /// Integrate over these spans per pixel (row-major, the image's size) instead of the box.
    void setSpans(std::vector<shared::RaySpans> spans) { m_spans = std::move(spans); }
    /// Render only rows [first, first + count) of the image (the others stay transparent, with
    /// no evaluations): a tile of an image-parallel render. count 0: every row.
    void setRows(uint32_t first, uint32_t count) { m_rowFirst = first; m_rowCount = count; }
    /// Rays that continue a composite (data-parallel rendering, src/distributed): pixel p's ray
    /// starts with `colors[p]` accumulated in front of it (premultiplied; the opacity cutoff
    /// counts it), and where `finished[p]` is set it keeps that colour and is not cast. Both the
    /// image's size, row-major; empty: every ray starts transparent.
    void setRayStarts(std::vector<vec4> colors, std::vector<uint8_t> finished);
    /// Leap over the macrocells of `ranges` the tables make transparent (empty-space skipping),
    /// classified now and on every reloadTables; null: no skipping. Must outlive the renderer.
    void setValueRanges(const ValueRangeGrid* ranges);

private:
    bool skipActive() const;
    /// The adaptive scheme, with either subdivision; with the predicted one.
    bool adaptive() const { return m_settings.integration.scheme == Scheme::Adaptive; }
    bool predicted() const {
        return adaptive() && m_settings.integration.subdivision == Subdivision::Predicted;
    }
    Renderer(const GpuContext& ctx, std::unique_ptr<RegularGrid> ownGrid, const RegularGrid* grid,
             const PointSet* points, const RedundantOctree* octree, const TetTexels* tets,
             const Box& domain, const ReconstructionParams& mls, const PreintTables& tables,
             const IntegratorSettings& settings);

    const GpuContext& m_ctx;
    std::unique_ptr<RegularGrid> m_ownGrid;  // the placeholder grid of the points renderer
    const RegularGrid* m_grid;
    const PointSet* m_points = nullptr;
    const RedundantOctree* m_octree = nullptr;
    Box m_domain;
    ReconstructionParams m_mls;
    dvec3 m_origin;  // renderOrigin
    const PreintTables& m_tables;
    IntegratorSettings m_settings;
    std::unique_ptr<GpuGrid> m_gpuGrid;
    GpuPoints m_gpuPoints;
    GpuBuffer m_tableBuffer;
    vk::raii::BufferView m_tableView{nullptr};
    std::vector<shared::RaySpans> m_spans;
    const ValueRangeGrid* m_ranges = nullptr;  // empty-space skipping, or none
    SkipMask m_skipMask;                       // its transparent macrocells for m_tables
    std::unique_ptr<GpuBuffer> m_skipBuffer;   // one placeholder texel without skipping
    vk::raii::BufferView m_skipView{nullptr};
    uint32_t m_tripBudget = 60000;
    uint32_t m_tileRays = 1u << 19;  // at most, and what one storage buffer of states holds
    uint32_t m_rowFirst = 0, m_rowCount = 0;  // setRows
    std::vector<vec4> m_startColors;          // setRayStarts
    std::vector<uint8_t> m_startFinished;
    std::unique_ptr<ComputeKernel> m_kernel;  // the ray caster, kept across frames
    bool m_kernelDomain = false;              // whether m_kernel was built for ray spans
    bool m_kernelSkip = false;                // and with empty-space skipping
};

/// Evaluates MLS at given points on the GPU with the same code the ray casters use.
std::vector<shared::ProbeResult> probeMls(const GpuContext& ctx, const RegularGrid& grid,
                                          const ReconstructionParams& mls,
                                          const std::vector<dvec3>& points);

/// The same over scattered samples, neighbours by the redundant octree.
std::vector<shared::ProbeResult> probeMlsPoints(const GpuContext& ctx, const PointSet& samples,
                                                const RedundantOctree& octree,
                                                const ReconstructionParams& mls,
                                                const std::vector<dvec3>& points,
                                                const TetTexels* tets = nullptr);

/// The octree query on the GPU: for each point the indices of the samples whose support holds
/// it, as the shaders find them (the leaf's list filtered by distance), in list order.
std::vector<std::vector<uint32_t>> probeOctree(const GpuContext& ctx, const PointSet& samples,
                                               const RedundantOctree& octree,
                                               const std::vector<dvec3>& points);

/// Loop trips of one MLS evaluation over the octree: the descent and the longest leaf list.
uint32_t loopTripsPerEvaluation(const ReconstructionParams& mls, const RedundantOctree& octree);

}  // namespace vmls
