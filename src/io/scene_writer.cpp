// Scene writing, the inverse of scene_file.cpp and driven by the same tables
// (base/scene_settings.h): parseScene(sceneToToml(s)) == s for every scene the reader can
// produce, so that a scene edited in vmls view can be saved and rendered again. The settings
// text of vmls info writes the same values, one line per table.
#include "io/scene_file.h"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <type_traits>

#include "base/scene_settings.h"
#include "core/error.h"
#include "core/quoted.h"

namespace vmls {
namespace {

/// The lines of one TOML document, table by table, or (listing) one line per table with its keys
/// separated by commas. `m_what` names the current table in messages ("[camera]",
/// "[[transfer.iso]]").
class TomlWriter {
public:
    explicit TomlWriter(bool listing = false) : m_listing(listing) {}

    void comment(std::string_view text) { m_text += cat("# ", text, "\n"); }

    /// Starts a table, or one element of an array of tables when `header` is "[[...]]".
    void table(std::string_view header) {
        m_text += m_listing ? cat(m_text.empty() ? "" : "\n", header) : cat("\n", header, "\n");
        m_what = header;
        m_keys = 0;
    }

    void number(std::string_view key, double v) { line(key, format(key, v)); }
    void integer(std::string_view key, uint64_t v) {
        if (v > uint64_t(std::numeric_limits<int64_t>::max()))
            fail("cannot save the scene: ", m_what, " ", key, " = ", v,
                 " exceeds the largest TOML integer");
        line(key, cat(v));
    }
    void boolean(std::string_view key, bool v) { line(key, v ? "true" : "false"); }
    void string(std::string_view key, std::string_view v) { line(key, quotedString(v)); }
    void vector(std::string_view key, const dvec3& v) { line(key, format(key, &v.x, 3)); }
    void vector(std::string_view key, const dvec2& v) { line(key, format(key, &v.x, 2)); }
    void vector(std::string_view key, const uvec3& v) {
        line(key, cat("[", v.x, ", ", v.y, ", ", v.z, "]"));
    }
    /// A key left unset (listing only): what that means, in parentheses.
    void unset(std::string_view key, std::string_view meaning) {
        line(key, cat("(", meaning, ")"));
    }
    /// An empty array of tables (listing only).
    void none(std::string_view key) { line(key, "[]"); }

    /// An absolute path: the reader resolves relative ones against the folder of the scene file,
    /// which need not be the folder the path was relative to, while an absolute one stays.
    void path(std::string_view key, const std::filesystem::path& p) {
        string(key, std::filesystem::absolute(p).lexically_normal().string());
    }

    /// [transfer] points, one [s, r, g, b, tau] per line, aligned under the first.
    void points(std::string_view key, const std::vector<TransferPoint>& points) {
        std::string value = "[";
        for (size_t i = 0; i < points.size(); ++i) {
            const TransferPoint& p = points[i];
            const std::array<double, 5> v{p.s, p.color.x, p.color.y, p.color.z, p.tau};
            if (i) value += m_listing ? ", " : cat(",\n", std::string(key.size() + 4, ' '));
            value += format(key, v.data(), v.size());
        }
        line(key, value + "]");
    }

    std::string text() const { return m_listing && !m_text.empty() ? m_text + "\n" : m_text; }

private:
    void line(std::string_view key, std::string_view value) {
        m_text += m_listing ? cat(m_keys ? ", " : " ", key, " = ", value)
                            : cat(key, " = ", value, "\n");
        ++m_keys;
    }

