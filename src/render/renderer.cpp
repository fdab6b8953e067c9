// Uploads, the tile and pass loops with a live-ray counter, timestamps, and read-back into a
// Rendering.
#include "render/renderer.h"

#include <bit>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/progress.h"
#include "gpu/gpu_timer.h"
#include "render/render_params.h"
#include "shader_registry.h"

namespace vmls {
namespace {

constexpr uint32_t kWorkgroup = 8;  // 8 x 8 rays, a subgroup of 8 on a row or a 4 x 2 block (lib/band.glsl)

vk::BufferUsageFlags texelUsage() { return vk::BufferUsageFlagBits::eUniformTexelBuffer; }

/// The bindings of every kernel that reconstructs (shaders/lib/bindings.glsl): the grid, the
/// scattered samples with their octree and the tets, plus the kernel's own.
std::vector<KernelBinding> reconstructionBindings(std::vector<KernelBinding> own) {
    using T = vk::DescriptorType;
    for (uint32_t b : {VMLS_BINDING_VOLUME, VMLS_BINDING_VOLUME_PART, VMLS_BINDING_VOLUME_PART + 1,
                       VMLS_BINDING_VOLUME_PART + 2, VMLS_BINDING_POINTS, VMLS_BINDING_POINT_BALLS,
                       VMLS_BINDING_OCTREE_NODES, VMLS_BINDING_OCTREE_REFS, VMLS_BINDING_TETS,
                       VMLS_BINDING_VERTEX_GRADIENTS, VMLS_BINDING_POINT_METRICS})
        own.push_back({b, T::eUniformTexelBuffer});
    own.push_back({VMLS_BINDING_PARAMS, T::eUniformBuffer});
    own.push_back({VMLS_BINDING_VIEW, T::eStorageBuffer});
    return own;
}

/// The specialization constants of every kernel that reconstructs (shaders/lib/bindings.glsl):
/// the method and its MLS options, the neighbour search (the octree over scattered `points`, else
/// the grid's index window) and the samples' supports, plus the kernel's own.
SpecializationConstants reconstructionConstants(const ReconstructionParams& mls,
                                                const PointSet* points, const GpuGrid& grid,
                                                SpecializationConstants own) {
    const int neighbours = points ? VMLS_NEIGHBOURS_OCTREE : VMLS_NEIGHBOURS_GRID;
    const int support =
        points && points->ellipsoidal() ? VMLS_SUPPORT_ELLIPSOID : VMLS_SUPPORT_BALL;
    own.insert(own.end(), {{VMLS_SC_BASIS, uint32_t(mls.basis)},
                           {VMLS_SC_GRADIENT, uint32_t(mls.gradient)},
                           {VMLS_SC_METHOD, uint32_t(mls.method)},
                           {VMLS_SC_WEIGHT, uint32_t(mls.weight)},
                           {VMLS_SC_NEIGHBOURS, uint32_t(neighbours)},
                           {VMLS_SC_SUPPORT, uint32_t(support)},
                           {VMLS_SC_PIVOT, std::bit_cast<uint32_t>(float(mls.pivot))},
                           {VMLS_SC_VOLUME_SHIFT, grid.partShift()}});
    return own;
}

std::vector<KernelBinding> raycastBindings() {
    using T = vk::DescriptorType;
    return reconstructionBindings({{VMLS_BINDING_TABLES, T::eUniformTexelBuffer},
                                   {VMLS_BINDING_RAYS, T::eStorageBuffer},
                                   {VMLS_BINDING_COUNTERS, T::eStorageBuffer},
                                   {VMLS_BINDING_SPANS, T::eStorageBuffer},
                                   {VMLS_BINDING_SKIP, T::eUniformTexelBuffer}});
}

}  // namespace

dvec3 renderOrigin(const Box& domain, const ReconstructionParams& mls) {
    if (mls.method == Method::Analytic || mls.gpuWorldFrame) return dvec3(0.0);
    return 0.5 * (domain.lo + domain.hi);
}

RegularGrid placeholderGrid() {
    RegularGrid g;
    g.dims = uvec3(2);
    g.values.assign(8, 0.0f);
    return g;
}

namespace {

/// A texel buffer of `data` (one placeholder element when empty) and its view.
template <class T>
GpuBuffer texelBuffer(const GpuContext& ctx, const std::vector<T>& data) {
    GpuBuffer b(ctx, std::max<size_t>(data.size(), 1) * sizeof(T),
                vk::BufferUsageFlagBits::eUniformTexelBuffer);
    if (data.size() > ctx.limits().maxTexelBufferElements)
        fail("a buffer of ", data.size(), " elements exceeds the device's ",
             ctx.limits().maxTexelBufferElements, " texel-buffer elements");
    if (!data.empty()) b.upload(std::span<const T>(data));
    return b;
}

std::vector<vec4> pointTexels(const PointSet* p, const dvec3& origin) {
    std::vector<vec4> out;
    if (p)
        for (size_t i = 0; i < p->size(); ++i)
            out.emplace_back(vec3(p->positions[i] - origin), p->values[i]);
    return out;
}

/// Ball supports (VMLS_BINDING_POINT_BALLS): position and 1 / h_i^2; none for ellipsoids.
std::vector<vec4> ballTexels(const PointSet* p, const dvec3& origin) {
    std::vector<vec4> out;
    if (p && !p->ellipsoidal())
        for (size_t i = 0; i < p->size(); ++i)
            out.emplace_back(vec3(p->positions[i] - origin), float(1.0 / (p->radii[i] * p->radii[i])));
    return out;
}

/// Ellipsoidal supports, VMLS_METRIC_TEXELS per sample (VMLS_BINDING_POINT_METRICS); none for
/// balls.
std::vector<vec4> metricTexels(const PointSet* p) {
    std::vector<vec4> out;
    if (p && p->ellipsoidal())
        for (const glm::dmat3& m : p->metrics) {
            const glm::mat3 metric(m);
            out.push_back(shared::metricTexel0(metric));
            out.push_back(shared::metricTexel1(metric));
        }
    return out;
}

// What the host needs to know of a ray's final state, whatever the scheme's state struct.
struct FinalRay {
    vec4 color;
    glm::uvec4 info;  // x = state, z = evaluations, w = fallbacks
};

}  // namespace

GpuGrid::GpuGrid(const GpuContext& ctx, const RegularGrid& grid, size_t partLimit) {
    const std::span<const float> samples = grid.samples();
    const size_t deviceLimit = ctx.limits().maxTexelBufferElements;
    const size_t limit = partLimit > 0 ? std::min(partLimit, deviceLimit) : deviceLimit;
    // The shaders index the grid with 32-bit signed integers.
    if (samples.size() > size_t(std::numeric_limits<int32_t>::max()))
        fail("the volume has ", samples.size(), " samples, more than the 2^31 - 1 that vmls "
             "can index");
    size_t perPart = std::max<size_t>(samples.size(), 1);
    if (samples.size() > limit) {
        m_shift = uint32_t(std::bit_width(limit) - 1);  // the largest power of two in the limit
        perPart = size_t(1) << m_shift;
    }
    const size_t parts = (std::max<size_t>(samples.size(), 1) + perPart - 1) / perPart;
    if (parts > VMLS_VOLUME_PARTS)
        fail("the volume has ", samples.size(), " samples, more than the ", VMLS_VOLUME_PARTS,
             " texel buffers of ", perPart, " samples the device can bind (",
             VMLS_VOLUME_PARTS * perPart, ")");
    for (size_t k = 0; k < parts; ++k) {
        const size_t first = k * perPart;
        const size_t n = std::min(perPart, samples.size() - first);
        Part part{GpuBuffer(ctx, std::max<size_t>(n, 1) * sizeof(float), texelUsage())};
        if (n > 0) part.buffer.upload(samples.subspan(first, n));
        part.view = part.buffer.makeView(ctx, vk::Format::eR32Sfloat);
        m_parts.push_back(std::move(part));
    }
}

void GpuGrid::bind(ComputeKernel& kernel) const {
    kernel.bindTexelView(VMLS_BINDING_VOLUME, *m_parts[0].view);
    for (uint32_t k = 1; k < VMLS_VOLUME_PARTS; ++k)
        kernel.bindTexelView(VMLS_BINDING_VOLUME_PART + k - 1,
                             *m_parts[k < m_parts.size() ? k : 0].view);
}

GpuPoints::GpuPoints(const GpuContext& ctx, const PointSet* points, const RedundantOctree* octree,
                     const TetTexels* tets, const dvec3& origin)
    : m_samples(texelBuffer(ctx, pointTexels(points, origin))),
      m_balls(texelBuffer(ctx, ballTexels(points, origin))),
      m_metrics(texelBuffer(ctx, metricTexels(points))),
      m_nodes(texelBuffer(ctx, octree ? octree->nodes : std::vector<glm::uvec2>{})),
      m_refs(texelBuffer(ctx, octree ? octree->refs : std::vector<uint32_t>{})),
      m_tets(texelBuffer(ctx, tets ? tets->tets : std::vector<glm::uvec4>{})),
      m_gradients(texelBuffer(ctx, tets ? tets->vertexGradients : std::vector<vec4>{})) {
    m_tetsView = m_tets.makeView(ctx, vk::Format::eR32G32B32A32Uint);
    m_gradientsView = m_gradients.makeView(ctx, vk::Format::eR32G32B32A32Sfloat);
    m_samplesView = m_samples.makeView(ctx, vk::Format::eR32G32B32A32Sfloat);
    m_ballsView = m_balls.makeView(ctx, vk::Format::eR32G32B32A32Sfloat);
    m_metricsView = m_metrics.makeView(ctx, vk::Format::eR32G32B32A32Sfloat);
    m_nodesView = m_nodes.makeView(ctx, vk::Format::eR32G32Uint);
    m_refsView = m_refs.makeView(ctx, vk::Format::eR32Uint);
}

uint64_t GpuPoints::bytes() const {
    uint64_t sum = 0;
    for (const GpuBuffer* b : {&m_samples, &m_balls, &m_metrics, &m_nodes, &m_refs, &m_tets, &m_gradients})
        sum += b->size();
    return sum;
}

uint64_t GpuGrid::bytes() const {
    uint64_t sum = 0;
    for (const Part& p : m_parts) sum += p.buffer.size();
    return sum;
}

void GpuPoints::bind(ComputeKernel& kernel) const {
    kernel.bindTexelView(VMLS_BINDING_POINTS, *m_samplesView);
    kernel.bindTexelView(VMLS_BINDING_POINT_BALLS, *m_ballsView);
    kernel.bindTexelView(VMLS_BINDING_POINT_METRICS, *m_metricsView);
    kernel.bindTexelView(VMLS_BINDING_OCTREE_NODES, *m_nodesView);
    kernel.bindTexelView(VMLS_BINDING_OCTREE_REFS, *m_refsView);
    kernel.bindTexelView(VMLS_BINDING_TETS, *m_tetsView);
    kernel.bindTexelView(VMLS_BINDING_VERTEX_GRADIENTS, *m_gradientsView);
}

void describePoints(shared::RenderParams& params, const PointSet& points,
                    const RedundantOctree& octree, const dvec3& origin) {
    params.eye.w = float(points.unit);
    params.octreeRoot = vec4(vec3(octree.lo - origin), float(octree.size));
    params.octreeInfo = glm::uvec4(uint32_t(points.size()), octree.stats.depth, octree.subcells, 0u);
}

uint32_t loopTripsPerEvaluation(const ReconstructionParams& mls, const RedundantOctree& octree) {
    // The descent, then at most every entry of the largest list and each of its mask words.
    uint32_t walk = octree.stats.depth + 1 + octree.stats.maxLeafList +
                    shared::octreeMaskWords(octree.stats.maxLeafList);
    return (mls.gradient == Gradient::Analytic ? 2 : 1) * walk + 4;
}

uint32_t loopTripsPerEvaluation(const ReconstructionParams& mls) {
    // The 4 x 4 x 4 kernel window, should the compiler keep its loops.
    if (mls.method == Method::Analytic) return 4;
    if (mls.method != Method::Mls) return 4 + 16 + 64 + 4;
    uint32_t w = uint32_t(std::floor(2.0 * mls.support)) + 1;  // window width per axis
    uint32_t window = w + w * w + w * w * w;
    // The analytic gradient (Eq. 9) walks the window a second time. The quadratic basis' 10 x 10
    // solve adds no trips: its loops are [[unroll]]ed with constant bounds (with [[dont_unroll]]
    // ~1,000 trips per evaluation, which GpuRender.QuadraticRaysBeyondTheLoopCap... catches).
    return (mls.gradient == Gradient::Analytic ? 2 : 1) * window + 4;
}

shared::RenderParams makeRenderParams(const RegularGrid& grid, const ReconstructionParams& mls,
                                      const PreintTables* tables,
                                      const IntegratorSettings& settings,
                                      const CameraBasis& camera, const dvec3& origin) {
    shared::RenderParams p{};
    Box box = grid.box();
    p.eye = vec4(vec3(camera.eye - origin), float(grid.unit()));
    p.forward = vec4(vec3(camera.forward), float(camera.tanHalfFov));
    p.right = vec4(vec3(camera.right), float(camera.aspect));
    p.up = vec4(vec3(camera.up), 0.0f);
    p.boxLo = vec4(vec3(box.lo - origin), 0.0f);
    p.boxHi = vec4(vec3(box.hi - origin), 0.0f);
    p.gridOrigin = vec4(vec3(grid.origin - origin), float(mls.support));
    p.gridInvSpacing = vec4(vec3(1.0 / grid.spacing), 0.0f);
    p.gridDims = glm::uvec4(grid.dims, 0u);
    const IntegrationParams& integration = settings.integration;
    if (tables) {
        p.tableRange = vec4(float(tables->range.x), float(tables->range.y),
                            float(tables->lengths[0]), float(integration.opacityCutoff));
        p.tableInfo = glm::uvec4(tables->size, tables->levels(), 1u, 0u);
    }
    if (integration.scheme == Scheme::Adaptive)
        p.adaptive = vec4(float(integration.lMin), float(integration.epsilon),
                          integration.extrema ? 1.0f : 0.0f, 0.0f);
    const LightingParams& l = settings.lighting;
    if (l.lights.size() > VMLS_MAX_LIGHTS)
        fail("[[lighting.lights]]: ", l.lights.size(), " lights, at most ", VMLS_MAX_LIGHTS,
             " directional lights besides the headlight are supported");
    p.material = vec4(float(l.ambient), float(l.diffuse), float(l.specular), float(l.shininess));
    p.lightInfo = glm::uvec4(l.headlight ? 1u : 0u, uint32_t(l.lights.size()),
                             settings.preintegratedLighting ? 1u : 0u, 0u);
    for (size_t i = 0; i < l.lights.size(); ++i)
        p.lights[i] = vec4(dvec4(l.lights[i].towards(), l.lights[i].intensity));
    p.shadingMisc = vec4(float(settings.gradientFloor), 0.0f, 0.0f, 0.0f);
    p.image = glm::uvec4(camera.width, camera.height, 0u, 0u);
    return p;
}

Renderer::Renderer(const GpuContext& ctx, const PointSet& points, const RedundantOctree& octree,
                   const Box& domain, const ReconstructionParams& mls, const PreintTables& tables,
                   const IntegratorSettings& settings, const TetTexels* tets)
    : Renderer(ctx, std::make_unique<RegularGrid>(placeholderGrid()), nullptr, &points, &octree,
               tets, domain, mls, tables, settings) {}

Renderer::Renderer(const GpuContext& ctx, const RegularGrid& grid, const ReconstructionParams& mls,
                   const PreintTables& tables, const IntegratorSettings& settings)
    : Renderer(ctx, nullptr, &grid, nullptr, nullptr, nullptr, grid.box(), mls, tables, settings) {}

Renderer::Renderer(const GpuContext& ctx, std::unique_ptr<RegularGrid> ownGrid,
                   const RegularGrid* grid, const PointSet* points, const RedundantOctree* octree,
                   const TetTexels* tets, const Box& domain, const ReconstructionParams& mls,
                   const PreintTables& tables, const IntegratorSettings& settings)
    : m_ctx(ctx),
      m_ownGrid(std::move(ownGrid)),
      m_grid(grid ? grid : m_ownGrid.get()),
      m_points(points),
      m_octree(octree),
      m_domain(domain),
      m_mls(mls),
      m_origin(renderOrigin(domain, mls)),
      m_tables(tables),
      m_settings(settings),
      m_gpuGrid(std::make_unique<GpuGrid>(ctx, *m_grid)),
      m_gpuPoints(ctx, points, octree, tets, m_origin),
      m_tableBuffer(ctx, tables.texels.size() * sizeof(vec4), texelUsage()) {
    setValueRanges(nullptr);
    if ((mls.method == Method::TetLinear) != (tets != nullptr))
        fail("internal: method = \"tet_linear\" needs the mesh's tets, and only it uses them");
    if (points && mls.method != Method::Mls && mls.method != Method::TetLinear)
        fail("scattered samples and meshes are reconstructed by MLS: [reconstruction] method = \"",
             toString(mls.method), "\" needs a regular grid");
    std::vector<double> expected = tableLengths(settings.integration);
    if (tables.lengths.size() != expected.size() ||
        std::abs(tables.lengths[0] - expected[0]) > 1e-12 * expected[0])
        fail("internal: the preintegration tables do not have the lengths the scheme uses");
    if (tables.weighted != settings.lighting.enabled)
        fail("internal: lighting needs weighted preintegration tables, unlit rendering plain ones");
    if (tables.texels.size() > ctx.limits().maxTexelBufferElements)
        fail("the preintegration tables need ", tables.texels.size(),
             " texels, more than the device's ", ctx.limits().maxTexelBufferElements);
    m_tableBuffer.upload(std::span<const vec4>(tables.texels));
    m_tableView = m_tableBuffer.makeView(ctx, vk::Format::eR32G32B32A32Sfloat);
}

void Renderer::reloadTables() {
    if (m_tables.texels.size() * sizeof(vec4) != m_tableBuffer.size() ||
        m_tables.weighted != m_settings.lighting.enabled)
        fail("internal: reloaded preintegration tables differ in size or weighting from the renderer's");
    m_tableBuffer.upload(std::span<const vec4>(m_tables.texels));
    if (m_ranges) {
        m_skipMask = classifyRanges(*m_ranges, m_tables);
        m_skipBuffer->upload(std::span<const uint32_t>(m_skipMask.transparent));
        if (skipActive() != m_kernelSkip) m_kernel.reset();
    }
}

bool Renderer::skipActive() const {
    // With (almost) no transparent macrocell the leaps would cost their checks and save nothing.
    return m_ranges && skipPays(m_skipMask);
}

void Renderer::setValueRanges(const ValueRangeGrid* ranges) {
    m_ranges = ranges;
    m_skipMask = ranges ? classifyRanges(*ranges, m_tables) : SkipMask{};
    if (skipActive() != m_kernelSkip) m_kernel.reset();
    m_skipView = nullptr;
    m_skipBuffer = std::make_unique<GpuBuffer>(texelBuffer(m_ctx, m_skipMask.transparent));
    m_skipView = m_skipBuffer->makeView(m_ctx, vk::Format::eR32Uint);
}

void Renderer::setRayStarts(std::vector<vec4> colors, std::vector<uint8_t> finished) {
    if (colors.size() != finished.size())
        fail("internal: ", colors.size(), " ray start colours for ", finished.size(), " pixels");
    m_startColors = std::move(colors);
    m_startFinished = std::move(finished);
}

void Renderer::setVolumePartLimit(size_t samples) {
    m_gpuGrid = std::make_unique<GpuGrid>(m_ctx, *m_grid, samples);
    m_kernel.reset();
}

ComputeKernel& Renderer::prepareKernel(bool domain) {
    // The pipeline is compiled once per renderer (lavapipe spends ~0.15 s on it, more than a
    // small frame's rays): only whether the rays have spans changes between frames.
    if (!m_kernel || m_kernelDomain != domain) {
        const bool lit = m_settings.lighting.enabled;
        const ShaderId shader = predicted()  ? ShaderId::RaycastPredicted
                                : adaptive() ? ShaderId::RaycastAdaptive
                                             : ShaderId::RaycastStandard;
        m_kernel = std::make_unique<ComputeKernel>(
            m_ctx, shaderSpirv(shader),
            raycastBindings(),
            reconstructionConstants(
                m_mls, m_points, *m_gpuGrid,
                {{VMLS_SC_WORKGROUP_X, kWorkgroup},
                 {VMLS_SC_WORKGROUP_Y, kWorkgroup},
                 {VMLS_SC_LIGHTING, uint32_t(lit ? VMLS_LIGHTING_ON : VMLS_LIGHTING_OFF)},
                 {VMLS_SC_DOMAIN, uint32_t(domain ? VMLS_DOMAIN_SPANS : VMLS_DOMAIN_BOX)},
                 {VMLS_SC_SKIP, skipActive() ? 1u : 0u}}),
            uint32_t(sizeof(shared::BandPush)));
        m_kernelDomain = domain;
        m_kernelSkip = skipActive();
    }
    return *m_kernel;
}

Rendering Renderer::render(const CameraBasis& camera) {
    using T = vk::DescriptorType;
    const bool adaptive = this->adaptive();
    const bool predicted = this->predicted();
    // The ray state of the scheme's shader: its size, and where the counters and spans sit.
    struct StateLayout {
        size_t bytes, info, span;
    };
    const StateLayout layout =
        predicted ? StateLayout{sizeof(shared::PredictedRayState),
                                offsetof(shared::PredictedRayState, info),
                                offsetof(shared::PredictedRayState, span)}
        : adaptive ? StateLayout{sizeof(shared::AdaptiveRayState),
                                 offsetof(shared::AdaptiveRayState, info),
                                 offsetof(shared::AdaptiveRayState, span)}
                   : StateLayout{sizeof(shared::RayState), offsetof(shared::RayState, info),
                                 offsetof(shared::RayState, span)};
    const size_t stateBytes = layout.bytes;
    shared::RenderParams params =
        makeRenderParams(*m_grid, m_mls, &m_tables, m_settings, camera, m_origin);
    const double unit = m_points ? m_points->unit : m_grid->unit();
    if (m_points) {
        describePoints(params, *m_points, *m_octree, m_origin);
        params.boxLo = vec4(vec3(m_domain.lo - m_origin), 0.0f);
        params.boxHi = vec4(vec3(m_domain.hi - m_origin), 0.0f);
    }
    if (skipActive()) {
        params.skipLo = vec4(vec3(m_skipMask.box.lo - m_origin), 0.0f);
        params.skipInvCell =
            vec4(vec3(dvec3(m_skipMask.dims) / (m_skipMask.box.hi - m_skipMask.box.lo)), 0.0f);
        params.skipDims = glm::uvec4(m_skipMask.dims, 0u);
    }

    // Budget of one invocation in one pass. Standard: evaluations, each one window of MLS trips
    // plus a clipped-length lookup. Adaptive: loop iterations, each one evaluation after judging
    // at most 2 VMLS_MAX_LEVELS + 2 intervals (each with a piece search of up to J trips).
    // Predicted: loop iterations, each one evaluation, a piece search and two leaps at most.
    uint32_t perEval =
        m_octree ? loopTripsPerEvaluation(m_mls, *m_octree) : loopTripsPerEvaluation(m_mls);
    uint32_t lookups = predicted  ? uint32_t(VMLS_MAX_LEVELS)
                       : adaptive ? VMLS_ADAPTIVE_MAX_JUDGED * (VMLS_MAX_LEVELS + 2u)
                                  : uint32_t(kClipLevels);
    // Skipping: one leap per iteration (predicted: two, entering a span and at a piece's start),
    // and at most one per span when a ray enters its spans.
    const uint32_t leap = skipActive() ? VMLS_SKIP_MAX_CELLS + 2u : 0u;
    uint32_t perIteration = perEval + lookups + VMLS_MAX_LIGHTS + 4u + (predicted ? 2u : 1u) * leap;
    const uint32_t entering = VMLS_MAX_SPANS * leap;
    // At least 3: the first pass of the standard scheme makes two evaluations before its loop.
    const uint32_t trips = m_tripBudget > entering ? m_tripBudget - entering : 0u;
    const uint32_t fit = trips / perIteration;
    uint32_t budget = std::max(3u, fit > 0 ? fit - 1u : 0u);
    params.tableInfo.z = budget;

    // Upper bound of the passes a ray needs: its evaluations (adaptive: every l_min sub-interval
    // split, twice the iterations) over the budget.
    const Box& box = m_domain;
    double diagonalUnits = glm::length(box.hi - box.lo) / unit;
    double iterations = adaptive ? 2.0 * (diagonalUnits / m_tables.lengths.back() + 2.0) + 2.0
                                 : diagonalUnits / m_tables.lengths[0] + 3.0;
    // (Adaptive: at most one evaluation per finest sub-interval and one per l_max end.)
    uint32_t maxPasses = uint32_t(std::ceil(iterations / budget)) + 2;
    // Entering a span (of a nonconvex domain) may start a pass of its own.
    if (!m_spans.empty()) maxPasses += 2 * VMLS_MAX_SPANS;

    const uint32_t width = camera.width;
    // Tiles as large as m_tileRays and one storage buffer of ray states allow (each pass over a
    // tile is a dispatch, and on lavapipe one costs about 5 ms beyond its rays' work), but no
    // more rows than the image has (rounded to whole workgroups): the ray states are allocated
    // and cleared per render, which for a small preview cost more than its rays.
    const uint32_t stateRays = uint32_t(std::min<size_t>(
        m_tileRays, m_ctx.limits().maxStorageBufferRange / stateBytes));
    const uint32_t tileRows =
        std::min(std::max(kWorkgroup, stateRays / std::max(width, 1u) / kWorkgroup * kWorkgroup),
                 (camera.height + kWorkgroup - 1) / kWorkgroup * kWorkgroup);
    const size_t tileRays = size_t(tileRows) * width;
    if (tileRays * stateBytes > m_ctx.limits().maxStorageBufferRange)
        fail("an image row of ", width, " pixels needs more ray state than one storage buffer holds");

    const GpuBuffer paramBuffer = paramsBuffer(m_ctx, params);
    GpuBuffer rays(m_ctx, tileRays * stateBytes, vk::BufferUsageFlagBits::eStorageBuffer);
    GpuBuffer counters(m_ctx, sizeof(shared::PassCounters), vk::BufferUsageFlagBits::eStorageBuffer);
    ComputeKernel& kernel = prepareKernel(!m_spans.empty());
    if (!m_spans.empty() && m_spans.size() != size_t(camera.width) * camera.height)
        fail("internal: ", m_spans.size(), " ray spans for a ", camera.width, "x", camera.height,
             " image");
    GpuBuffer spanBuffer(m_ctx, std::max<size_t>(m_spans.size(), 1) * sizeof(shared::RaySpans),
                         vk::BufferUsageFlagBits::eStorageBuffer);
    if (!m_spans.empty()) spanBuffer.upload(std::span<const shared::RaySpans>(m_spans));
    kernel.bindBuffer(VMLS_BINDING_SPANS, T::eStorageBuffer, spanBuffer.buffer());
    m_gpuGrid->bind(kernel);
    m_gpuPoints.bind(kernel);
    kernel.bindTexelView(VMLS_BINDING_TABLES, *m_tableView);
    bindParams(kernel, paramBuffer);
    kernel.bindBuffer(VMLS_BINDING_RAYS, T::eStorageBuffer, rays.buffer());
    kernel.bindBuffer(VMLS_BINDING_COUNTERS, T::eStorageBuffer, counters.buffer());
    kernel.bindTexelView(VMLS_BINDING_SKIP, *m_skipView);

    Rendering out;
    RenderStats& stats = out.stats;
    stats.width = width;
    stats.height = camera.height;
    stats.stepsPerPass = budget;
    stats.device = m_ctx.deviceName();
    stats.skipEmpty = skipActive();
    stats.transparentCells = m_skipMask.transparentShare;
    double skipped = 0.0, entered = 0.0;
    out.image.width = width;
    out.image.height = camera.height;
    out.image.pixels.resize(size_t(width) * camera.height);
    out.evaluations.resize(out.image.pixels.size());

    const uint32_t rowBegin = std::min(m_rowFirst, camera.height);
    const uint32_t rowEnd =
        m_rowCount == 0 ? camera.height : std::min(camera.height, rowBegin + m_rowCount);
    Progress progress("render", double(size_t(rowEnd - rowBegin) * width));
    GpuTimer timer(m_ctx);
    auto* live = static_cast<shared::PassCounters*>(counters.mapped());
    for (uint32_t row0 = rowBegin; row0 < rowEnd; row0 += tileRows) {
        const uint32_t rows = std::min(tileRows, rowEnd - row0);
        const size_t rayCount = size_t(rows) * width;
        static_assert(VMLS_RAY_START == 0u, "cleared ray states start their first span");
        rays.fill(0);
        const glm::uvec4 done(VMLS_RAY_DONE, 0u, 0u, 0u);
        // A ray with no span (it misses the hull) is finished before it starts and keeps its
        // colour (transparent, or what lies in front); the passes dispatch only the rectangle
        // of the tile that holds the rays with spans (none: no pass).
        glm::uvec2 rectLo(0u), rectHi(width, rows);  // columns, rows within the tile
        if (!m_spans.empty()) {
            auto* base = static_cast<char*>(rays.mapped());
            rectLo = glm::uvec2(width, rows);
            rectHi = glm::uvec2(0u);
            for (size_t r = 0; r < rayCount; ++r) {
                if (m_spans[size_t(row0) * width + r].info.x == 0u) {
                    std::memcpy(base + r * stateBytes + layout.info, &done, sizeof(done));
                    continue;
                }
                const glm::uvec2 at(uint32_t(r % width), uint32_t(r / width));
                rectLo = glm::min(rectLo, at);
                rectHi = glm::max(rectHi, at + 1u);
            }
        }
        if (!m_startColors.empty()) {
            if (m_startColors.size() != size_t(width) * camera.height)
                fail("internal: ", m_startColors.size(), " ray start colours for a ", width, "x",
                     camera.height, " image");
            // The colour comes first in every state; a finished ray is marked done.
            auto* base = static_cast<char*>(rays.mapped());
            for (size_t r = 0; r < rayCount; ++r) {
                const size_t p = size_t(row0) * width + r;
                std::memcpy(base + r * stateBytes, &m_startColors[p], sizeof(vec4));
                if (m_startFinished[p]) std::memcpy(base + r * stateBytes + layout.info, &done, sizeof(done));
            }
        }
        shared::BandPush push{glm::uvec4(row0, rows, rectLo.x, rectLo.y)};
        uint32_t liveRays = rectHi.x > rectLo.x ? uint32_t(rayCount) : 0u;
        const glm::uvec2 groups = rectHi.x > rectLo.x
                                      ? (rectHi - rectLo + kWorkgroup - 1u) / kWorkgroup
                                      : glm::uvec2(0u);
        for (uint32_t pass = 0; pass < maxPasses && liveRays > 0; ++pass) {
            *live = shared::PassCounters{glm::uvec4(0u), glm::uvec4(0u)};
            m_ctx.submitAndWait([&](const vk::raii::CommandBuffer& cmd) {
                timer.begin(cmd);
                kernel.pushConstants(cmd, &push);
                kernel.dispatch(cmd, groups.x, groups.y, 1);
                timer.end(cmd);
                barrierToHost(cmd);
            });
            timer.collect();
            liveRays = live->rays.x;
            stats.candidatesVisited += uint64_t(live->visits.x) | uint64_t(live->visits.y) << 32;
            stats.neighboursUsed += uint64_t(live->visits.z) | uint64_t(live->visits.w) << 32;
            stats.passes++;
            progress.update(double(size_t(row0 - rowBegin) * width + rayCount - liveRays));
        }
        stats.tiles++;
        // The colour comes first in every state; the counters and spans where its layout says.
        const auto* base = static_cast<const char*>(rays.mapped());
        for (size_t r = 0; r < rayCount; ++r) {
            const char* s = base + r * stateBytes;
            FinalRay f;
            std::memcpy(&f.color, s, sizeof(vec4));
            std::memcpy(&f.info, s + layout.info, sizeof(glm::uvec4));
            glm::uvec4 span;
            std::memcpy(&span, s + layout.span, sizeof(glm::uvec4));
            skipped += double(std::bit_cast<float>(span.y));
            entered += double(std::bit_cast<float>(span.z));
            size_t p = size_t(row0) * width + r;
            out.image.pixels[p] = f.color;
            out.evaluations[p] = f.info.z;
            stats.fallbacks += f.info.w;
            if (f.info.x != VMLS_RAY_DONE) stats.unfinishedRays++;
        }
    }
    progress.finish();
    stats.renderMs = timer.elapsedMs();
    stats.enteredLength = entered;
    stats.skippedLength = skipped;
    summarizeEvaluations(out.evaluations, width, stats);
    return out;
}

namespace {

/// One probe dispatch over `points`: kernel `id`, neighbours by the octree over `samples` (else the
/// grid's index window), output elements of `outBytes` each.
GpuBuffer runProbe(const GpuContext& ctx, ShaderId id, const RegularGrid& grid,
                   const PointSet* samples, const RedundantOctree* octree,
                   const ReconstructionParams& mls, const std::vector<dvec3>& points,
                   size_t outBytes, const TetTexels* tets = nullptr) {
    using T = vk::DescriptorType;
    const dvec3 origin = renderOrigin(samples ? samples->box() : grid.box(), mls);
    GpuGrid gpuGrid(ctx, grid);
    GpuPoints gpuPoints(ctx, samples, octree, tets, origin);
    CameraBasis noCamera;
    noCamera.eye = origin;
    shared::RenderParams params = makeRenderParams(grid, mls, nullptr, {}, noCamera, origin);
    if (samples) describePoints(params, *samples, *octree, origin);
    params.image.z = uint32_t(points.size());
    const GpuBuffer paramBuffer = paramsBuffer(ctx, params);
    std::vector<vec4> in;
    for (const auto& p : points) in.emplace_back(vec3(p - origin), 0.0f);
    GpuBuffer inBuffer(ctx, std::max<size_t>(in.size(), 1) * sizeof(vec4),
                       vk::BufferUsageFlagBits::eStorageBuffer);
    inBuffer.upload(std::span<const vec4>(in));
    GpuBuffer outBuffer(ctx, std::max<size_t>(points.size(), 1) * outBytes,
                        vk::BufferUsageFlagBits::eStorageBuffer);
    constexpr uint32_t kGroup = 64;
    const uint32_t outBinding =
        id == ShaderId::OctreeProbe ? VMLS_BINDING_OCTREE_OUT : VMLS_BINDING_PROBE_OUT;
    ComputeKernel kernel(ctx, shaderSpirv(id),
                         reconstructionBindings({{VMLS_BINDING_PROBE_IN, T::eStorageBuffer},
                                                 {outBinding, T::eStorageBuffer}}),
                         reconstructionConstants(
                             mls, samples, gpuGrid, {{VMLS_SC_WORKGROUP_X, kGroup}, {VMLS_SC_WORKGROUP_Y, 1u}}));
    gpuGrid.bind(kernel);
    gpuPoints.bind(kernel);
    bindParams(kernel, paramBuffer);
    kernel.bindBuffer(VMLS_BINDING_PROBE_IN, T::eStorageBuffer, inBuffer.buffer());
    kernel.bindBuffer(outBinding, T::eStorageBuffer, outBuffer.buffer());
    ctx.submitAndWait([&](const vk::raii::CommandBuffer& cmd) {
        kernel.dispatch(cmd, (uint32_t(points.size()) + kGroup - 1) / kGroup, 1, 1);
        barrierToHost(cmd);
    });
    return outBuffer;
}

}  // namespace

std::vector<shared::ProbeResult> probeMls(const GpuContext& ctx, const RegularGrid& grid,
                                          const ReconstructionParams& mls,
                                          const std::vector<dvec3>& points) {
    return runProbe(ctx, ShaderId::MlsProbe, grid, nullptr, nullptr, mls, points,
                    sizeof(shared::ProbeResult))
        .download<shared::ProbeResult>(points.size());
}

std::vector<shared::ProbeResult> probeMlsPoints(const GpuContext& ctx, const PointSet& samples,
                                                const RedundantOctree& octree,
                                                const ReconstructionParams& mls,
                                                const std::vector<dvec3>& points,
                                                const TetTexels* tets) {
    if (mls.method != Method::Mls && mls.method != Method::TetLinear)
        fail("internal: scattered samples are reconstructed by MLS or tet_linear");
    return runProbe(ctx, ShaderId::MlsProbe, placeholderGrid(), &samples, &octree, mls, points,
                    sizeof(shared::ProbeResult), tets)
        .download<shared::ProbeResult>(points.size());
}

std::vector<std::vector<uint32_t>> probeOctree(const GpuContext& ctx, const PointSet& samples,
                                               const RedundantOctree& octree,
                                               const std::vector<dvec3>& points) {
    constexpr size_t stride = VMLS_OCTREE_PROBE_STRIDE;
    GpuBuffer out = runProbe(ctx, ShaderId::OctreeProbe, placeholderGrid(), &samples, &octree,
                             ReconstructionParams{}, points, stride * sizeof(uint32_t));
    std::vector<uint32_t> words = out.download<uint32_t>(points.size() * stride);
    std::vector<std::vector<uint32_t>> result(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
        const uint32_t* w = words.data() + i * stride;
        if (w[0] > stride - 1)
            fail("internal: ", w[0], " neighbours at probe point ", i, ", more than the probe's ",
                 stride - 1);
        result[i].assign(w + 1, w + 1 + w[0]);
    }
    return result;
}

}  // namespace vmls
