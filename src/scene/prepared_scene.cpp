// Preparation of a scene's volume, camera and range, and the views of it that the CPU reference
// and the GPU renderer take.
#include "scene/prepared_scene.h"

#include <algorithm>

#include "core/error.h"
#include "io/scene_file.h"
#include "scene/camera_resolution.h"
#include "scene/grid_loading.h"
#include "scene/value_ranges.h"
#include "scene/volume_data.h"

namespace vmls {
namespace {

void checkLights(const Scene& scene) {
    for (const DirectionalLight& light : scene.lighting.lights)
        if (glm::length(light.direction) == 0.0)
            fail(scene.file.string(), ": [[lighting.lights]] direction must not be zero");
}

}  // namespace

IntegratorSettings Prepared::settings() const {
    return IntegratorSettings::of(scene.integration, scene.lighting, range, unit());
}

Field Prepared::field() const {
    const ReconstructionParams& mls = scene.reconstruction;
    Field f;
    const IrregularVolume* v = irregular.get();
    if (!v) {
        f = gridField(grid, mls);
    } else if (v->tetLinear) {
        f.evaluate = [v](const dvec3& x) { return v->tetLinear->evaluate(x); };
        f.unit = v->points.unit;
        f.spans = [v](const dvec3& e, const dvec3& d) { return v->spans(e, d); };
    } else {
        f = pointField(v->points, v->octree, mls,
                       [v](const dvec3& e, const dvec3& d) { return v->spans(e, d); });
    }
    f.ranges = ranges.get();
    return f;
}

RenderInputs Prepared::renderInputs() const {
    RenderInputs in;
    in.reconstruction = scene.reconstruction;
    in.settings = settings();
    in.volume.ranges = ranges.get();
    if (!irregular) {
        in.volume.grid = &grid;
        in.volume.box = grid.box();
        return in;
    }
    const IrregularVolume& v = *irregular;
    in.volume.points = &v.points;
    in.volume.octree = v.tetLinear ? &v.tetLinear->octree : &v.octree;
    in.volume.tets = v.tetLinear ? &v.tetTexels : nullptr;
    in.volume.hull = v.hull.get();
    in.volume.box = v.box;
    return in;
}

Prepared prepare(const std::filesystem::path& scene, const std::vector<std::string>& overrides,
                 bool truth) {
    return prepareScene(loadScene(scene, overrides), truth);
}

Prepared prepareScene(Scene scene, bool truth, const VolumeData* samples) {
    Prepared p;
    p.scene = std::move(scene);
    if (truth) p.scene.integration.scheme = Scheme::Truth;
    const bool memory = p.scene.volume.source == VolumeSource::Memory;
    if (samples && !memory)
        fail(p.scene.file.string(), ": samples in memory need [volume] source = \"memory\", but "
             "source is \"", toString(p.scene.volume.source), "\"");
    const ReconstructionParams& rec = p.scene.reconstruction;
    // Read here (moved from) unless given in memory (copied from, the caller keeps them).
    VolumeData data = samples ? *samples : readVolume(p.scene);
    const bool irregular = data.irregular();
    if (irregular && rec.method != Method::Mls && rec.method != Method::TetLinear)
        fail(p.scene.file.string(), ": [reconstruction] method = \"", toString(rec.method),
             "\" needs a regular grid; meshes are reconstructed by \"mls\" or \"tet_linear\"");
    if (!irregular) {
        // The reader checks these against the source; samples in memory and a .vtk file of
        // source = "mesh" may be a grid all the same, which only the data tells.
        if (rec.method == Method::TetLinear)
            fail(p.scene.file.string(), ": [reconstruction] method = \"tet_linear\" interpolates "
                 "in the tets of a mesh, but the samples are ", data.summary());
        if (rec.supportShape == SupportShape::Ellipsoid)
            fail(p.scene.file.string(), ": [reconstruction] support_shape = \"ellipsoid\" fits "
                 "each sample's ellipsoid to its mesh or grid neighbours, but the samples are ",
                 data.summary(), "; a regular grid's supports are per axis already");
    }
    if (irregular) {
        if (memory && rec.method == Method::TetLinear && data.mesh && data.mesh->scattered())
            fail(p.scene.file.string(), ": [reconstruction] method = \"tet_linear\" interpolates "
                 "in the tets of a mesh, but the samples are ", data.summary());
        p.irregular = buildIrregular(p.scene, std::move(data));
        p.grid = placeholderGrid();
        p.grid.minValue = *std::min_element(p.irregular->points.values.begin(),
                                            p.irregular->points.values.end());
        p.grid.maxValue = *std::max_element(p.irregular->points.values.begin(),
                                            p.irregular->points.values.end());
        resolveCamera(p.scene.camera, p.irregular->box);
    } else {
        p.grid = std::move(*data.grid);
        p.grid.origin += p.scene.volume.translate;
        resolveCamera(p.scene.camera, p.grid.box());
        if (p.scene.reconstruction.neighbourSearch == NeighbourSearch::Octree)
            p.irregular = gridSamples(p.scene, p.grid);
    }
    p.range = transferRange(p.scene.volume, p.grid.minValue, p.grid.maxValue);
    checkLights(p.scene);
    p.ranges = buildValueRanges(p);
    return p;
}

bool readsInParts(const Scene& scene) {
    const ReconstructionParams& rec = scene.reconstruction;
    return (scene.volume.source == VolumeSource::Raw ||
            scene.volume.source == VolumeSource::MarschnerLobb) &&
           rec.neighbourSearch != NeighbourSearch::Octree && rec.method != Method::TetLinear &&
           rec.supportShape != SupportShape::Ellipsoid;
}

Prepared prepareGridGeometry(Scene scene, bool truth) {
    Prepared p;
    p.scene = std::move(scene);
    if (truth) p.scene.integration.scheme = Scheme::Truth;
    if (!readsInParts(p.scene))
        fail("internal: the samples of '", p.scene.file.string(), "' cannot be read in parts");
    const VolumeParams& v = p.scene.volume;
    checkGridGeometry(v.dims, v.spacing, p.scene.file.string() + ": [volume]");
    p.grid.dims = v.dims;
    p.grid.origin = v.origin + v.translate;
    p.grid.spacing = v.spacing;
    resolveCamera(p.scene.camera, p.grid.box());
    checkLights(p.scene);
    return p;
}

}  // namespace vmls
