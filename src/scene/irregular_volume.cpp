// Loading irregular data into its rendering form: samples, supports, octree, hull and the tets
// of tet_linear.
#include "scene/irregular_volume.h"

#include <unordered_map>

#include "core/error.h"
#include "core/progress.h"
#include "mesh/curvilinear.h"
#include "points/ellipsoid_supports.h"
#include "reference/field.h"

namespace vmls {

namespace {

/// The hull of a tet mesh: its boundary surface; none (the box's ray ranges are exact) where that
/// makes up `box`, the mesh's box.
std::unique_ptr<Hull> meshHull(const TetMesh& mesh, const Box& box, size_t& faces, bool& isBox) {
    HullSurface surface = meshBoundary(mesh);
    faces = surface.triangles.size();
    const std::string what = mesh.file.string() + " (its boundary)";
    isBox = isBoxBoundary(surface, box);
    if (isBox) {
        validateHullSurface(surface, what);
        return nullptr;
    }
    return std::make_unique<Hull>(std::move(surface), what);
}

/// The samples of v->mesh with their supports (balls, or ellipsoids from `rings`: the grid's
/// one-rings of a curvilinear grid, else the mesh's edges) and the octree over them.
void assignMeshSupports(IrregularVolume& v, const Scene& scene,
                        const std::vector<std::vector<uint32_t>>* rings) {
    v.points.positions = v.mesh.points;
    v.points.values.reserve(v.mesh.values.size());
    for (double f : v.mesh.values) v.points.values.push_back(float(f));
    const ReconstructionParams& rec = scene.reconstruction;
    const double c = rec.meshSupport();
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
        OctreeParams params;
        params.subcells = rec.octreeSubcells;
        v.octree = RedundantOctree::build(v.points, params);
    } catch (const Error& e) {
        fail(v.mesh.file.string(), ": ", e.what());
    }
    v.box = v.points.box();
}

}  // namespace

HullSurface meshBoundary(const TetMesh& mesh) {
    HullSurface surface;
    std::unordered_map<uint32_t, uint32_t> index;
    for (const Tri& t : boundaryFaces(mesh)) {
        glm::uvec3 tri;
        for (int c = 0; c < 3; ++c) {
            auto [it, added] = index.try_emplace(t[size_t(c)], uint32_t(surface.vertices.size()));
            if (added) surface.vertices.push_back(mesh.points[t[size_t(c)]]);
            tri[c] = it->second;
        }
        surface.triangles.push_back(tri);
    }
    return surface;
}

std::shared_ptr<IrregularVolume> buildIrregular(const Scene& scene, VolumeData data) {
    auto v = std::make_shared<IrregularVolume>();
    std::vector<std::vector<uint32_t>> gridRings;
    if (data.curvilinear) {
        const CurvilinearGrid& grid = *data.curvilinear;
        CurvilinearMesh cm = tetrahedralize(grid);
        v->mesh = std::move(cm.mesh);
        gridRings = std::move(cm.rings);
        v->curvilinear = IrregularVolume::Curvilinear{
            grid.dims,      cm.cells,   cm.weldedPoints,      cm.blankedPoints,
            cm.droppedTets, grid.mach,  grid.reynolds,        1 + grid.moreBlocks.size(),
            cm.foldedCells, cm.duplicateCells};
    } else {
        v->mesh = std::move(*data.mesh);
    }
    for (dvec3& x : v->mesh.points) x += scene.volume.translate;
    sortSpatially(v->mesh, v->curvilinear ? &gridRings : nullptr);
    assignMeshSupports(*v, scene, v->curvilinear ? &gridRings : nullptr);
    const ReconstructionParams& rec = scene.reconstruction;
    if (rec.method == Method::TetLinear) {
        v->tetLinear = std::make_unique<TetLinear>(TetLinear::build(v->mesh));
        for (const Tet& t : v->mesh.tets) v->tetTexels.tets.emplace_back(t[0], t[1], t[2], t[3]);
        for (const dvec3& g : v->tetLinear->vertexGradients)
            v->tetTexels.vertexGradients.emplace_back(vec3(g), 0.0f);
    }
    if (!v->mesh.scattered()) {
        const double start = nowMs();
        v->hull = meshHull(v->mesh, v->box, v->boundaryFaces, v->hullIsBox);
        v->hullMs = nowMs() - start;
    }
    return v;
}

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
                v->points.values.push_back(grid.samples()[grid.index(i, j, k)]);
            }
    v->points.radii.assign(v->points.positions.size(), radius);
    v->points.unit = unit;
    v->supports = {unit, radius, radius, radius};
    OctreeParams params;
    params.subcells = scene.reconstruction.octreeSubcells;
    v->octree = RedundantOctree::build(v->points, params);
    v->box = grid.box();
    return v;
}

std::vector<dvec2> IrregularVolume::spans(const dvec3& eye, const dvec3& dir) const {
    if (!hull) return boxSpans(box, eye, dir);
    std::vector<dvec2> out;
    for (const Interval& i : hullIntervals(*hull, eye, dir))
        if (i.tOut > i.tIn) out.emplace_back(i.tIn, i.tOut);
    return out;
}

}  // namespace vmls
