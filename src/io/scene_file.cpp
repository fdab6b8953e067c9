// Scene parsing with toml++, driven by the tables of base/scene_settings.h: every key is checked
// for type, length and range, and every message starts with "file:line:" and names the table and
// key. The checks across keys of a section, and across sections, follow the tables.
#include "io/scene_file.h"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <span>
#include <type_traits>
#include <utility>

#include "base/data_format.h"
#include "base/scene_settings.h"
#include "core/error.h"
#include "core/format_vec.h"

namespace vmls {
namespace {

std::string_view typeName(const toml::node& node) {
    switch (node.type()) {
        case toml::node_type::table: return "table";
        case toml::node_type::array: return "array";
        case toml::node_type::string: return "string";
        case toml::node_type::integer: return "integer";
        case toml::node_type::floating_point: return "float";
        case toml::node_type::boolean: return "boolean";
        case toml::node_type::date: return "date";
        case toml::node_type::time: return "time";
        case toml::node_type::date_time: return "date-time";
        default: return "nothing";
    }
}

/// Strings joined by ", ", each as `quote` writes it (for lists in messages).
template <class Strings, class Quote>
std::string joined(const Strings& strings, Quote quote) {
    std::string list;
    for (const auto& s : strings) list += cat(list.empty() ? "" : ", ", quote(s));
    return list;
}

/// The keys a section gave, in the file's order, with their nodes (for the checks across keys).
class GivenKeys {
public:
    void add(std::string_view key, const toml::node* node) { m_keys.emplace_back(key, node); }
    /// The node of `key`, or nullptr when the section left it out.
    const toml::node* operator[](std::string_view key) const {
        for (const auto& [k, node] : m_keys)
            if (k == key) return node;
        return nullptr;
    }
    const std::vector<std::pair<std::string_view, const toml::node*>>& keys() const {
        return m_keys;
    }

private:
    std::vector<std::pair<std::string_view, const toml::node*>> m_keys;
};

/// Turns one parsed TOML document into a Scene; `what` strings read "[table] key".
class SceneParser {
public:
    explicit SceneParser(std::filesystem::path file) : m_file(std::move(file)) {}

    Scene parse(std::string_view text, const std::vector<std::string>& overrides,
                const std::string& overrideOrigin = {}) {
        toml::table root;
        try {
            root = toml::parse(text, m_file.string());
        } catch (const toml::parse_error& e) {
            failAt(e.source(), "TOML syntax error: ", e.description(), " (column ",
                   e.source().begin.column, ")");
        }
        for (const std::string& o : overrides) applyOverride(root, o, overrideOrigin);
        Scene scene;
        scene.file = m_file;
        const auto names = sceneSectionNames();
        // Named references, not structured bindings: lambdas below capture them (clang 14).
        for (auto&& entry : root) {
            const toml::key& key = entry.first;
            const toml::node& node = entry.second;
            const std::string_view name = key.str();
            if (std::find(names.begin(), names.end(), name) == names.end()) {
                const std::string tables = joined(names, [](auto n) { return cat("[", n, "]"); });
                if (node.is_table())
                    failAt(key.source(), "unknown table [", name, "] (known tables: ", tables, ")");
                failAt(key.source(), "unknown key '", name,
                       "' at top level (every key belongs to one of the tables ", tables, ")");
            }
            const toml::table* table = node.as_table();
            if (!table)
                failAt(key.source(), "[", name, "] must be a table, got ", typeName(node));
            forEachSection(scene, [&](const auto& section, auto& params) {
                if (section.name != name) return;
                const GivenKeys given = parseSection(*table, section, params);
                checkSection(params, given, key.source());
            });
        }
        // Samples in memory may be a mesh: preparing them checks these two (prepared_scene.cpp).
        const bool irregular = scene.volume.source == VolumeSource::Mesh ||
                               scene.volume.source == VolumeSource::Plot3d ||
                               scene.volume.source == VolumeSource::Memory;
        if (scene.reconstruction.method == Method::TetLinear && !irregular)
            fail(m_file.string(), ": [reconstruction] method = \"tet_linear\" interpolates in the "
                 "tets of a mesh and needs [volume] source = \"mesh\" or \"plot3d\"");
        if (scene.reconstruction.supportShape == SupportShape::Ellipsoid && !irregular)
            fail(m_file.string(), ": [reconstruction] support_shape = \"ellipsoid\" fits each "
                 "sample's ellipsoid to its mesh or grid neighbours and needs [volume] source = "
                 "\"mesh\" or \"plot3d\"; a regular grid's supports are per axis already");
        if (scene.reconstruction.method == Method::Analytic && scene.volume.translate != dvec3(0.0))
            fail(m_file.string(), ": [volume] translate moves the samples, but method = "
                 "\"analytic\" evaluates the Marschner-Lobb function at world positions; "
                 "translate the camera instead");
        if (scene.reconstruction.method == Method::Analytic &&
            scene.volume.source != VolumeSource::MarschnerLobb)
            fail(m_file.string(), ": [reconstruction] method = \"analytic\" evaluates the "
                 "Marschner-Lobb function itself and needs [volume] source = \"marschner_lobb\"");
        return scene;
    }

private:
    template <class... Args>
    [[noreturn]] void failAt(const toml::source_region& where, Args&&... args) const {
        // A value that came from the command line names the --set it came from.
        if (where.path && *where.path != m_file.string())
            fail(*where.path, ": ", std::forward<Args>(args)...);
        fail(m_file.string(), ":", where.begin.line, ": ", std::forward<Args>(args)...);
    }

