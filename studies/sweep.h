// Helpers of the studies that sweep integration parameters (lmax, tables, termination): the
// scenes of a sweep file, override lists, renders that share one table build, and the ground
// truths the adaptive scheme is measured against.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "scene/prepared_scene.h"
#include "scene/tables.h"
#include "studies/study.h"

namespace vmls {

/// The scene files of sweep key `key`, or `fallback`, relative to the sweep file; throws Error
/// naming the key when one is missing.
std::vector<std::filesystem::path> sweepScenes(const StudyParams& params, const std::string& key,
                                               const std::vector<std::string>& fallback);

/// A scene's short name for tables and chart files: its file name without .toml.
std::string sceneName(const std::filesystem::path& scene);

/// True when the scene is the Marschner-Lobb volume (its analytic function is the truth).
bool hasAnalyticTruth(const std::filesystem::path& scene);

/// Splits "a=1;b=2" into {"a=1", "b=2"} (empty parts dropped): several --set overrides in one
/// string of a sweep file.
std::vector<std::string> splitSets(const std::string& text);

/// `a` followed by `b`.
std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b);

/// The overrides of a width x height image.
std::vector<std::string> imageSets(uint32_t size);

/// The truth scheme's image of the scene with the overrides; throws Error naming the scene when
/// it has a non-finite pixel or an unfinished ray (the reference itself must be sound).
Image renderTruth(const GpuContext& gpu, const std::filesystem::path& scene,
                  const std::vector<std::string>& sets);

/// One rendering of a prepared scene with the given tables, checked by the caller.
Rendering renderPrepared(const GpuContext& gpu, const Prepared& p, const PreintTables& tables);

/// The median GPU time (ms) of `repeats` renders after the first one (which is returned); with
/// repeats 0 the first render's own time.
Rendering renderTimed(const GpuContext& gpu, const Prepared& p, const PreintTables& tables,
                      uint32_t repeats, double& medianMs);

/// RMSE over premultiplied RGB of `image` against `truth` (same size); NaN when `image` has a
/// non-finite pixel (counted apart by addHealth).
double rmseAgainst(const Image& image, const Image& truth);

/// Pixels where `truth` shows an isosurface (alpha >= minAlpha) and, of those, the ones `image`
/// misses (alpha below half the truth's): the isosurface crossings the adaptive scheme skipped.
struct Crossings {
    size_t shown = 0;
    size_t missed = 0;
    double missedShare() const { return shown ? double(missed) / double(shown) : 0.0; }
};
Crossings missedCrossings(const Image& image, const Image& truth, double minAlpha);

/// A picture of missedCrossings for writePng: the truth's alpha in grey, missed pixels red.
Image crossingMap(const Image& image, const Image& truth, double minAlpha);

/// The columns every sweep row carries: render counts that must stay zero (non-finite pixels,
/// unfinished rays: those of `r` plus those of `extra`, a second render of the row) and the cost
/// of `r` (evaluations, their maximum per ray, fallbacks).
void addHealth(StudyTable::Row& row, const Rendering& r, const Rendering* extra = nullptr);

}  // namespace vmls
