// Scene writing, the inverse of scene.cpp: parseScene(sceneToToml(s)) == s for every scene the
// reader can produce, so that a scene edited in vmls view can be saved and rendered again.
#include "io/scene_file.h"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "core/quoted.h"

namespace vmls {
namespace {


/// The lines of one TOML document, table by table. `m_what` names the current table in messages
/// ("[camera]", "[[transfer.iso]]").
class TomlWriter {
public:
    void comment(std::string_view text) { m_text += cat("# ", text, "\n"); }

    /// Starts a table, or one element of an array of tables when `header` is "[[...]]".
    void table(std::string_view header) {
        m_text += cat("\n", header, "\n");
        m_what = header;
    }

    void number(std::string_view key, double v) { line(key, format(key, v)); }
    void integer(std::string_view key, uint64_t v) { line(key, cat(v)); }
    void boolean(std::string_view key, bool v) { line(key, v ? "true" : "false"); }
    void string(std::string_view key, std::string_view v) { line(key, quotedString(v)); }
    void vector(std::string_view key, const dvec3& v) { line(key, format(key, &v.x, 3)); }
    void vector(std::string_view key, const dvec2& v) { line(key, format(key, &v.x, 2)); }
    void vector(std::string_view key, const uvec3& v) {
        line(key, cat("[", v.x, ", ", v.y, ", ", v.z, "]"));
    }

    /// An absolute path: the reader resolves relative ones against the folder of the scene file,
    /// which need not be the folder the path was relative to, while an absolute one stays.
    void path(std::string_view key, const std::filesystem::path& p) {
        string(key, std::filesystem::absolute(p).lexically_normal().string());
    }

    /// [transfer] points, one [s, r, g, b, tau] per line, aligned under the first.
    void points(const std::vector<TransferPoint>& points) {
        const std::string key = "points";
        std::string value = "[";
        for (size_t i = 0; i < points.size(); ++i) {
            const TransferPoint& p = points[i];
            const std::array<double, 5> v{p.s, p.color.x, p.color.y, p.color.z, p.tau};
            if (i) value += cat(",\n", std::string(key.size() + 4, ' '));
            value += format(key, v.data(), v.size());
        }
        line(key, value + "]");
    }

    std::string text() const { return m_text; }

private:
    void line(std::string_view key, std::string_view value) {
        m_text += cat(key, " = ", value, "\n");
    }

