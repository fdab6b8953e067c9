// Preparation of a scene's volume, camera and range, and the views of it that the CPU reference
// and the GPU renderer take.
#include "scene/prepared_scene.h"

#include <algorithm>

#include "core/error.h"
#include "io/scene_file.h"
#include "scene/camera_resolution.h"
#include "scene/grid_loading.h"

namespace vmls {

IntegratorSettings Prepared::settings() const {
    return IntegratorSettings::of(scene.integration, scene.lighting, range, unit());
}

Field Prepared::field() const {
    const ReconstructionParams& mls = scene.reconstruction;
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

RenderInputs Prepared::renderInputs() const {
    RenderInputs in;
    in.reconstruction = scene.reconstruction;
    in.settings = settings();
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

Prepared prepareScene(Scene scene, bool truth) {
    Prepared p;
    p.scene = std::move(scene);
    if (truth) p.scene.integration.scheme = Scheme::Truth;
    if (p.scene.volume.irregular()) {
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
        resolveCamera(p.scene.camera, p.grid.box());
        if (p.scene.reconstruction.neighbourSearch == NeighbourSearch::Octree)
            p.irregular = gridSamples(p.scene, p.grid);
    }
    p.range = transferRange(p.scene.volume, p.grid.minValue, p.grid.maxValue);
    for (const DirectionalLight& light : p.scene.lighting.lights)
        if (glm::length(light.direction) == 0.0)
            fail(p.scene.file.string(), ": [[lighting.lights]] direction must not be zero");
    return p;
}

}  // namespace vmls
