// Study 3: the same volume translated far from the origin. The GPU works in float: positions of
// world size |t| keep |t| 2^-24 of precision, so a volume 1e5 units out (spacing 0.05) would be
// sampled a sixth of a spacing off. vmls uploads every position relative to the domain's centre
// (renderOrigin, subtracted in double): the image then depends on the offset only where double
// itself runs out. The sweep measures both frames (gpu_frame = "centred", vmls, and "world").
#include <cmath>
#include <iomanip>
#include <sstream>

#include "scene/prepared_scene.h"
#include "scene/tables.h"
#include "core/error.h"
#include "io/image_compare.h"
#include "studies/study.h"

namespace vmls {

namespace {

/// Full double precision: the offsets reach 1e16.
std::string vec(const dvec3& v) {
    std::ostringstream s;
    s << std::setprecision(17) << "[" << v.x << ", " << v.y << ", " << v.z << "]";
    return s.str();
}

}  // namespace

StudyResult studyFarFromOrigin(const StudyContext& c) {
    const StudyParams& p = c.params;
    p.checkKnown({"scenes", "offsets", "direction", "size", "frames", "tolerance"});
    const std::vector<std::string> scenes =
        p.strings("scenes", {"../../scenes/marschner_lobb.toml", "../../scenes/torso.toml"});
    const std::vector<double> offsets = p.numbers("offsets", {0, 1e3, 1e5, 1e7});
    const std::vector<double> d = p.numbers("direction", {1.0, 0.6, -0.8});
    if (d.size() != 3) fail(p.file.string(), ": [study] direction needs 3 numbers");
    const dvec3 direction = glm::normalize(dvec3(d[0], d[1], d[2]));
    const uint32_t size = uint32_t(p.number("size", 96));
    const std::vector<std::string> frames = p.strings("frames", {"centred", "world"});
    const double tolerance = p.number("tolerance", 1e-3);

    StudyResult r;
    for (const std::string& sceneName : scenes) {
        const std::filesystem::path scene = (p.file.parent_path() / sceneName).lexically_normal();
        const std::string name = scene.stem().string();
        const std::vector<std::string> base = {cat("camera.width=", size),
                                               cat("camera.height=", size)};
        Prepared untranslated = prepare(scene, base, false);
        const dvec3 eye = *untranslated.scene.camera.eye, target = *untranslated.scene.camera.target;
        const double unit = untranslated.unit();
        for (const std::string& frame : frames) {
            std::vector<std::string> sets = base;
            sets.push_back("reconstruction.gpu_frame=" + frame);
            const Rendering reference = renderScene(*c.gpu, scene, sets);
            double firstBad = 0.0, firstError = 0.0;
            for (double offset : offsets) {
                const dvec3 t = offset * direction;
                std::vector<std::string> moved = sets;
                moved.push_back("volume.translate=" + vec(t));
                moved.push_back("camera.eye=" + vec(eye + t));
                moved.push_back("camera.target=" + vec(target + t));
                Rendering img;
                try {
                    img = renderScene(*c.gpu, scene, moved);
                } catch (const Error& e) {
                    // Far enough out, double itself merges the data's positions (a mesh's hull
                    // stops being a surface): the error is the finding, not a crash.
                    StudyTable::Row& row = r.table.add();
                    row.labels = {{"scene", name}, {"frame", frame}, {"series", name + ", " + frame},
                                  {"error", e.what()}};
                    row.values = {{"offset", offset}, {"offset_units", offset / unit}};
                    if (firstError == 0.0) {
                        firstError = offset;
                        r.findings.push_back(cat(name, ", gpu_frame \"", frame, "\": at an offset of ",
                                                 fmt(offset), " world units the data cannot be "
                                                 "prepared any more: ", e.what()));
                    }
                    if (firstBad == 0.0) firstBad = offset;
                    continue;
                }
                const ImageDiff diff = compareImages(img.image, reference.image);
                const size_t bad = nonFinitePixels(img.image);
                StudyTable::Row& row = r.table.add();
                row.labels = {{"scene", name}, {"frame", frame}, {"series", name + ", " + frame}};
                row.values = {{"offset", offset},
                              {"offset_units", offset / unit},
                              {"rmse", diff.rmse},
                              {"max_abs", diff.maxAbs},
                              {"non_finite", double(bad)},
                              {"evaluations", double(img.stats.mlsEvaluations)},
                              {"evaluations_untranslated", double(reference.stats.mlsEvaluations)},
                              {"unfinished", double(img.stats.unfinishedRays)}};
                if (firstBad == 0.0 && !(diff.rmse <= tolerance)) firstBad = offset;
            }
            r.findings.push_back(
                firstBad == 0.0
                    ? cat(name, ", gpu_frame \"", frame, "\": within RMSE ", fmt(tolerance),
                          " of the untranslated image up to the largest offset, ",
                          fmt(offsets.back()), " world units (", fmt(offsets.back() / unit),
                          " length units).")
                    : cat(name, ", gpu_frame \"", frame, "\": breaks (RMSE > ", fmt(tolerance),
                          ") at an offset of ", fmt(firstBad), " world units (",
                          fmt(firstBad / unit), " length units of ", fmt(unit), ")."));
        }
    }
    r.charts.push_back({"far_from_origin_rmse.png",
                        "RMSE against the untranslated image vs the offset (world units)",
                        "offset", "rmse", "series", "", "", true, true});
    return r;
}

}  // namespace vmls