    /// The shortest text that reads back as exactly v (std::to_chars), kept a TOML float with
    /// ".0" when it has neither point nor exponent: a digit string beyond int64 is no TOML integer.
    std::string format(std::string_view key, double v) const {
        // The reader rejects NaN and infinities, so a file holding one could not be loaded again.
        if (!std::isfinite(v))
            fail("cannot save the scene: ", m_what, " ", key, " = ", v,
                 " is not finite (scene files hold finite numbers only)");
        char buffer[64];  // the longest double, -2.2250738585072014e-308, takes 24
        std::string s(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
        if (s.find_first_of(".e") == std::string::npos) s += ".0";
        return s;
    }

    std::string format(std::string_view key, const double* v, size_t n) const {
        std::string s = "[";
        for (size_t i = 0; i < n; ++i) s += cat(i ? ", " : "", format(key, v[i]));
        return s + "]";
    }

    std::string m_text;
    std::string m_what;
};

void writeCamera(TomlWriter& w, const CameraParams& camera) {
    w.table("[camera]");
    // Unset, they are derived from the volume box when it is known (resolveCamera).
    if (camera.eye) w.vector("eye", *camera.eye);
    if (camera.target) w.vector("target", *camera.target);
    w.vector("up", camera.up);
    w.number("fov", camera.fov);
    w.integer("width", camera.width);
    w.integer("height", camera.height);
}

// Keys the reader rejects for the volume's source (they would go unused) are left out, so that
// the file loads: file with marschner_lobb, solution but with plot3d, the raw keys but with raw.
void writeVolume(TomlWriter& w, const VolumeParams& volume) {
    w.table("[volume]");
    w.string("source", toString(volume.source));
    w.vector("dims", volume.dims);
    w.vector("origin", volume.origin);
    w.vector("spacing", volume.spacing);
    if (volume.range) w.vector("range", *volume.range);
    if (volume.source != VolumeSource::MarschnerLobb && !volume.file.empty())
        w.path("file", volume.file);
    if (volume.source == VolumeSource::Plot3d && !volume.solution.empty())
        w.path("solution", volume.solution);
    w.vector("translate", volume.translate);
    // Empty means the default array (the first, or plot3d's density); "" would read the same,
    // but the key left out says so.
    if (!volume.array.empty()) w.string("array", volume.array);
    if (volume.source == VolumeSource::Raw) {
        w.string("dtype", toString(volume.dtype));
        w.string("byte_order", volume.bigEndian ? "big" : "little");
        if (volume.headerBytes > uint64_t(std::numeric_limits<int64_t>::max()))
            fail("cannot save the scene: [volume] header_bytes = ", volume.headerBytes,
                 " exceeds the largest TOML integer");
        w.integer("header_bytes", volume.headerBytes);
    }
}

void writeReconstruction(TomlWriter& w, const ReconstructionParams& rec, VolumeSource source) {
    w.table("[reconstruction]");
    w.string("method", toString(rec.method));
    w.string("basis", toString(rec.basis));
    w.string("weight", toString(rec.weight));
    // A scene without support gives meshes and curvilinear grids kMeshSupport, which writing the
    // grid default 2.4 would replace. Grids use the value either way (supportGiven only concerns
    // irregular data), so one that differs from the default is written even when not given.
    const bool irregular = source == VolumeSource::Mesh || source == VolumeSource::Plot3d;
    if (rec.supportGiven || (!irregular && rec.support != ReconstructionParams{}.support))
        w.number("support", rec.support);
    w.integer("neighbours", rec.neighbours);
    w.string("neighbour_search", toString(rec.neighbourSearch));
    w.string("gradient", toString(rec.gradient));
    w.string("support_shape", toString(rec.supportShape));
    w.number("anisotropy_limit", rec.anisotropyLimit);
    w.number("pivot", rec.pivot);
    w.string("gpu_frame", rec.gpuWorldFrame ? "world" : "centred");
}

void writeTransfer(TomlWriter& w, const TransferParams& transfer) {
    w.table("[transfer]");
    // No points is the default ramp (or the transparent base of isos); the reader rejects [].
    if (!transfer.points.empty()) w.points(transfer.points);
    for (const IsoPeak& iso : transfer.isos) {
        w.table("[[transfer.iso]]");
        w.number("value", iso.value);
        w.vector("color", iso.color);
        w.number("tau", iso.tau);
        // Width 0 stands for 1% of the transfer range (mergeIsoPeaks); the reader wants > 0.
        if (iso.width > 0.0) w.number("width", iso.width);
    }
}

void writeIntegration(TomlWriter& w, const IntegrationParams& integration) {
    w.table("[integration]");
    w.string("scheme", toString(integration.scheme));
    w.number("step", integration.step);
    w.number("l_min", integration.lMin);
    w.number("l_max", integration.lMax);
    w.number("epsilon", integration.epsilon);
    w.boolean("extrema", integration.extrema);
    w.number("truth_step", integration.truthStep);
    w.number("opacity_cutoff", integration.opacityCutoff);
    w.integer("table_size", integration.tableSize);
    // Unset, the tables take their longest length as the step.
    if (integration.tableStep) w.number("table_step", *integration.tableStep);
}

void writeLighting(TomlWriter& w, const LightingParams& lighting) {
    w.table("[lighting]");
    w.boolean("enabled", lighting.enabled);
    w.number("ambient", lighting.ambient);
    w.number("diffuse", lighting.diffuse);
    w.number("specular", lighting.specular);
    w.number("shininess", lighting.shininess);
    w.boolean("headlight", lighting.headlight);
    for (const DirectionalLight& light : lighting.lights) {
        w.table("[[lighting.lights]]");
        w.vector("direction", light.direction);
        w.number("intensity", light.intensity);
    }
}

}  // namespace

std::string sceneToToml(const Scene& scene) {
    TomlWriter w;
    w.comment("saved by vmls view; scenes/README.md documents every key");
    writeCamera(w, scene.camera);
    writeVolume(w, scene.volume);
    writeReconstruction(w, scene.reconstruction, scene.volume.source);
    writeTransfer(w, scene.transfer);
    writeIntegration(w, scene.integration);
    writeLighting(w, scene.lighting);
    return w.text();
}

void saveScene(const std::filesystem::path& path, const Scene& scene) {
    // Formatted first: a value that cannot be saved leaves an existing file untouched.
    const std::string text = sceneToToml(scene);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) fail("cannot write scene file '", path.string(), "': ", std::strerror(errno));
    const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    const int writeError = errno;
    // fclose flushes, so a full disk may only show here.
    const bool closed = std::fclose(f) == 0;
    const int closeError = errno;
    if (!written || !closed)
        fail("cannot write scene file '", path.string(),
             "': ", std::strerror(written ? closeError : writeError));
}

}  // namespace vmls