    /// The shortest text that reads back as exactly v (std::to_chars), kept a TOML float with
    /// ".0" when it has neither point nor exponent: a digit string beyond int64 is no TOML integer.
    std::string format(std::string_view key, double v) const {
        // The reader rejects NaN and infinities, so a file holding one could not be loaded again
        // (a listing shows them as TOML spells them, nan and inf).
        if (!std::isfinite(v) && !m_listing)
            fail("cannot save the scene: ", m_what, " ", key, " = ", v,
                 " is not finite (scene files hold finite numbers only)");
        char buffer[64];  // the longest double, -2.2250738585072014e-308, takes 24
        std::string s(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
        if (std::isfinite(v) && s.find_first_of(".e") == std::string::npos) s += ".0";
        return s;
    }

    std::string format(std::string_view key, const double* v, size_t n) const {
        std::string s = "[";
        for (size_t i = 0; i < n; ++i) s += cat(i ? ", " : "", format(key, v[i]));
        return s + "]";
    }

    bool m_listing;
    std::string m_text;
    std::string m_what;
    size_t m_keys = 0;  // written in the current table
};

/// The element type of an array of tables (std::vector<IsoPeak>: IsoPeak); void for others.
template <class V>
struct ElementOf {
    using Type = void;
};
template <class E>
struct ElementOf<std::vector<E>> {
    using Type = E;
};

/// Whether a key that may stay unset is set: an optional with a value, a non-empty string, path
/// or list, a number other than 0.
template <class V>
bool isSet(const V& v) {
    if constexpr (requires { v.has_value(); })
        return v.has_value();
    else if constexpr (requires { v.empty(); })
        return !v.empty();
    else
        return v != V{};
}

// One value, as its type is written.
void value(TomlWriter& w, std::string_view key, double v) { w.number(key, v); }
void value(TomlWriter& w, std::string_view key, uint32_t v) { w.integer(key, v); }
void value(TomlWriter& w, std::string_view key, uint64_t v) { w.integer(key, v); }
void value(TomlWriter& w, std::string_view key, bool v) { w.boolean(key, v); }
void value(TomlWriter& w, std::string_view key, const std::string& v) { w.string(key, v); }
void value(TomlWriter& w, std::string_view key, const std::filesystem::path& v) { w.path(key, v); }
void value(TomlWriter& w, std::string_view key, const dvec3& v) { w.vector(key, v); }
void value(TomlWriter& w, std::string_view key, const uvec3& v) { w.vector(key, v); }
void value(TomlWriter& w, std::string_view key, const dvec2& v) { w.vector(key, v); }
void value(TomlWriter& w, std::string_view key, const std::vector<TransferPoint>& v) {
    w.points(key, v);
}
template <class V>
void value(TomlWriter& w, std::string_view key, const std::optional<V>& v) {
    value(w, key, *v);
}

/// Writes one section's keys by its table, then its arrays of tables. Keys the reader rejects for
/// the volume's source (they would go unused) are left out, so that the file loads: file with
/// marschner_lobb, solution but with plot3d, the raw keys but with raw. A listing shows the keys
/// left unset with their meaning and every array of tables, empty ones as [].
template <class S>
void writeSection(TomlWriter& w, const SettingsSection<S>& section, const S& params,
                  const Scene& scene, bool listing) {
    w.table(section.header);
    for (const Setting<S>& setting : section.keys) {
        if (setting.type == SettingType::Tables ||
            !usesSource(setting.sources, scene.volume.source))
            continue;
        if (setting.given && !listing) {
            // A scene without support gives meshes and curvilinear grids kMeshSupport, which
            // writing the grid default 2.4 would replace. Grids use the value either way
            // (supportGiven only concerns irregular data), so one that differs from the default
            // is written even when not given.
            const auto member = std::get<double S::*>(setting.member);
            if (!(params.*setting.given ||
                  (!scene.volume.irregular() && params.*member != S{}.*member)))
                continue;
        }
        std::visit(
            [&](const auto& member) {
                using M = std::decay_t<decltype(member)>;
                if constexpr (std::is_same_v<M, ChoiceMember<S>>) {
                    w.string(setting.key, member.names[member.get(params)]);
                } else {
                    const auto& v = params.*member;
                    using E = typename ElementOf<std::decay_t<decltype(v)>>::Type;
                    if constexpr (!HasSettings<E>) {
                        if (!setting.unset.empty() && !isSet(v)) {
                            if (listing) w.unset(setting.key, setting.unset);
                        } else {
                            value(w, setting.key, v);
                        }
                    }
                }
            },
            setting.member);
    }
    for (const Setting<S>& setting : section.keys) {
        if (setting.type != SettingType::Tables) continue;
        std::visit(
            [&](const auto& member) {
                if constexpr (!std::is_same_v<std::decay_t<decltype(member)>, ChoiceMember<S>>) {
                    using E = typename ElementOf<std::decay_t<decltype(params.*member)>>::Type;
                    if constexpr (HasSettings<E>) {
                        const auto& elements = params.*member;
                        if (listing && elements.empty()) w.none(setting.key);
                        for (const E& element : elements)
                            writeSection(w, settingsOf<E>(), element, scene, listing);
                    }
                }
            },
            setting.member);
    }
}

}  // namespace

std::string sceneToToml(const Scene& scene) {
    TomlWriter w;
    w.comment("saved by vmls view; scenes/README.md documents every key");
    forEachSection(scene, [&](const auto& section, const auto& params) {
        writeSection(w, section, params, scene, false);
    });
    return w.text();
}

std::string sceneSettingsText(const Scene& scene) {
    // The support irregular data use when the scene gives none (the writer leaves it out).
    Scene effective = scene;
    effective.reconstruction.support = scene.volume.irregular()
                                           ? scene.reconstruction.meshSupport()
                                           : scene.reconstruction.support;
    TomlWriter w(true);
    forEachSection(effective, [&](const auto& section, const auto& params) {
        writeSection(w, section, params, effective, true);
    });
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