    /// Applies one command-line override "table.key=value" (value in TOML syntax; a bare word
    /// is taken as a string) on top of the file's tables; messages name `origin`, by default
    /// "--set table.key=value".
    static void applyOverride(toml::table& root, const std::string& text,
                              const std::string& origin) {
        const size_t eq = text.find('=');
        const size_t dot = text.find('.');
        if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
            eq == dot + 1)
            fail("--set ", text, ": expected TABLE.KEY=VALUE, for example --set integration.step=0.5");
        const std::string table = text.substr(0, dot);
        const std::string key = text.substr(dot + 1, eq - dot - 1);
        const std::string value = text.substr(eq + 1);
        const std::string source = origin.empty() ? "--set " + text : origin;
        const auto names = sceneSectionNames();
        if (std::find(names.begin(), names.end(), table) == names.end())
            fail(source, ": unknown table [", table,
                 "] (known tables: ", joined(names, [](auto n) { return n; }), ")");
        toml::table mini;
        try {
            mini = toml::parse(cat("[", table, "]\n", key, " = ", value, "\n"), source);
        } catch (const toml::parse_error&) {
            try {  // a bare word, such as --set integration.scheme=standard
                mini = toml::parse(cat("[", table, "]\n", key, " = '", value, "'\n"), source);
            } catch (const toml::parse_error& e) {
                fail(source, ": ", e.description());
            }
        }
        toml::table* values = mini[table].as_table();
        if (!values || values->size() != 1) fail(source, ": expected TABLE.KEY=VALUE");
        toml::table* target = root[table].as_table();
        if (!target) {
            if (root.contains(table)) fail(source, ": [", table, "] in the scene is not a table");
            root.insert(table, toml::table{});
            target = root[table].as_table();
        }
        // Key and value moved, not copied: a toml++ copy drops the source region messages cite.
        for (auto&& [k, v] : *values) target->insert_or_assign(toml::key(k), std::move(v));
    }
    template <class... Args>
    [[noreturn]] void failAt(const toml::node& node, Args&&... args) const {
        failAt(node.source(), std::forward<Args>(args)...);
    }
    template <class S>
    [[noreturn]] void unknownKey(const toml::key& key, const SettingsSection<S>& section) const {
        failAt(key.source(), "unknown key '", key.str(), "' in ", section.header,
               " (known keys: ", section.keyList(), ")");
    }

    double number(const toml::node& node, const std::string& what) const {
        double v = 0.0;
        if (const auto* i = node.as_integer())
            v = double(i->get());
        else if (const auto* f = node.as_floating_point())
            v = f->get();
        else
            failAt(node, what, " must be a number, got ", typeName(node));
        if (!std::isfinite(v)) failAt(node, what, " = ", v, " must be finite");
        return v;
    }

    int64_t integer(const toml::node& node, const std::string& what) const {
        const auto* i = node.as_integer();
        if (!i) failAt(node, what, " must be an integer, got ", typeName(node));
        return i->get();
    }

    bool boolean(const toml::node& node, const std::string& what) const {
        const auto* b = node.as_boolean();
        if (!b) failAt(node, what, " must be true or false, got ", typeName(node));
        return b->get();
    }

    std::string string(const toml::node& node, const std::string& what) const {
        const auto* s = node.as_string();
        if (!s) failAt(node, what, " must be a string, got ", typeName(node));
        return s->get();
    }

