#include "app/prepared.h"

#include <algorithm>
#include <iostream>
#include <unordered_map>

#include "core/error.h"
#include "core/progress.h"
#include "mesh/curvilinear.h"
#include "mesh/mesh_io.h"
#include "mesh/plot3d.h"
#include "points/ellipsoid_supports.h"
#include "preint/transfer_function.h"
#include "reference/lighting.h"

namespace vmls {

namespace {

/// The hull of a tet mesh: its boundary faces over the vertices they use.
std::unique_ptr<Hull> meshHull(const TetMesh& mesh, size_t& faces) {
    std::vector<Tri> boundary = boundaryFaces(mesh);
    faces = boundary.size();
    HullSurface surface;
    std::unordered_map<uint32_t, uint32_t> index;
    for (const Tri& t : boundary) {
        glm::uvec3 tri;
        for (int c = 0; c < 3; ++c) {
            auto [it, added] = index.try_emplace(t[size_t(c)], uint32_t(surface.vertices.size()));
            if (added) surface.vertices.push_back(mesh.points[t[size_t(c)]]);
            tri[c] = it->second;
        }
        surface.triangles.push_back(tri);
    }
    return std::make_unique<Hull>(std::move(surface), mesh.file.string() + " (its boundary)");
}

/// The samples of v->mesh with their supports (balls, or ellipsoids from `rings`: the grid's
/// one-rings of a curvilinear grid, else the mesh's edges) and the octree over them.
void assignMeshSupports(IrregularVolume& v, const Scene& scene,
                        const std::vector<std::vector<uint32_t>>* rings) {
    v.points.positions = v.mesh.points;
    v.points.values.reserve(v.mesh.values.size());
    for (double f : v.mesh.values) v.points.values.push_back(float(f));
    const ReconstructionDesc& rec = scene.reconstruction;
    const double c = rec.supportGiven ? rec.support : kMeshSupport;
    try {
        if (rec.supportShape == SupportShape::Ellipsoid) {
            if (v.mesh.scattered())
                fail("support_shape = \"ellipsoid\" fits each sample's ellipsoid to its mesh "
                     "neighbours, but scattered points have none; use \"ball\"");
            EllipsoidParams params{c, rec.neighbours, rec.anisotropyLimit};
            v.supports = rings ? assignEllipsoids(v.points, *rings, params)
                               : assignEllipsoids(v.points, vertexRings(v.mesh), params);
        } else {
            v.supports = assignSupports(v.points, c, rec.neighbours);
        }
        v.octree = RedundantOctree::build(v.points);
    } catch (const Error& e) {
        fail(scene.volume.file.string(), ": ", e.what());
    }
    v.box = v.points.box();
}

std::shared_ptr<IrregularVolume> loadIrregular(const Scene& scene) {
    auto v = std::make_shared<IrregularVolume>();
    std::vector<std::vector<uint32_t>> gridRings;
    if (scene.volume.source == VolumeSource::Plot3d) {
        const CurvilinearGrid grid = readPlot3d(scene.volume.file, scene.volume.solution,
                                                scene.volume.array.empty() ? "density"
                                                                           : scene.volume.array);
        CurvilinearMesh cm = tetrahedralize(grid);
        v->mesh = std::move(cm.mesh);
        gridRings = std::move(cm.rings);
        v->curvilinear = IrregularVolume::Curvilinear{grid.dims,           cm.cells,
                                                      cm.weldedPoints,     cm.blankedPoints,
                                                      cm.droppedTets,      grid.mach,
                                                      grid.reynolds};
    } else {
        MeshReadOptions options;
        options.arrayName = scene.volume.array;
        v->mesh = readMesh(scene.volume.file, options);
    }
    for (dvec3& x : v->mesh.points) x += scene.volume.translate;
    assignMeshSupports(*v, scene, v->curvilinear ? &gridRings : nullptr);
    const ReconstructionDesc& rec = scene.reconstruction;
    if (rec.method == Method::TetLinear) {
        v->tetLinear = std::make_unique<TetLinear>(TetLinear::build(v->mesh));
        for (const Tet& t : v->mesh.tets) v->tetTexels.tets.emplace_back(t[0], t[1], t[2], t[3]);
        for (const dvec3& g : v->tetLinear->vertexGradients)
            v->tetTexels.vertexGradients.emplace_back(vec3(g), 0.0f);
    }
    if (!v->mesh.scattered()) {
        const double start = nowMs();
        v->hull = meshHull(v->mesh, v->boundaryFaces);
        v->hullMs = nowMs() - start;
    }
    return v;
}

/// A regular grid's samples as scattered ones with the octree over them, each with the ball of
/// radius support x the smallest spacing (the index window's support for isotropic spacing).
std::shared_ptr<IrregularVolume> gridSamples(const Scene& scene, const RegularGrid& grid) {
    if (scene.reconstruction.method != Method::Mls)
        fail(scene.file.string(), ": [reconstruction] neighbour_search = \"octree\" is for MLS, "
             "but method is \"", toString(scene.reconstruction.method), "\"");
    auto v = std::make_shared<IrregularVolume>();
    v->fromGrid = true;
    v->mesh.file = scene.file;
    v->mesh.format = "regular grid samples";
    v->mesh.valueName = "samples";
    const double unit = grid.unit();
    const double radius = scene.reconstruction.support * unit;
    for (uint32_t k = 0; k < grid.dims.z; ++k)
        for (uint32_t j = 0; j < grid.dims.y; ++j)
            for (uint32_t i = 0; i < grid.dims.x; ++i) {
                v->points.positions.push_back(grid.position(i, j, k));
                v->points.values.push_back(grid.values[grid.index(i, j, k)]);
            }
    v->points.radii.assign(v->points.positions.size(), radius);
    v->points.unit = unit;
    v->supports = {unit, radius, radius, radius};
    v->octree = RedundantOctree::build(v->points);
    v->box = grid.box();
    return v;
}

}  // namespace

std::vector<dvec2> IrregularVolume::spans(const dvec3& eye, const dvec3& dir) const {
    if (!hull) return boxSpans(box, eye, dir);
    std::vector<dvec2> out;
    for (const Interval& i : hullIntervals(*hull, eye, dir))
        if (i.tOut > i.tIn) out.emplace_back(i.tIn, i.tOut);
    return out;
}

Field Prepared::field() const {
    if (!irregular) return gridField(grid, mls);
    const IrregularVolume* v = irregular.get();
    if (v->tetLinear) {
        Field f;
        f.evaluate = [v](const dvec3& x) { return v->tetLinear->evaluate(x); };
        f.unit = v->points.unit;
        f.spans = [v](const dvec3& e, const dvec3& d) { return v->spans(e, d); };
        return f;
    }
    return pointField(v->points, v->octree, mls,
                      [v](const dvec3& e, const dvec3& d) { return v->spans(e, d); });
}

Prepared prepare(const std::filesystem::path& scene, const std::vector<std::string>& overrides,
                 bool truth) {
    return prepareScene(loadScene(scene, overrides), truth);
}

Prepared prepareScene(Scene scene, bool truth) {
    Prepared p;
    p.scene = std::move(scene);
    if (truth) p.scene.integration.scheme = Scheme::Truth;
    if (p.scene.volume.source == VolumeSource::Mesh ||
        p.scene.volume.source == VolumeSource::Plot3d) {
        const Method m = p.scene.reconstruction.method;
        if (m != Method::Mls && m != Method::TetLinear)
            fail(p.scene.file.string(), ": [reconstruction] method = \"", toString(m),
                 "\" needs a regular grid; meshes are reconstructed by \"mls\" or \"tet_linear\"");
        p.irregular = loadIrregular(p.scene);
        p.grid = placeholderGrid();
        p.grid.minValue = *std::min_element(p.irregular->points.values.begin(),
                                            p.irregular->points.values.end());
        p.grid.maxValue = *std::max_element(p.irregular->points.values.begin(),
                                            p.irregular->points.values.end());
        resolveCamera(p.scene.camera, p.irregular->box);
    } else {
        p.grid = loadRegularGrid(p.scene.volume, p.scene.file);
        p.grid.origin += p.scene.volume.translate;
        resolveCamera(p.scene.camera, p.grid);
        if (p.scene.reconstruction.neighbourSearch == NeighbourSearch::Octree)
            p.irregular = gridSamples(p.scene, p.grid);
    }
    p.range = transferRange(p.scene.volume, p.grid);
    refreshSettings(p);
    return p;
}

void refreshSettings(Prepared& p) {
    p.mls = reconstructionParams(p.scene.reconstruction);
    p.settings = integratorSettings(p.scene.integration);
    p.settings.lighting = makeLighting(p.scene.lighting, p.range, p.unit());
}

SceneRenderer::SceneRenderer(const GpuContext& ctx, const Prepared& p, const PreintTables& tables)
    : m_prepared(p) {
    if (!p.irregular) {
        m_renderer = std::make_unique<Renderer>(ctx, p.grid, p.mls, tables, p.settings);
        return;
    }
    const IrregularVolume& v = *p.irregular;
    if (v.tetLinear)
        m_renderer = std::make_unique<Renderer>(ctx, v.points, v.tetLinear->octree, v.box, p.mls,
                                                tables, p.settings, &v.tetTexels);
    else
        m_renderer = std::make_unique<Renderer>(ctx, v.points, v.octree, v.box, p.mls, tables,
                                                p.settings);
    if (v.hull) m_hull = std::make_unique<HullGpu>(ctx, *v.hull, renderOrigin(v.box, p.mls));
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::prepareKernels() {
    m_renderer->prepareKernel(m_hull != nullptr);  // rays get spans exactly when there is a hull
    if (m_hull) m_hull->prepareKernel(true);
}

Rendering SceneRenderer::render(const CameraBasis& camera) {
    m_hullMs = 0.0;
    if (m_hull) {
        // The spans inside the hull of every pixel's ray, from the GPU hull pass.
        HullGpuResult hull = m_hull->intervals(camera);
        m_hullMs = hull.gpuMs;
        std::vector<shared::RaySpans> spans(hull.rays.size());
        size_t clipped = 0;
        for (size_t i = 0; i < hull.rays.size(); ++i) {
            const shared::HullRayIntervals& h = hull.rays[i];
            shared::RaySpans& r = spans[i];
            r = {};
            const uint32_t n = std::min<uint32_t>(h.info.x, VMLS_HULL_MAX_INTERVALS);
            clipped += n > VMLS_MAX_SPANS || h.info.y != 0u;
            r.info.x = std::min<uint32_t>(n, VMLS_MAX_SPANS);
            for (uint32_t k = 0; k < r.info.x; ++k) {
                vec4& pair = r.spans[k / 2];
                if (k % 2 == 0) pair.x = h.intervals[k].x, pair.y = h.intervals[k].y;
                else pair.z = h.intervals[k].x, pair.w = h.intervals[k].y;
            }
        }
        if (clipped > 0)
            std::cerr << "vmls: warning: " << clipped << " rays cross the hull more than "
                      << VMLS_MAX_SPANS << " times or overflowed the hull pass; their far spans "
                      << "are left out\n";
        m_renderer->setSpans(std::move(spans));
    }
    Rendering out = m_renderer->render(camera);
    out.stats.renderMs += m_hullMs;
    return out;
}

std::vector<std::string> stabilityWarnings(const Prepared& p) {
    std::vector<std::string> out;
    const ReconstructionDesc& rec = p.scene.reconstruction;
    if (p.mls.method == Method::Mls && !(p.irregular && p.irregular->points.ellipsoidal())) {
        // Study 1 (bench/stability/support.toml): the smallest supports with no fallback.
        const bool irregular = p.irregular && !p.irregular->fromGrid;
        const int b = int(p.mls.basis);
        const double support = irregular ? (rec.supportGiven ? rec.support : kMeshSupport) : rec.support;
        const double safe = irregular ? kSafeMeshSupport[b] : kSafeGridSupport[b];
        if (support < safe)
            out.push_back(cat("support ", support, irregular ? "" : " spacings",
                              " is below the smallest safe support of the ", toString(p.mls.basis),
                              " basis (", safe, irregular ? " x the k-th neighbour distance" : " spacings",
                              "): some evaluations will fall back to a smaller basis "
                              "(docs/stability.md, study 1)"));
    }
    // Study 3 (bench/stability/far_from_origin.toml): the GPU works relative to the domain's
    // centre, which holds until double itself cannot resolve the length unit.
    const Box box = p.irregular ? p.irregular->box : p.grid.box();
    const double distance = glm::length(0.5 * (box.lo + box.hi)) / p.unit();
    if (distance > kFarFromOriginUnits)
        out.push_back(cat("the volume lies ", distance, " length units from the origin, beyond the ",
                          kFarFromOriginUnits, " up to which the GPU image was measured to hold "
                          "(docs/stability.md, study 3); translate the data nearer to 0"));
    return out;
}

double tableQuadratureStep(const IntegrationDesc& integration, const std::vector<double>& lengths) {
    return integration.tableStep.value_or(lengths.front());
}

PreintTables buildTables(const Prepared& p, double& ms) {
    return buildTables(p.scene, p.range, ms, false);
}

PreintTables buildTables(const Scene& scene, dvec2 range, double& ms, bool quiet) {
    TransferFunction tf(mergeIsoPeaks(scene.transfer.points, scene.transfer.isos, range), range);
    std::vector<double> lengths = tableLengths(integratorSettings(scene.integration));
    const double maxStep = tableQuadratureStep(scene.integration, lengths);
    double start = nowMs();
    std::optional<Progress> progress;
    if (!quiet) progress.emplace("preintegration tables", 1.0);
    PreintTables tables = buildPreintTables(
        tf, scene.integration.tableSize, lengths, maxStep,
        [&](double done, double total) {
            if (progress) progress->update(done / total);
        },
        scene.lighting.enabled);
    if (progress) progress->finish();
    ms = nowMs() - start;
    return tables;
}

}  // namespace vmls
