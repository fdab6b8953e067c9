// The files of a render, in one place for vmls render and the window.
#include "scene/outputs.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "io/heatmap.h"
#include "io/image_io.h"
#include "scene/auto_scheme.h"
#include "scene/prepared_scene.h"

namespace vmls {

std::filesystem::path writeImages(const std::filesystem::path& exr, const Image& image) {
    const std::filesystem::path png = std::filesystem::path(exr).replace_extension(".png");
    writeExr(exr, image);
    writePng(png, image);
    return png;
}

JsonObject statsJson(const Prepared& p, const RenderStats& stats, std::string_view renderer) {
    const IntegrationParams& integration = p.scene.integration;
    JsonObject j;
    j.set("scene", p.scene.file.string());
    j.set("renderer", renderer);
    j.set("scheme", toString(integration.scheme));
    j.set("gradient", toString(p.scene.reconstruction.gradient));
    j.set("lighting", p.scene.lighting.enabled);
    if (integration.scheme == Scheme::Adaptive) {
        j.set("l_min", integration.lMin);
        j.set("l_max", integration.lMax);
        j.set("epsilon", integration.epsilon);
        j.set("extrema", integration.extrema);
        j.set("subdivision", toString(integration.subdivision));
    } else {
        j.set("step", integration.standardStep());
    }
    j.set("width", uint64_t(stats.width));
    j.set("height", uint64_t(stats.height));
    j.set("rays", stats.rays);
    j.set("mls_evaluations", stats.mlsEvaluations);
    j.set("evaluations_per_ray", stats.rays ? double(stats.mlsEvaluations) / double(stats.rays) : 0.0);
    j.set("evaluations_per_ray_max", uint64_t(stats.evaluationsMaxPerRay));
    j.set("fallbacks", stats.fallbacks);
    j.set("table_ms", stats.tableMs);
    j.set("render_ms", stats.renderMs);
    if (stats.hullMs > 0) j.set("hull_ms", stats.hullMs);
    j.set("evaluations_per_second",
          stats.renderMs > 0 ? double(stats.mlsEvaluations) / (stats.renderMs * 1e-3) : 0.0);
    if (stats.candidatesVisited > 0 && stats.mlsEvaluations > 0) {
        const double n = double(stats.mlsEvaluations);
        j.set("candidates_per_evaluation", double(stats.candidatesVisited) / n);
        j.set("neighbours_per_evaluation", double(stats.neighboursUsed) / n);
    }
    j.set("lane_occupancy", stats.laneOccupancy);
    j.set("skip_empty", stats.skipEmpty);
    j.set("skipped_share", stats.skippedShare());
    j.set("transparent_macrocells", stats.transparentCells);
    j.set("passes", uint64_t(stats.passes));
    j.set("tiles", uint64_t(stats.tiles));
    j.set("steps_per_pass", uint64_t(stats.stepsPerPass));
    j.set("unfinished_rays", stats.unfinishedRays);
    j.set("device", stats.device);
    if (p.autoChoice) j.set("auto_choice", p.autoChoice->json());
    if (stats.bricks > 1) j.set("bricks", uint64_t(stats.bricks));
    if (!stats.ranks.empty()) {
        JsonObject d;
        d.set("mode", stats.distribute);
        if (!stats.compositing.empty()) d.set("compositing", stats.compositing);
        d.set("ranks", stats.ranks.size());
        // A rank's figures; the totals' times are the slowest rank's.
        auto figures = [](const RankStats& r, bool total) {
            JsonObject o;
            o.set("samples", r.samples);
            o.set("ghost_samples", r.ghosts);
            o.set("device_bytes", r.deviceBytes);
            o.set("volume_bytes", r.volumeBytes);
            o.set("host_peak_bytes", r.hostPeakBytes);
            o.set("mls_evaluations", r.evaluations);
            o.set("continued_rays", r.continuedRays);
            o.set("hull_triangles", r.hullTriangles);
            o.set("bricks", r.bricks);
            o.set(total ? "render_ms_max" : "render_ms", r.renderMs);
            o.set(total ? "composite_ms_max" : "composite_ms", r.compositeMs);
            return o;
        };
        RankStats total;
        total.bricks = 0;
        for (const RankStats& r : stats.ranks) {
            d.set("rank_" + std::to_string(r.rank), figures(r, false));
            total.samples += r.samples;
            total.ghosts += r.ghosts;
            total.deviceBytes += r.deviceBytes;
            total.volumeBytes += r.volumeBytes;
            total.hostPeakBytes += r.hostPeakBytes;
            total.evaluations += r.evaluations;
            total.continuedRays += r.continuedRays;
            total.hullTriangles += r.hullTriangles;
            total.bricks += r.bricks;
            total.renderMs = std::max(total.renderMs, r.renderMs);
            total.compositeMs = std::max(total.compositeMs, r.compositeMs);
        }
        d.set("totals", figures(total, true));
        j.set("distributed", d);
    }
    return j;
}

void writeRenderOutputs(const std::filesystem::path& exr, const Prepared& p,
                        const Rendering& rendering, std::string_view renderer,
                        const std::optional<std::filesystem::path>& heatmap) {
    const Image& image = rendering.image;
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const vec4& v = image.pixels[i];
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || !std::isfinite(v.w))
            fail(p.scene.file.string(), ": pixel (", i % image.width, ", ", i / image.width,
                 ") is not finite; this is a bug, please report it");
    }
    writeImages(exr, image);
    if (heatmap)
        writeHeatmapPng(*heatmap, image.width, image.height, rendering.evaluations,
                        "MLS evaluations per pixel");
    statsJson(p, rendering.stats, renderer).write(std::filesystem::path(exr).replace_extension(".json"));
}

void writeWindowShot(const std::filesystem::path& png, uint32_t width, uint32_t height,
                     const std::vector<uint8_t>& rgba) {
    writePngRgba8(png, width, height, rgba);
}

}  // namespace vmls