    /// The index of the string value among `options`.
    size_t choice(const toml::node& node, const std::string& what,
                  std::span<const std::string_view> options) const {
        const std::string value = string(node, what);
        size_t index = 0;
        std::string list;
        for (std::string_view option : options) {
            if (value == option) return index;
            list += cat(index ? ", " : "", "\"", option, "\"");
            ++index;
        }
        failAt(node, what, " = \"", value, "\" must be one of ", list);
    }

    const toml::array& arrayOf(const toml::node& node, const std::string& what, size_t n,
                               std::string_view elements) const {
        const auto* a = node.as_array();
        if (!a) failAt(node, what, " must be an array of ", n, " ", elements, ", got ", typeName(node));
        if (a->size() != n)
            failAt(node, what, " must be an array of ", n, " ", elements, ", got ", a->size(),
                   a->size() == 1 ? " element" : " elements");
        return *a;
    }

    /// Reads the keys of one table into `params` by the section's rows; returns the keys given.
    template <class S>
    GivenKeys parseSection(const toml::table& table, const SettingsSection<S>& section,
                           S& params) const {
        GivenKeys given;
        for (auto&& entry : table) {
            const toml::key& key = entry.first;
            const toml::node& node = entry.second;
            const Setting<S>* setting = section.find(key.str());
            if (!setting) unknownKey(key, section);
            const std::string what = cat(section.header, " ", setting->key);
            std::visit(
                [&](const auto& member) {
                    if constexpr (std::is_same_v<std::decay_t<decltype(member)>, ChoiceMember<S>>)
                        member.set(params, uint32_t(choice(node, what, member.names)));
                    else
                        read(node, what, *setting, params.*member);
                },
                setting->member);
            if (setting->given) params.*(setting->given) = true;
            given.add(setting->key, &node);
        }
        for (const Setting<S>& setting : section.keys)
            if (setting.required && !given[setting.key])
                failAt(table, section.header, " needs ", setting.key, " = ...", setting.note);
        return given;
    }

    /// Fails unless `v` lies in the row's range: "WHAT = V must be RANGE NOTE".
    template <class Row, class V>
    void checkRange(const toml::node& node, const std::string& what, const Row& row, V v) const {
        if (!row.range.contains(double(v)))
            failAt(node, what, " = ", v, " must be ", row.range.describe(), row.note);
    }

    template <class Row>
    void read(const toml::node& node, const std::string& what, const Row& row, double& v) const {
        v = number(node, what);
        checkRange(node, what, row, v);
    }
    template <class Row, class U>
        requires std::is_same_v<U, uint32_t> || std::is_same_v<U, uint64_t>
    void read(const toml::node& node, const std::string& what, const Row& row, U& v) const {
        const int64_t i = integer(node, what);
        checkRange(node, what, row, i);
        v = U(i);
    }
    template <class Row>
    void read(const toml::node& node, const std::string& what, const Row&, bool& v) const {
        v = boolean(node, what);
    }
    template <class Row>
    void read(const toml::node& node, const std::string& what, const Row&, std::string& v) const {
        v = string(node, what);
    }
    /// A file named relative to the scene file's folder, made absolute.
    template <class Row>
    void read(const toml::node& node, const std::string& what, const Row&,
              std::filesystem::path& v) const {
        const std::string file = string(node, what);
        if (file.empty()) failAt(node, what, " must not be empty");
        v = std::filesystem::absolute(m_file.parent_path() / std::filesystem::path(file))
                .lexically_normal();
    }
    /// 3 numbers (a colour's [r, g, b]), each in the row's range; not all zero where it says so.
    template <class Row>
    void read(const toml::node& node, const std::string& what, const Row& row, dvec3& v) const {
        const toml::array& a = arrayOf(node, what, 3,
                                       row.type == SettingType::Color ? "numbers [r, g, b]"
                                                                      : "numbers");
        for (size_t i = 0; i < 3; ++i) {
            const std::string element = cat(what, "[", i, "]");
            v[int(i)] = number(a[i], element);
            checkRange(a[i], element, row, v[int(i)]);
        }
        if (row.nonZero && v == dvec3(0.0))
            failAt(node, what, " = ", formatVec(v), " must not be zero", row.note);
    }
    /// 3 integers, each in the row's range (the note explains its lower bound).
    template <class Row>
    void read(const toml::node& node, const std::string& what, const Row& row, uvec3& v) const {
        const toml::array& a = arrayOf(node, what, 3, "integers");
        for (size_t i = 0; i < 3; ++i) {
            const std::string element = cat(what, "[", i, "]");
            const int64_t d = integer(a[i], element);
            if (double(d) < row.range.lo)
                failAt(a[i], element, " = ", d, " must be >= ", int64_t(row.range.lo), row.note);
            if (double(d) > row.range.hi)
                failAt(a[i], element, " = ", d, " must be <= ", int64_t(row.range.hi));
            v[int(i)] = uint32_t(d);
        }
    }
    /// [lo, hi] with lo < hi.
    template <class Row>
    void read(const toml::node& node, const std::string& what, const Row& row,
              std::optional<dvec2>& v) const {
        const toml::array& a = arrayOf(node, what, 2, "numbers");
        std::array<double, 2> r{};
        for (size_t i = 0; i < 2; ++i) r[i] = number(a[i], cat(what, "[", i, "]"));
        if (!(r[0] < r[1]))
            failAt(node, what, " = ", formatVec(r.data(), 2), " must be increasing", row.note);
        v = dvec2(r[0], r[1]);
    }
    template <class Row, class V>
    void read(const toml::node& node, const std::string& what, const Row& row,
              std::optional<V>& v) const {
        V value{};
        read(node, what, row, value);
        v = value;
    }

