// Scene parsing with toml++: every key is checked for type, length and range, and every message
// starts with "file:line:" and names the table and key.
#include "io/scene_file.h"

#include <toml++/toml.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <utility>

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


constexpr int64_t kMaxImageSize = 16384;
constexpr int64_t kMaxDim = 65536;
constexpr int64_t kMaxTableSize = 4096;
constexpr double kMinTableStep = 1e-5;  // [integration] table_step, units
constexpr double kMaxTableStep = 100.0;

/// Turns one parsed TOML document into a Scene; `what` strings read "[table] key".
class SceneParser {
public:
    explicit SceneParser(std::filesystem::path file) : m_file(std::move(file)) {}

    Scene parse(std::string_view text, const std::vector<std::string>& overrides) {
        toml::table root;
        try {
            root = toml::parse(text, m_file.string());
        } catch (const toml::parse_error& e) {
            failAt(e.source(), "TOML syntax error: ", e.description(), " (column ",
                   e.source().begin.column, ")");
        }
        for (const std::string& o : overrides) applyOverride(root, o);
        Scene scene;
        scene.file = m_file;
        for (auto&& [key, node] : root) {
            const std::string_view name = key.str();
            const bool known = name == "camera" || name == "volume" || name == "reconstruction" ||
                               name == "transfer" || name == "integration" || name == "lighting";
            if (!known) {
                if (node.is_table())
                    failAt(key.source(), "unknown table [", name,
                           "] (known tables: [camera], [volume], [reconstruction], [transfer], "
                           "[integration], [lighting])");
                failAt(key.source(), "unknown key '", name,
                       "' at top level (every key belongs to one of the tables [camera], "
                       "[volume], [reconstruction], [transfer], [integration], [lighting])");
            }
            const toml::table* table = node.as_table();
            if (!table)
                failAt(key.source(), "[", name, "] must be a table, got ", typeName(node));
            if (name == "camera") parseCamera(*table, scene.camera);
            if (name == "volume") parseVolume(*table, key.source(), scene.volume);
            if (name == "reconstruction") parseReconstruction(*table, scene.reconstruction);
            if (name == "transfer") parseTransfer(*table, scene.transfer);
            if (name == "integration") parseIntegration(*table, scene.integration);
            if (name == "lighting") parseLighting(*table, scene.lighting);
        }
        if (scene.reconstruction.method == Method::TetLinear &&
            scene.volume.source != VolumeSource::Mesh && scene.volume.source != VolumeSource::Plot3d)
            fail(m_file.string(), ": [reconstruction] method = \"tet_linear\" interpolates in the "
                 "tets of a mesh and needs [volume] source = \"mesh\" or \"plot3d\"");
        const bool irregular = scene.volume.source == VolumeSource::Mesh ||
                               scene.volume.source == VolumeSource::Plot3d;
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
    /// is taken as a string) on top of the file's tables.
    static void applyOverride(toml::table& root, const std::string& text) {
        const size_t eq = text.find('=');
        const size_t dot = text.find('.');
        if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
            eq == dot + 1)
            fail("--set ", text, ": expected TABLE.KEY=VALUE, for example --set integration.step=0.5");
        const std::string table = text.substr(0, dot);
        const std::string key = text.substr(dot + 1, eq - dot - 1);
        const std::string value = text.substr(eq + 1);
        const std::string source = "--set " + text;
        if (table != "camera" && table != "volume" && table != "reconstruction" &&
            table != "transfer" && table != "integration" && table != "lighting")
            fail(source, ": unknown table [", table,
                 "] (known tables: camera, volume, reconstruction, transfer, integration, "
                 "lighting)");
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
    [[noreturn]] void unknownKey(const toml::key& key, std::string_view table,
                                 std::string_view known) const {
        failAt(key.source(), "unknown key '", key.str(), "' in [", table, "] (known keys: ", known,
               ")");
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

    /// An integer in [lo, hi].
    int64_t integerIn(const toml::node& node, const std::string& what, int64_t lo,
                      int64_t hi) const {
        const int64_t v = integer(node, what);
        if (v < lo || v > hi) failAt(node, what, " = ", v, " must be in [", lo, ", ", hi, "]");
        return v;
    }

    /// A number >= 0.
    double nonNegative(const toml::node& node, const std::string& what) const {
        const double v = number(node, what);
        if (v < 0.0) failAt(node, what, " = ", v, " must be >= 0");
        return v;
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
                  std::initializer_list<std::string_view> options) const {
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

    template <size_t N>
    std::array<double, N> numbers(const toml::node& node, const std::string& what) const {
        const toml::array& a = arrayOf(node, what, N, "numbers");
        std::array<double, N> v{};
        for (size_t i = 0; i < N; ++i) v[i] = number(a[i], cat(what, "[", i, "]"));
        return v;
    }
    dvec3 vector3(const toml::node& node, const std::string& what) const {
        const auto v = numbers<3>(node, what);
        return {v[0], v[1], v[2]};
    }

    void parseCamera(const toml::table& table, CameraParams& camera) const {
        const toml::node* upNode = nullptr;
        const toml::node* targetNode = nullptr;
        for (auto&& [key, node] : table) {
            const std::string_view name = key.str();
            const std::string what = cat("[camera] ", name);
            if (name == "eye") {
                camera.eye = vector3(node, what);
            } else if (name == "target") {
                camera.target = vector3(node, what);
                targetNode = &node;
            } else if (name == "up") {
                camera.up = vector3(node, what);
                upNode = &node;
                if (camera.up == dvec3(0.0))
                    failAt(node, what, " = ", formatVec(camera.up), " must not be zero");
            } else if (name == "fov") {
                camera.fov = number(node, what);
                if (!(camera.fov > 0.0 && camera.fov < 180.0))
                    failAt(node, what, " = ", camera.fov, " must be in (0, 180) degrees");
            } else if (name == "width") {
                camera.width = uint32_t(integerIn(node, what, 1, kMaxImageSize));
            } else if (name == "height") {
                camera.height = uint32_t(integerIn(node, what, 1, kMaxImageSize));
            } else {
                unknownKey(key, "camera", "eye, target, up, fov, width, height");
            }
        }
        if (camera.eye && camera.target) {
            const dvec3 forward = *camera.target - *camera.eye;
            if (forward == dvec3(0.0))
                failAt(*targetNode, "[camera] eye and target must differ (both are ",
                       formatVec(*camera.eye), ")");
            if (glm::length(glm::cross(glm::normalize(forward), glm::normalize(camera.up))) < 1e-6)
                failAt(upNode ? *upNode : *targetNode, "[camera] up = ", formatVec(camera.up),
                       " is parallel to the view direction target - eye = ", formatVec(forward),
                       "; choose another up");
        }
    }

    void parseVolume(const toml::table& table, const toml::source_region& tableKey,
                     VolumeParams& volume) const {
        const toml::node* rawOnly = nullptr;  // first raw-only key, to reject it for other sources
        std::string_view rawOnlyName;
        bool haveFile = false;
        const toml::node* fileNode = nullptr;
        const toml::node* solutionNode = nullptr;
        for (auto&& [key, node] : table) {
            const std::string_view name = key.str();
            const std::string what = cat("[volume] ", name);
            if (name == "dtype" || name == "byte_order" || name == "header_bytes") {
                if (!rawOnly) {
                    rawOnly = &node;
                    rawOnlyName = name;
                }
            }
            if (name == "source") {
                volume.source =
                    VolumeSource(choice(node, what, {"marschner_lobb", "raw", "mesh", "plot3d"}));
            } else if (name == "array") {
                volume.array = string(node, what);
            } else if (name == "dims") {
                const toml::array& a = arrayOf(node, what, 3, "integers");
                for (size_t i = 0; i < 3; ++i) {
                    const std::string element = cat(what, "[", i, "]");
                    const int64_t d = integer(a[i], element);
                    if (d < 2)
                        failAt(a[i], element, " = ", d,
                               " must be >= 2: a grid needs at least two samples per axis");
                    if (d > kMaxDim) failAt(a[i], element, " = ", d, " must be <= ", kMaxDim);
                    volume.dims[int(i)] = uint32_t(d);
                }
            } else if (name == "origin") {
                volume.origin = vector3(node, what);
            } else if (name == "spacing") {
                const toml::array& a = arrayOf(node, what, 3, "numbers");
                for (size_t i = 0; i < 3; ++i) {
                    const std::string element = cat(what, "[", i, "]");
                    const double s = number(a[i], element);
                    if (!(s > 0.0)) failAt(a[i], element, " = ", s, " must be > 0");
                    volume.spacing[int(i)] = s;
                }
            } else if (name == "range") {
                const auto r = numbers<2>(node, what);
                if (!(r[0] < r[1]))
                    failAt(node, what, " = ", formatVec(r.data(), 2),
                           " must be increasing: [lo, hi] with lo < hi");
                volume.range = dvec2(r[0], r[1]);
            } else if (name == "file") {
                const std::string file = string(node, what);
                if (file.empty()) failAt(node, what, " must not be empty");
                volume.file =
                    std::filesystem::absolute(m_file.parent_path() / std::filesystem::path(file))
                        .lexically_normal();
                haveFile = true;
                fileNode = &node;
            } else if (name == "solution") {
                const std::string file = string(node, what);
                if (file.empty()) failAt(node, what, " must not be empty");
                volume.solution =
                    std::filesystem::absolute(m_file.parent_path() / std::filesystem::path(file))
                        .lexically_normal();
                solutionNode = &node;
            } else if (name == "translate") {
                volume.translate = vector3(node, what);
            } else if (name == "dtype") {
                volume.dtype = DType(choice(node, what, {"u8", "u16", "i16", "f32"}));
            } else if (name == "byte_order") {
                volume.bigEndian = choice(node, what, {"little", "big"}) == 1;
            } else if (name == "header_bytes") {
                volume.headerBytes =
                    uint64_t(integerIn(node, what, 0, std::numeric_limits<int64_t>::max()));
            } else {
                unknownKey(key, "volume",
                           "source, dims, origin, spacing, range, file, solution, array, "
                           "translate, dtype, byte_order, header_bytes");
            }
        }
        if (volume.source == VolumeSource::Raw && !haveFile)
            failAt(tableKey, "[volume] source = \"raw\" needs file = \"...\" (the raw sample file, "
                             "relative to the scene file's folder)");
        if (volume.source == VolumeSource::Mesh && !haveFile)
            failAt(tableKey, "[volume] source = \"mesh\" needs file = \"...\" (a .vtk, .node, .ele, "
                             ".xyzf or .txt file, relative to the scene file's folder)");
        if (volume.source == VolumeSource::Plot3d && (!haveFile || !solutionNode))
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
    }

    void parseReconstruction(const toml::table& table, ReconstructionParams& rec) const {
        for (auto&& [key, node] : table) {
            const std::string_view name = key.str();
            const std::string what = cat("[reconstruction] ", name);
            if (name == "method") {
                rec.method = Method(
                    choice(node, what, {"mls", "trilinear", "bspline", "analytic", "tet_linear"}));
            } else if (name == "basis") {
                rec.basis = Basis(choice(node, what, {"constant", "linear", "quadratic"}));
            } else if (name == "weight") {
                rec.weight = Weight(choice(node, what, {"wendland", "interpolating"}));
            } else if (name == "support") {
                rec.support = number(node, what);
                rec.supportGiven = true;
                // Small supports are allowed (the stability study sweeps them): they fall back
                // to smaller bases, counted, and vmls warns below the safe minimum of the basis.
                if (!(rec.support > 0.0) || !(rec.support <= 1000.0))
                    failAt(node, what, " = ", rec.support, " must be in (0, 1000]");
            } else if (name == "gradient") {
                rec.gradient = Gradient(choice(node, what, {"approximate", "analytic"}));
            } else if (name == "neighbour_search") {
                rec.neighbourSearch = NeighbourSearch(choice(node, what, {"grid", "octree"}));
            } else if (name == "neighbours") {
                rec.neighbours = uint32_t(integerIn(node, what, 1, 256));
            } else if (name == "pivot") {
                rec.pivot = number(node, what);
                if (!(rec.pivot >= 1e-8 && rec.pivot <= 0.5))
                    failAt(node, what, " = ", rec.pivot, " must be in [1e-8, 0.5]: the relative "
                           "LDL^T pivot below which MLS falls back to a smaller basis");
            } else if (name == "gpu_frame") {
                rec.gpuWorldFrame = choice(node, what, {"centred", "world"}) == 1;
            } else if (name == "support_shape") {
                rec.supportShape = SupportShape(choice(node, what, {"ball", "ellipsoid"}));
            } else if (name == "anisotropy_limit") {
                rec.anisotropyLimit = number(node, what);
                if (!(rec.anisotropyLimit >= 1.0 && rec.anisotropyLimit <= 1e4))
                    failAt(node, what, " = ", rec.anisotropyLimit,
                           " must be in [1, 1e4]: the longest over the shortest semi-axis of an "
                           "ellipsoid (1 gives balls in the one-ring's scale)");
            } else {
                unknownKey(key, "reconstruction",
                           "method, basis, weight, support, neighbours, neighbour_search, "
                           "gradient, support_shape, anisotropy_limit, pivot, gpu_frame");
            }
        }
    }

    /// The tables of an array of tables [[table.key]] (or an array of inline tables).
    std::vector<const toml::table*> tables(const toml::node& node, std::string_view table,
                                           std::string_view key) const {
        const std::string what = cat("[", table, "] ", key);
        const auto* a = node.as_array();
        if (!a)
            failAt(node, what, " must be an array of tables (write each as [[", table, ".", key,
                   "]]), got ", typeName(node));
        std::vector<const toml::table*> result;
        for (size_t i = 0; i < a->size(); ++i) {
            const toml::table* t = (*a)[i].as_table();
            if (!t)
                failAt((*a)[i], what, "[", i, "] must be a table (write each as [[", table, ".",
                       key, "]]), got ", typeName((*a)[i]));
            result.push_back(t);
        }
        return result;
    }

    /// Three numbers, each >= 0.
    dvec3 color(const toml::node& node, const std::string& what) const {
        const toml::array& a = arrayOf(node, what, 3, "numbers [r, g, b]");
        dvec3 c(0.0);
        for (size_t i = 0; i < 3; ++i) c[int(i)] = nonNegative(a[i], cat(what, "[", i, "]"));
        return c;
    }

    /// One [[transfer.iso]]; `value` is required, the rest have IsoPeak's defaults.
    IsoPeak parseIso(const toml::table& table) const {
        IsoPeak iso;
        bool haveValue = false;
        for (auto&& [key, node] : table) {
            const std::string_view name = key.str();
            const std::string what = cat("[[transfer.iso]] ", name);
            if (name == "value") {
                iso.value = number(node, what);
                haveValue = true;
            } else if (name == "color") {
                iso.color = color(node, what);
            } else if (name == "tau") {
                iso.tau = nonNegative(node, what);
            } else if (name == "width") {
                iso.width = number(node, what);
                if (!(iso.width > 0.0))
                    failAt(node, what, " = ", iso.width,
                           " must be > 0 (half-width in scalar units; leave it out for 1% of the "
                           "transfer range)");
            } else {
                unknownKey(key, "[transfer.iso]", "value, color, tau, width");
            }
        }
        if (!haveValue)
            failAt(table, "[[transfer.iso]] needs value = ... (the isovalue, in scalar units)");
        return iso;
    }

    void parseTransfer(const toml::table& table, TransferParams& transfer) const {
        for (auto&& [key, node] : table) {
            const std::string_view name = key.str();
            if (name == "iso") {
                transfer.isos.clear();
                for (const toml::table* t : tables(node, "transfer", "iso"))
                    transfer.isos.push_back(parseIso(*t));
                continue;
            }
            if (name != "points") unknownKey(key, "transfer", "points, iso");
            const std::string what = "[transfer] points";
            const auto* points = node.as_array();
            if (!points)
                failAt(node, what, " must be an array of [s, r, g, b, tau] arrays, got ",
                       typeName(node));
            if (points->empty())
                failAt(node, what,
                       " must not be empty (leave the key out for the default ramp over the range)");
            transfer.points.clear();
            for (size_t i = 0; i < points->size(); ++i) {
                const toml::node& p = (*points)[i];
                const std::string pointWhat = cat(what, "[", i, "]");
                const toml::array& a = arrayOf(p, pointWhat, 5, "numbers [s, r, g, b, tau]");
                std::array<double, 5> v{};
                for (size_t c = 0; c < 5; ++c) v[c] = number(a[c], cat(pointWhat, "[", c, "]"));
                TransferPoint point{v[0], dvec3(v[1], v[2], v[3]), v[4]};
                for (size_t c = 1; c < 4; ++c)
                    if (v[c] < 0.0)
                        failAt(a[c], pointWhat, " colour ", "rgb"[c - 1], " = ", v[c],
                               " must be >= 0");
                if (point.tau < 0.0)
                    failAt(a[4], pointWhat, " tau = ", point.tau, " must be >= 0");
                if (i > 0 && !(point.s > transfer.points.back().s))
                    failAt(a[0], pointWhat, " s = ", point.s, " must be greater than s = ",
                           transfer.points.back().s, " of the previous point (s must be ascending)");
                transfer.points.push_back(point);
            }
        }
    }

    void parseIntegration(const toml::table& table, IntegrationParams& integration) const {
        const toml::node* lMinNode = nullptr;
        const toml::node* lMaxNode = nullptr;
        for (auto&& [key, node] : table) {
            const std::string_view name = key.str();
            const std::string what = cat("[integration] ", name);
            auto positive = [&](double& value, const char* unit) {
                value = number(node, what);
                if (!(value > 0.0)) failAt(node, what, " = ", value, " must be > 0", unit);
            };
            if (name == "scheme") {
                integration.scheme = Scheme(choice(node, what, {"standard", "adaptive", "truth"}));
            } else if (name == "l_min") {
                positive(integration.lMin, " (units of the smallest grid spacing)");
                lMinNode = &node;
            } else if (name == "l_max") {
                positive(integration.lMax, " (units of the smallest grid spacing)");
                lMaxNode = &node;
            } else if (name == "epsilon") {
                positive(integration.epsilon, " (the relative error threshold of Eq. 17)");
            } else if (name == "truth_step") {
                positive(integration.truthStep, " (units of the smallest grid spacing)");
            } else if (name == "extrema") {
                integration.extrema = boolean(node, what);
            } else if (name == "step") {
                integration.step = number(node, what);
                if (!(integration.step > 0.0))
                    failAt(node, what, " = ", integration.step,
                           " must be > 0 (units of the smallest grid spacing)");
            } else if (name == "opacity_cutoff") {
                integration.opacityCutoff = number(node, what);
                if (!(integration.opacityCutoff > 0.0 && integration.opacityCutoff <= 1.0))
                    failAt(node, what, " = ", integration.opacityCutoff, " must be in (0, 1]");
            } else if (name == "table_size") {
                integration.tableSize = uint32_t(integerIn(node, what, 2, kMaxTableSize));
            } else if (name == "table_step") {
                const double step = number(node, what);
                // Below the bound a 512^2 table takes hours; above it, it is no longer a step.
                if (!(step >= kMinTableStep && step <= kMaxTableStep))
                    failAt(node, what, " = ", step, " must be in [", kMinTableStep, ", ",
                           kMaxTableStep, "] (units of the smallest grid spacing: the quadrature "
                           "step of the preintegration tables)");
                integration.tableStep = step;
            } else {
                unknownKey(key, "integration",
                           "scheme, step, opacity_cutoff, table_size, table_step, l_min, l_max, "
                           "epsilon, extrema, truth_step");
            }
        }
        // Cross-key checks name the line of whichever key is given (l_max's when both are).
        const toml::node* at = lMaxNode ? lMaxNode : lMinNode;
        if (at && integration.lMin > integration.lMax)
            failAt(*at, "[integration] l_min = ", integration.lMin, " is greater than l_max = ",
                   integration.lMax, "; the shortest interval must not exceed the longest");
        if (at && integration.lMax / integration.lMin > kMaxAdaptiveRatio)
            failAt(*at, "[integration] l_max / l_min = ", integration.lMax / integration.lMin,
                   " exceeds ", kMaxAdaptiveRatio,
                   " (2^12): the subdivision would need more than 13 levels");
    }

    /// One [[lighting.lights]].
    DirectionalLight parseLight(const toml::table& table) const {
        DirectionalLight light;
        for (auto&& [key, node] : table) {
            const std::string_view name = key.str();
            const std::string what = cat("[[lighting.lights]] ", name);
            if (name == "direction") {
                light.direction = vector3(node, what);
                if (light.direction == dvec3(0.0))
                    failAt(node, what, " = ", formatVec(light.direction),
                           " must not be zero (the direction the light travels)");
            } else if (name == "intensity") {
                light.intensity = nonNegative(node, what);
            } else {
                unknownKey(key, "[lighting.lights]", "direction, intensity");
            }
        }
        return light;
    }

    void parseLighting(const toml::table& table, LightingParams& lighting) const {
        for (auto&& [key, node] : table) {
            const std::string_view name = key.str();
            const std::string what = cat("[lighting] ", name);
            if (name == "enabled") {
                lighting.enabled = boolean(node, what);
            } else if (name == "ambient") {
                lighting.ambient = nonNegative(node, what);
            } else if (name == "diffuse") {
                lighting.diffuse = nonNegative(node, what);
            } else if (name == "specular") {
                lighting.specular = nonNegative(node, what);
            } else if (name == "shininess") {
                lighting.shininess = number(node, what);
                if (!(lighting.shininess > 0.0))
                    failAt(node, what, " = ", lighting.shininess,
                           " must be > 0 (the Blinn-Phong exponent)");
            } else if (name == "headlight") {
                lighting.headlight = boolean(node, what);
            } else if (name == "lights") {
                lighting.lights.clear();
                for (const toml::table* t : tables(node, "lighting", "lights"))
                    lighting.lights.push_back(parseLight(*t));
            } else {
                unknownKey(key, "lighting",
                           "enabled, ambient, diffuse, specular, shininess, headlight, lights");
            }
        }
    }

    std::filesystem::path m_file;
};

}  // namespace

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
