#include "studies/sweep.h"

#include <algorithm>
#include <limits>

#include "core/error.h"
#include "io/image_compare.h"
#include "io/scene_file.h"

namespace fs = std::filesystem;

namespace vmls {

std::vector<fs::path> sweepScenes(const StudyParams& params, const std::string& key,
                                  const std::vector<std::string>& fallback) {
    std::vector<fs::path> out;
    for (const std::string& s : params.strings(key, fallback)) {
        const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : params.file.parent_path() / s;
        if (!fs::is_regular_file(p))
            fail(params.file.string(), ": [study] ", key, ": no scene file ", p.string());
        out.push_back(p);
    }
    return out;
}

std::string sceneName(const fs::path& scene) { return scene.stem().string(); }

bool hasAnalyticTruth(const fs::path& scene) {
    return loadScene(scene).volume.source == VolumeSource::MarschnerLobb;
}

std::vector<std::string> splitSets(const std::string& text) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start <= text.size()) {
        size_t end = text.find(';', start);
        if (end == std::string::npos) end = text.size();
        std::string part = text.substr(start, end - start);
        const size_t a = part.find_first_not_of(' ');
        const size_t b = part.find_last_not_of(' ');
        if (a != std::string::npos) out.push_back(part.substr(a, b - a + 1));
        start = end + 1;
    }
    return out;
}

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

std::vector<std::string> imageSets(uint32_t size) {
    return {cat("camera.width=", size), cat("camera.height=", size)};
}

Image renderTruth(const GpuContext& gpu, const fs::path& scene,
                  const std::vector<std::string>& sets) {
    Rendering r = renderScene(gpu, scene, sets, true);
    if (nonFinitePixels(r.image) > 0 || r.stats.unfinishedRays > 0)
        fail(scene.string(), ": the ground truth has ", nonFinitePixels(r.image),
             " non-finite pixels and ", r.stats.unfinishedRays, " unfinished rays");
    return std::move(r.image);
}

Rendering renderPrepared(const GpuContext& gpu, const Prepared& p, const PreintTables& tables) {
    SceneRenderer renderer(gpu, p.renderInputs(), tables);
    return renderer.render(makeCameraBasis(p.scene.camera));
}

Rendering renderTimed(const GpuContext& gpu, const Prepared& p, const PreintTables& tables,
                      uint32_t repeats, double& medianMs) {
    SceneRenderer renderer(gpu, p.renderInputs(), tables);
    const CameraBasis camera = makeCameraBasis(p.scene.camera);
    Rendering first = renderer.render(camera);
    std::vector<double> ms;
    for (uint32_t i = 0; i < repeats; ++i) ms.push_back(renderer.render(camera).stats.renderMs);
    if (ms.empty()) ms.push_back(first.stats.renderMs);
    std::sort(ms.begin(), ms.end());
    medianMs = ms[ms.size() / 2];
    return first;
}

double rmseAgainst(const Image& image, const Image& truth) {
    if (nonFinitePixels(image) > 0) return std::numeric_limits<double>::quiet_NaN();
    return compareImages(image, truth).rmse;
}

Crossings missedCrossings(const Image& image, const Image& truth, double minAlpha) {
    if (image.width != truth.width || image.height != truth.height)
        fail("missedCrossings: images of ", image.width, "x", image.height, " and ", truth.width,
             "x", truth.height);
    Crossings c;
    for (size_t i = 0; i < truth.pixels.size(); ++i) {
        const float a = truth.pixels[i].w;
        if (!(a >= minAlpha)) continue;
        ++c.shown;
        c.missed += image.pixels[i].w < 0.5f * a;
    }
    return c;
}

Image crossingMap(const Image& image, const Image& truth, double minAlpha) {
    missedCrossings(image, truth, minAlpha);  // checks the sizes
    Image map = truth;
    for (size_t i = 0; i < truth.pixels.size(); ++i) {
        const float a = truth.pixels[i].w;
        const bool missed = a >= minAlpha && image.pixels[i].w < 0.5f * a;
        map.pixels[i] = missed ? vec4(1.0f, 0.0f, 0.0f, 1.0f) : vec4(vec3(0.6f * a), 1.0f);
    }
    return map;
}

void addHealth(StudyTable::Row& row, const Rendering& r, const Rendering* extra) {
    size_t nonFinite = nonFinitePixels(r.image);
    uint64_t unfinished = r.stats.unfinishedRays;
    if (extra) {
        nonFinite += nonFinitePixels(extra->image);
        unfinished += extra->stats.unfinishedRays;
    }
    row.values.emplace_back("nonfinite_pixels", double(nonFinite));
    row.values.emplace_back("unfinished_rays", double(unfinished));
    row.values.emplace_back("evaluations", double(r.stats.mlsEvaluations));
    row.values.emplace_back("evaluations_max_per_ray", double(r.stats.evaluationsMaxPerRay));
    row.values.emplace_back("fallbacks", double(r.stats.fallbacks));
}

}  // namespace vmls