    /// [transfer] points: [s, r, g, b, tau] each, s ascending, colour and tau >= 0.
    template <class Row>
    void read(const toml::node& node, const std::string& what, const Row&,
              std::vector<TransferPoint>& points) const {
        const auto* list = node.as_array();
        if (!list)
            failAt(node, what, " must be an array of [s, r, g, b, tau] arrays, got ",
                   typeName(node));
        if (list->empty())
            failAt(node, what,
                   " must not be empty (leave the key out for the default ramp over the range)");
        points.clear();
        for (size_t i = 0; i < list->size(); ++i) {
            const toml::node& p = (*list)[i];
            const std::string pointWhat = cat(what, "[", i, "]");
            const toml::array& a = arrayOf(p, pointWhat, 5, "numbers [s, r, g, b, tau]");
            std::array<double, 5> v{};
            for (size_t c = 0; c < 5; ++c) v[c] = number(a[c], cat(pointWhat, "[", c, "]"));
            TransferPoint point{v[0], dvec3(v[1], v[2], v[3]), v[4]};
            for (size_t c = 1; c < 4; ++c)
                if (v[c] < 0.0)
                    failAt(a[c], pointWhat, " colour ", "rgb"[c - 1], " = ", v[c], " must be >= 0");
            if (point.tau < 0.0) failAt(a[4], pointWhat, " tau = ", point.tau, " must be >= 0");
            if (i > 0 && !(point.s > points.back().s))
                failAt(a[0], pointWhat, " s = ", point.s, " must be greater than s = ",
                       points.back().s, " of the previous point (s must be ascending)");
            points.push_back(point);
        }
    }

    /// An array of tables [[table.key]] (or of inline tables), each read by its own section.
    template <class Row, class E>
    void read(const toml::node& node, const std::string& what, const Row&,
              std::vector<E>& elements) const {
        const SettingsSection<E>& section = settingsOf<E>();
        const auto* a = node.as_array();
        if (!a)
            failAt(node, what, " must be an array of tables (write each as ", section.header,
                   "), got ", typeName(node));
        std::vector<const toml::table*> tables;
        for (size_t i = 0; i < a->size(); ++i) {
            const toml::table* t = (*a)[i].as_table();
            if (!t)
                failAt((*a)[i], what, "[", i, "] must be a table (write each as ", section.header,
                       "), got ", typeName((*a)[i]));
            tables.push_back(t);
        }
        elements.clear();
        for (const toml::table* t : tables) {
            E element;
            parseSection(*t, section, element);
            elements.push_back(element);
        }
    }

    // The checks across the keys of a section, once all its keys are read.
    template <class S>
    void checkSection(S&, const GivenKeys&, const toml::source_region&) const {}

    void checkSection(CameraParams& camera, const GivenKeys& given,
                      const toml::source_region&) const {
        if (!camera.eye || !camera.target) return;
        const toml::node* upNode = given["up"];
        const toml::node* targetNode = given["target"];
        const dvec3 forward = *camera.target - *camera.eye;
        if (forward == dvec3(0.0))
            failAt(*targetNode, "[camera] eye and target must differ (both are ",
                   formatVec(*camera.eye), ")");
        if (glm::length(glm::cross(glm::normalize(forward), glm::normalize(camera.up))) < 1e-6)
            failAt(upNode ? *upNode : *targetNode, "[camera] up = ", formatVec(camera.up),
                   " is parallel to the view direction target - eye = ", formatVec(forward),
                   "; choose another up");
    }

    void checkSection(VolumeParams& volume, const GivenKeys& given,
                      const toml::source_region& tableKey) const {
        // The first raw-only key, to reject it for other sources.
        const toml::node* rawOnly = nullptr;
        std::string_view rawOnlyName;
        for (const auto& [key, node] : given.keys())
            if (!rawOnly &&
                settingsOf<VolumeParams>().find(key)->sources == sourceSet({VolumeSource::Raw})) {
                rawOnly = node;
                rawOnlyName = key;
            }
        const toml::node* fileNode = given["file"];
        const toml::node* solutionNode = given["solution"];
        if (!given["source"] && fileNode) {
            // The format follows from the file (data_format.h); source still overrides.
            const std::optional<DataFormat> format = dataFormatOf(volume.file);
            if (solutionNode)
                volume.source = VolumeSource::Plot3d;
            else if (format)
                volume.source = sourceOf(*format);
            else if (rawOnly)
                volume.source = VolumeSource::Raw;
            else
                failAt(*fileNode, "[volume] file = \"", volume.file.filename().string(),
                       "\": the extension does not tell the format (vmls knows ",
                       knownDataExtensions(), "); name it with source = \"raw\" (and dims and "
                       "dtype), \"mesh\" or \"plot3d\" (and solution)");
        }
        if (volume.source == VolumeSource::Raw && !fileNode)
            failAt(tableKey, "[volume] source = \"raw\" needs file = \"...\" (the raw sample file, "
                             "relative to the scene file's folder)");
        if (volume.source == VolumeSource::Mesh && !fileNode)
            failAt(tableKey, "[volume] source = \"mesh\" needs file = \"...\" (one of ",
                   knownDataExtensions(), ", relative to the scene file's folder)");
        if (volume.source == VolumeSource::Plot3d && (!fileNode || !solutionNode))
            failAt(tableKey, "[volume] source = \"plot3d\" needs file = \"...\" (the xyz grid) "
                             "and solution = \"...\" (the q file), relative to the scene file's "
                             "folder");
        if (volume.source != VolumeSource::Plot3d && solutionNode)
            failAt(*solutionNode, "[volume] solution (a PLOT3D q file) is only used with source = "
                                  "\"plot3d\"");
        if (volume.source == VolumeSource::MarschnerLobb && fileNode)
            failAt(*fileNode, "[volume] file is only used with source = \"raw\", \"mesh\" or "
                              "\"plot3d\"");
        if (volume.source != VolumeSource::Raw && rawOnly)
            failAt(*rawOnly, "[volume] ", rawOnlyName, " is only used with source = \"raw\", but "
                   "source is \"", toString(volume.source), "\"");
        if (volume.source == VolumeSource::Memory)
            for (const auto& [key, node] : given.keys())
                if (key != "source" && key != "range" && key != "translate")
                    failAt(*node, "[volume] ", key, " is given by the samples in memory (the Python "
                           "module's scene.volume = vmls.Grid(...) and the like); with source = "
                           "\"memory\" [volume] takes only range and translate");
    }

    void checkSection(IntegrationParams& integration, const GivenKeys& given,
                      const toml::source_region&) const {
        // Cross-key checks name the line of whichever key is given (l_max's when both are).
        const toml::node* at = given["l_max"] ? given["l_max"] : given["l_min"];
        if (at && integration.lMin > integration.lMax)
            failAt(*at, "[integration] l_min = ", integration.lMin, " is greater than l_max = ",
                   integration.lMax, "; the shortest interval must not exceed the longest");
        if (at && integration.lMax / integration.lMin > kMaxAdaptiveRatio)
            failAt(*at, "[integration] l_max / l_min = ", integration.lMax / integration.lMin,
                   " exceeds ", kMaxAdaptiveRatio,
                   " (2^12): the subdivision would need more than 13 levels");
    }

    std::filesystem::path m_file;
};

}  // namespace

void checkSceneValue(const std::string& origin, const std::string& assignment) {
    // No file: every message names the origin the value came from.
    SceneParser("").parse("", {assignment}, origin);
}

Scene loadScene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        fail("cannot open scene file '", path.string(), "': it is a directory");
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) fail("cannot open scene file '", path.string(), "': ", std::strerror(errno));
    std::string text;
    char buffer[65536];
    size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
    const bool bad = std::ferror(f) != 0;
    const int err = errno;
    std::fclose(f);
    if (bad) fail("cannot read scene file '", path.string(), "': ", std::strerror(err));
    return parseScene(text, path, overrides);
}

Scene parseScene(std::string_view text, const std::filesystem::path& path,
                 const std::vector<std::string>& overrides) {
    return SceneParser(path).parse(text, overrides);
}

}  // namespace vmls
