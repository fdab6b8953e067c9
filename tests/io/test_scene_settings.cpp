// The scene-settings tables (base/scene_settings.h): their rows are consistent, scenes/README.md
// documents exactly their keys, the reader built on them gives every message it gave before them
// byte for byte, and sceneSettingsText lists every key.
#include <gtest/gtest.h>

#include <charconv>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "base/scene_settings.h"
#include "core/error.h"
#include "io/scene_file.h"

namespace vmls {
namespace {

/// The section struct of a table or of one of its rows.
template <class X>
struct StructOf;
template <class S>
struct StructOf<SettingsSection<S>> {
    using Type = S;
};
template <class S>
struct StructOf<Setting<S>> {
    using Type = S;
};
template <class X>
using StructOfT = typename StructOf<std::decay_t<X>>::Type;

/// Calls f(section) for all eight sections, the arrays of tables' elements included.
template <class F>
void forEverySection(F&& f) {
    const Scene scene;
    forEachSection(scene, [&](const auto& section, const auto&) { f(section); });
    f(settingsOf<IsoPeak>());
    f(settingsOf<DirectionalLight>());
}

TEST(SceneSettings, RangesAreTheirText) {
    size_t ranges = 0;
    forEverySection([&](const auto& section) {
        for (const auto& s : section.keys) {
            if (!s.range.bounded()) continue;
            ++ranges;
            const std::string text(s.range.text);
            SCOPED_TRACE(cat(section.header, " ", s.key, ": ", text));
            // The bounds as strtod reads them from the text.
            if (text.rfind(">= ", 0) == 0 || text.rfind("> ", 0) == 0) {
                EXPECT_EQ(s.range.lo, std::strtod(text.c_str() + text.find(' ') + 1, nullptr));
                EXPECT_EQ(s.range.loOpen, text[1] != '=');
                EXPECT_EQ(s.range.hi, std::numeric_limits<double>::infinity());
                EXPECT_EQ(s.range.describe(), text);
            } else {
                const size_t comma = text.find(", ");
                EXPECT_EQ(s.range.lo, std::strtod(text.c_str() + 1, nullptr));
                EXPECT_EQ(s.range.hi, std::strtod(text.c_str() + comma + 2, nullptr));
                EXPECT_EQ(s.range.loOpen, text.front() == '(');
                EXPECT_EQ(s.range.hiOpen, text.back() == ')');
                EXPECT_EQ(s.range.describe(), "in " + text);
            }
            EXPECT_LT(s.range.lo, s.range.hi);
        }
    });
    EXPECT_EQ(ranges, 29u);
    constexpr SettingRange open = SettingRange::of("(0, 180)");
    static_assert(!open.contains(0.0) && open.contains(1e-300) && !open.contains(180.0));
    constexpr SettingRange closed = SettingRange::of("[1e-8, 0.5]");
    static_assert(closed.lo == 1e-8 && closed.contains(1e-8) && closed.contains(0.5));
    EXPECT_THROW((void)SettingRange::of("0 < x"), std::invalid_argument);
    EXPECT_THROW((void)SettingRange::of("[1, x]"), std::invalid_argument);
}

/// The member alternatives each type may set.
template <class S, class M>
bool typeFits(SettingType type) {
    using T = SettingType;
    if constexpr (std::is_same_v<M, ChoiceMember<S>>) {
        return type == T::Choice;
    } else {
        using V = typename std::remove_reference_t<decltype(std::declval<S&>().*std::declval<M>())>;
        if constexpr (std::is_same_v<V, double> || std::is_same_v<V, std::optional<double>>)
            return type == T::Number;
        else if constexpr (std::is_same_v<V, uint32_t> || std::is_same_v<V, uint64_t>)
            return type == T::Integer;
        else if constexpr (std::is_same_v<V, bool>)
            return type == T::Boolean;
        else if constexpr (std::is_same_v<V, std::string>)
            return type == T::String;
        else if constexpr (std::is_same_v<V, std::filesystem::path>)
            return type == T::Path;
        else if constexpr (std::is_same_v<V, dvec3> || std::is_same_v<V, std::optional<dvec3>>)
            return type == T::Vector || type == T::Color;
        else if constexpr (std::is_same_v<V, uvec3>)
            return type == T::Dims;
        else if constexpr (std::is_same_v<V, std::optional<dvec2>>)
            return type == T::Interval;
        else if constexpr (std::is_same_v<V, std::vector<TransferPoint>>)
            return type == T::Points;
        else
            return type == T::Tables;
    }
}

TEST(SceneSettings, RowsAreConsistent) {
    size_t keys = 0;
    forEverySection([&](const auto& section) {
        using S = StructOfT<decltype(section)>;
        std::set<std::string_view> seen;
        for (const auto& s : section.keys) {
            ++keys;
            SCOPED_TRACE(cat(section.header, " ", s.key));
            EXPECT_TRUE(seen.insert(s.key).second) << "listed twice";
            EXPECT_EQ(section.find(s.key), &s);
            std::visit(
                [&](const auto& m) {
                    EXPECT_TRUE((typeFits<S, std::decay_t<decltype(m)>>(s.type)));
                },
                s.member);
            // The default (the section struct's own) is a valid value, unless it means "unset".
            const S defaults{};
            if (const auto* m = std::get_if<double S::*>(&s.member); m && s.unset.empty()) {
                EXPECT_TRUE(s.range.contains(defaults.*(*m))) << defaults.*(*m);
            }
            if (const auto* m = std::get_if<uint32_t S::*>(&s.member)) {
                EXPECT_TRUE(s.range.contains(double(defaults.*(*m))));
            }
            if (const auto* c = std::get_if<ChoiceMember<S>>(&s.member)) {
                // Every spelling sets the value its index names, and reads back.
                for (uint32_t i = 0; i < c->names.size(); ++i) {
                    S params{};
                    c->set(params, i);
                    EXPECT_EQ(c->get(params), i) << c->names[i];
                }
                EXPECT_LT(c->get(defaults), c->names.size());
            }
            EXPECT_TRUE(s.range.bounded() || s.note.empty() || s.nonZero || s.required ||
                        s.type == SettingType::Interval)
                << "a note without a range or a constraint";
        }
        EXPECT_EQ(section.find("no such key"), nullptr);
    });
    EXPECT_EQ(keys, 59u);
    EXPECT_EQ(settingsOf<CameraParams>().keyList(), "eye, target, up, fov, width, height");
    EXPECT_EQ(&settingsOf<LightingParams>().of(&LightingParams::shininess),
              settingsOf<LightingParams>().find("shininess"));
    EXPECT_THROW((void)settingsOf<VolumeParams>().of(&VolumeParams::bigEndian), std::logic_error);
    const auto names = sceneSectionNames();
    EXPECT_EQ(std::vector<std::string_view>(names.begin(), names.end()),
              (std::vector<std::string_view>{"camera", "volume", "reconstruction", "transfer",
                                             "integration", "lighting"}));
}

/// Splits a Markdown table row on the '|' that are not escaped.
std::vector<std::string> cells(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    for (size_t i = 1; i < line.size(); ++i) {
        if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
            cell += '|';
            ++i;
        } else if (line[i] == '|') {
            const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
            out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
            cell.clear();
        } else {
            cell += line[i];
        }
    }
    return out;
}

/// The first `...` of a cell, or "".
std::string firstCode(const std::string& cell) {
    const size_t a = cell.find('`');
    const size_t b = a == std::string::npos ? a : cell.find('`', a + 1);
    return b == std::string::npos ? "" : cell.substr(a + 1, b - a - 1);
}

/// A number as the README writes defaults: the shortest exact form, without ".0".
std::string docNumber(double v) {
    char buffer[64];
    return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
}

/// The default of a row as the README's default column writes it ("" when it has none to show).
template <class S>
std::string docDefault(const Setting<S>& s) {
    const S d{};
    return std::visit(
        [&](const auto& m) -> std::string {
            if constexpr (std::is_same_v<std::decay_t<decltype(m)>, ChoiceMember<S>>) {
                return cat("\"", m.names[m.get(d)], "\"");
            } else {
                const auto& v = d.*m;
                using V = std::decay_t<decltype(v)>;
                if constexpr (std::is_same_v<V, double>) return docNumber(v);
                else if constexpr (std::is_same_v<V, uint32_t> || std::is_same_v<V, uint64_t>)
                    return cat(v);
                else if constexpr (std::is_same_v<V, bool>) return v ? "true" : "false";
                else if constexpr (std::is_same_v<V, dvec3>)
                    return cat("[", docNumber(v.x), ", ", docNumber(v.y), ", ", docNumber(v.z),
                               "]");
                else if constexpr (std::is_same_v<V, uvec3>)
                    return cat("[", v.x, ", ", v.y, ", ", v.z, "]");
                else return "";
            }
        },
        s.member);
}

struct DocRow {
    std::string type, byDefault, text;
};

TEST(SceneSettings, ReadmeDocumentsEveryKey) {
    // scenes/README.md: a "## `[camera]`" or "### `[[transfer.iso]]`" heading, or a line
    // "Each `[[lighting.lights]]` table ...", starts a section; its table rows start "| `key` |".
    std::ifstream in(VMLS_SOURCE_DIR "/scenes/README.md");
    ASSERT_TRUE(in) << "cannot read scenes/README.md";
    std::map<std::string, std::map<std::string, DocRow>> readme;
    std::string section, line;
    while (std::getline(in, line)) {
        if (line.rfind("#", 0) == 0) {
            const size_t a = line.find("`["), b = line.find("]`");
            section = a != std::string::npos && b != std::string::npos && a < 4 + line.find(' ')
                          ? line.substr(a + 1, b - a)
                          : "";
            section.erase(0, section.find_first_not_of('['));
            section.erase(section.find_last_not_of(']') + 1);
        } else if (line.rfind("Each `[[", 0) == 0) {
            section = line.substr(8, line.find("]]") - 8);
        } else if (line.rfind("| `", 0) == 0) {
            const std::vector<std::string> c = cells(line);
            ASSERT_GE(c.size(), 4u) << line;
            ASSERT_FALSE(section.empty()) << "a key outside a section: " << line;
            readme[section][firstCode(c[0])] = {c[1], c[2], line};
        }
    }
    size_t checked = 0;
    std::set<std::string> sections;
    forEverySection([&](const auto& table) {
        const std::string name(table.name);
        sections.insert(name);
        ASSERT_TRUE(readme.count(name)) << "scenes/README.md has no section " << table.header;
        const auto& doc = readme[name];
        for (const auto& s : table.keys) {
            SCOPED_TRACE(cat(table.header, " ", s.key));
            const auto row = doc.find(std::string(s.key));
            if (row == doc.end()) {
                ADD_FAILURE() << "scenes/README.md does not document " << table.header << " "
                              << s.key;
                continue;
            }
            ++checked;
            EXPECT_EQ(row->second.type, settingTypeName(s.type)) << row->second.text;
            // A default the struct holds is the README's (the first `...` of its column).
            const std::string byDefault = docDefault(s);
            if (s.unset.empty() && !s.required && !byDefault.empty()) {
                EXPECT_EQ(firstCode(row->second.byDefault), byDefault) << row->second.text;
            }
            if (const auto* c = std::get_if<ChoiceMember<StructOfT<decltype(s)>>>(&s.member)) {
                for (std::string_view name : c->names) {
                    EXPECT_NE(row->second.text.find(cat("\"", name, "\"")), std::string::npos)
                        << "the spelling \"" << name << "\" is not documented";
                }
            }
        }
        for (const auto& [key, row] : doc)
            EXPECT_TRUE(table.find(key)) << "scenes/README.md documents " << table.header << " "
                                         << key << ", which the reader does not know";
    });
    for (const auto& [name, rows] : readme)
        EXPECT_TRUE(sections.count(name))
            << "scenes/README.md documents a section [" << name << "]";
    EXPECT_EQ(checked, 59u);
}

struct MessageCase {
    const char* text;
    std::vector<std::string> overrides;
    const char* message;
};

// Every message of the reader as it read before the tables (generated with that reader).
TEST(SceneErrors, MessagesAsBeforeTheTables) {
    const std::vector<MessageCase> cases = {
        {"[camera]\nfov = = 3\n", {},
         "scenes/x.toml:2: TOML syntax error: Error while parsing value: could not determine value type (column 7)"},
        {"[cmaera]\nfov = 3\n", {},
         "scenes/x.toml:1: unknown table [cmaera] (known tables: [camera], [volume], [reconstruction], [transfer], [integration], [lighting])"},
        {"fov = 3\n", {},
         "scenes/x.toml:1: unknown key 'fov' at top level (every key belongs to one of the tables [camera], [volume], [reconstruction], [transfer], [integration], [lighting])"},
        {"camera = 3\n", {},
         "scenes/x.toml:1: [camera] must be a table, got integer"},
        {"lighting = [1]\n", {},
         "scenes/x.toml:1: [lighting] must be a table, got array"},
        {"[camera]\nfvo = 30\n", {},
         "scenes/x.toml:2: unknown key 'fvo' in [camera] (known keys: eye, target, up, fov, width, height)"},
        {"[volume]\ndim = 3\n", {},
         "scenes/x.toml:2: unknown key 'dim' in [volume] (known keys: source, dims, origin, spacing, range, file, solution, array, block, translate, dtype, byte_order, header_bytes)"},
        {"[reconstruction]\nsuport = 2\n", {},
         "scenes/x.toml:2: unknown key 'suport' in [reconstruction] (known keys: method, basis, weight, support, neighbours, neighbour_search, gradient, support_shape, anisotropy_limit, octree_subcells, pivot, gpu_frame)"},
        {"[transfer]\npoint = 1\n", {},
         "scenes/x.toml:2: unknown key 'point' in [transfer] (known keys: points, iso)"},
        {"[integration]\nstpe = 1\n", {},
         "scenes/x.toml:2: unknown key 'stpe' in [integration] (known keys: scheme, target_rmse, step, opacity_cutoff, table_size, table_step, l_min, l_max, epsilon, extrema, subdivision, truth_step, skip_empty)"},
        {"[lighting]\nshine = 3\n", {},
         "scenes/x.toml:2: unknown key 'shine' in [lighting] (known keys: enabled, ambient, diffuse, specular, shininess, headlight, lights)"},
        {"[[transfer.iso]]\nvalue = 1\nwidht = 0.1\n", {},
         "scenes/x.toml:3: unknown key 'widht' in [[transfer.iso]] (known keys: value, color, tau, width)"},
        {"[[lighting.lights]]\ncolor = [1, 1, 1]\n", {},
         "scenes/x.toml:2: unknown key 'color' in [[lighting.lights]] (known keys: direction, intensity)"},
        {"[lighting.spot]\nintensity = 1\n", {},
         "scenes/x.toml:1: unknown key 'spot' in [lighting] (known keys: enabled, ambient, diffuse, specular, shininess, headlight, lights)"},
        {"[camera]\neye = 3\n", {},
         "scenes/x.toml:2: [camera] eye must be an array of 3 numbers, got integer"},
        {"[camera]\neye = [1, 2]\n", {},
         "scenes/x.toml:2: [camera] eye must be an array of 3 numbers, got 2 elements"},
        {"[camera]\neye = [1]\n", {},
         "scenes/x.toml:2: [camera] eye must be an array of 3 numbers, got 1 element"},
        {"[camera]\neye = [1, \"a\", 2]\n", {},
         "scenes/x.toml:2: [camera] eye[1] must be a number, got string"},
        {"[camera]\neye = [inf, 0, 0]\n", {},
         "scenes/x.toml:2: [camera] eye[0] = inf must be finite"},
        {"[camera]\ntarget = [1, 2, 3, 4]\n", {},
         "scenes/x.toml:2: [camera] target must be an array of 3 numbers, got 4 elements"},
        {"[camera]\nup = [0, 0, 0]\n", {},
         "scenes/x.toml:2: [camera] up = [0, 0, 0] must not be zero"},
        {"[camera]\nup = [0, 1]\n", {},
         "scenes/x.toml:2: [camera] up must be an array of 3 numbers, got 2 elements"},
        {"[camera]\nfov = \"30\"\n", {},
         "scenes/x.toml:2: [camera] fov must be a number, got string"},
        {"[camera]\nfov = nan\n", {},
         "scenes/x.toml:2: [camera] fov = nan must be finite"},
        {"[camera]\nfov = -5\n", {},
         "scenes/x.toml:2: [camera] fov = -5 must be in (0, 180) degrees"},
        {"[camera]\nfov = 180\n", {},
         "scenes/x.toml:2: [camera] fov = 180 must be in (0, 180) degrees"},
        {"[camera]\nfov = 0.5e-3\nwidth = 0\n", {},
         "scenes/x.toml:3: [camera] width = 0 must be in [1, 16384]"},
        {"[camera]\nwidth = 64.0\n", {},
         "scenes/x.toml:2: [camera] width must be an integer, got float"},
        {"[camera]\nwidth = 0\n", {},
         "scenes/x.toml:2: [camera] width = 0 must be in [1, 16384]"},
        {"[camera]\nheight = 16385\n", {},
         "scenes/x.toml:2: [camera] height = 16385 must be in [1, 16384]"},
        {"[camera]\nheight = true\n", {},
         "scenes/x.toml:2: [camera] height must be an integer, got boolean"},
        {"[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]\n", {},
         "scenes/x.toml:3: [camera] eye and target must differ (both are [1, 2, 3])"},
        {"[camera]\nup = [0, 0, 2]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\n", {},
         "scenes/x.toml:2: [camera] up = [0, 0, 2] is parallel to the view direction target - eye = [0, 0, -5]; choose another up"},
        {"[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\n", {},
         "scenes/x.toml:3: [camera] up = [0, 0, 1] is parallel to the view direction target - eye = [0, 0, -5]; choose another up"},
        {"[camera]\nup = [0.5, 0, 0]\neye = [1, 0, 0]\ntarget = [0, 0, 0]\nfov = 20\n", {},
         "scenes/x.toml:2: [camera] up = [0.5, 0, 0] is parallel to the view direction target - eye = [-1, 0, 0]; choose another up"},
        {"[volume]\nsource = 1\n", {},
         "scenes/x.toml:2: [volume] source must be a string, got integer"},
        {"[volume]\nsource = \"nrrd\"\n", {},
         "scenes/x.toml:2: [volume] source = \"nrrd\" must be one of \"marschner_lobb\", \"raw\", \"mesh\", \"plot3d\", \"memory\""},
        {"[volume]\narray = 3\n", {},
         "scenes/x.toml:2: [volume] array must be a string, got integer"},
        {"[volume]\ndims = 3\n", {},
         "scenes/x.toml:2: [volume] dims must be an array of 3 integers, got integer"},
        {"[volume]\ndims = [2, 2]\n", {},
         "scenes/x.toml:2: [volume] dims must be an array of 3 integers, got 2 elements"},
        {"[volume]\ndims = [2, 2.5, 2]\n", {},
         "scenes/x.toml:2: [volume] dims[1] must be an integer, got float"},
        {"[volume]\ndims = [41, 0, 41]\n", {},
         "scenes/x.toml:2: [volume] dims[1] = 0 must be >= 2: a grid needs at least two samples per axis"},
        {"[volume]\ndims = [1, 2, 2]\n", {},
         "scenes/x.toml:2: [volume] dims[0] = 1 must be >= 2: a grid needs at least two samples per axis"},
        {"[volume]\ndims = [2, 2, -3]\n", {},
         "scenes/x.toml:2: [volume] dims[2] = -3 must be >= 2: a grid needs at least two samples per axis"},
        {"[volume]\ndims = [2, 70000, 2]\n", {},
         "scenes/x.toml:2: [volume] dims[1] = 70000 must be <= 65536"},
        {"[volume]\norigin = [0, -inf, 0]\n", {},
         "scenes/x.toml:2: [volume] origin[1] = -inf must be finite"},
        {"[volume]\norigin = \"x\"\n", {},
         "scenes/x.toml:2: [volume] origin must be an array of 3 numbers, got string"},
        {"[volume]\nspacing = [1, 0, 1]\n", {},
         "scenes/x.toml:2: [volume] spacing[1] = 0 must be > 0"},
        {"[volume]\nspacing = [1, 1, -1]\n", {},
         "scenes/x.toml:2: [volume] spacing[2] = -1 must be > 0"},
        {"[volume]\nspacing = [1, 1]\n", {},
         "scenes/x.toml:2: [volume] spacing must be an array of 3 numbers, got 2 elements"},
        {"[volume]\nspacing = [1, nan, 1]\n", {},
         "scenes/x.toml:2: [volume] spacing[1] = nan must be finite"},
        {"[volume]\nspacing = [1, \"a\", 1]\n", {},
         "scenes/x.toml:2: [volume] spacing[1] must be a number, got string"},
        {"[volume]\nrange = [1, 0]\n", {},
         "scenes/x.toml:2: [volume] range = [1, 0] must be increasing: [lo, hi] with lo < hi"},
        {"[volume]\nrange = [1, 1]\n", {},
         "scenes/x.toml:2: [volume] range = [1, 1] must be increasing: [lo, hi] with lo < hi"},
        {"[volume]\nrange = [0, 1, 2]\n", {},
         "scenes/x.toml:2: [volume] range must be an array of 2 numbers, got 3 elements"},
        {"[volume]\nrange = [0, nan]\n", {},
         "scenes/x.toml:2: [volume] range[1] = nan must be finite"},
        {"[volume]\nrange = 5\n", {},
         "scenes/x.toml:2: [volume] range must be an array of 2 numbers, got integer"},
        {"[volume]\nsource = \"raw\"\nfile = \"\"\n", {},
         "scenes/x.toml:3: [volume] file must not be empty"},
        {"[volume]\nsource = \"raw\"\nfile = 3\n", {},
         "scenes/x.toml:3: [volume] file must be a string, got integer"},
        {"[volume]\nsource = \"plot3d\"\nfile = \"a\"\nsolution = \"\"\n", {},
         "scenes/x.toml:4: [volume] solution must not be empty"},
        {"[volume]\nsolution = [1]\n", {},
         "scenes/x.toml:2: [volume] solution must be a string, got array"},
        {"[volume]\ntranslate = [1, 2]\n", {},
         "scenes/x.toml:2: [volume] translate must be an array of 3 numbers, got 2 elements"},
        {"[volume]\nsource = \"raw\"\nfile = \"a\"\ndtype = \"u32\"\n", {},
         "scenes/x.toml:4: [volume] dtype = \"u32\" must be one of \"u8\", \"u16\", \"i16\", \"f32\""},
        {"[volume]\nsource = \"raw\"\nfile = \"a\"\ndtype = 8\n", {},
         "scenes/x.toml:4: [volume] dtype must be a string, got integer"},
        {"[volume]\nsource = \"raw\"\nfile = \"a\"\nbyte_order = \"middle\"\n", {},
         "scenes/x.toml:4: [volume] byte_order = \"middle\" must be one of \"little\", \"big\""},
        {"[volume]\nsource = \"raw\"\nfile = \"a\"\nbyte_order = true\n", {},
         "scenes/x.toml:4: [volume] byte_order must be a string, got boolean"},
        {"[volume]\nsource = \"raw\"\nfile = \"a\"\nheader_bytes = -1\n", {},
         "scenes/x.toml:4: [volume] header_bytes = -1 must be in [0, 9223372036854775807]"},
        {"[volume]\nsource = \"raw\"\nfile = \"a\"\nheader_bytes = 1.5\n", {},
         "scenes/x.toml:4: [volume] header_bytes must be an integer, got float"},
        {"\n[volume]\nsource = \"raw\"\n", {},
         "scenes/x.toml:2: [volume] source = \"raw\" needs file = \"...\" (the raw sample file, relative to the scene file's folder)"},
        {"[volume]\nsource = \"mesh\"\n", {},
         "scenes/x.toml:1: [volume] source = \"mesh\" needs file = \"...\" (one of vtk, vti, vts, vtr, vtu, vtp, nrrd, nhdr, node, ele, xyzf, txt, raw, relative to the scene file's folder)"},
        {"[volume]\nsource = \"plot3d\"\nfile = \"g.xyz\"\n", {},
         "scenes/x.toml:1: [volume] source = \"plot3d\" needs file = \"...\" (the xyz grid) and solution = \"...\" (the q file), relative to the scene file's folder"},
        {"[volume]\nsource = \"plot3d\"\nsolution = \"g.q\"\n", {},
         "scenes/x.toml:1: [volume] source = \"plot3d\" needs file = \"...\" (the xyz grid) and solution = \"...\" (the q file), relative to the scene file's folder"},
        {"[volume]\nsource = \"raw\"\nfile = \"a\"\nsolution = \"q\"\n", {},
         "scenes/x.toml:4: [volume] solution (a PLOT3D q file) is only used with source = \"plot3d\""},
        {"[volume]\nsource = \"marschner_lobb\"\nfile = \"a.raw\"\n", {},
         "scenes/x.toml:3: [volume] file is only used with source = \"raw\", \"mesh\" or \"plot3d\""},
        {"[volume]\nfile = \"a.foo\"\n", {},
         "scenes/x.toml:2: [volume] file = \"a.foo\": the extension does not tell the format (vmls knows vtk, vti, vts, vtr, vtu, vtp, nrrd, nhdr, node, ele, xyzf, txt, raw); name it with source = \"raw\" (and dims and dtype), \"mesh\" or \"plot3d\" (and solution)"},
        {"[volume]\ndtype = \"u8\"\n", {},
         "scenes/x.toml:2: [volume] dtype is only used with source = \"raw\", but source is \"marschner_lobb\""},
        {"[volume]\nsource = \"mesh\"\nfile = \"m.vtk\"\nheader_bytes = 4\nbyte_order = \"big\"\n", {},
         "scenes/x.toml:5: [volume] byte_order is only used with source = \"raw\", but source is \"mesh\""},
        {"[volume]\nsource = \"plot3d\"\nfile = \"g\"\nsolution = \"q\"\nbyte_order = \"big\"\n", {},
         "scenes/x.toml:5: [volume] byte_order is only used with source = \"raw\", but source is \"plot3d\""},
        {"[volume]\nsource = \"raw\"\n", {"volume.file=\"\""},
         "--set volume.file=\"\": [volume] file must not be empty"},
        {"[reconstruction]\nmethod = \"rbf\"\n", {},
         "scenes/x.toml:2: [reconstruction] method = \"rbf\" must be one of \"mls\", \"trilinear\", \"bspline\", \"analytic\", \"tet_linear\""},
        {"[reconstruction]\nbasis = \"cubic\"\n", {},
         "scenes/x.toml:2: [reconstruction] basis = \"cubic\" must be one of \"constant\", \"linear\", \"quadratic\""},
        {"[reconstruction]\nweight = \"gaussian\"\n", {},
         "scenes/x.toml:2: [reconstruction] weight = \"gaussian\" must be one of \"wendland\", \"interpolating\""},
        {"[reconstruction]\nsupport = 0\n", {},
         "scenes/x.toml:2: [reconstruction] support = 0 must be in (0, 1000]"},
        {"[reconstruction]\nsupport = -1\n", {},
         "scenes/x.toml:2: [reconstruction] support = -1 must be in (0, 1000]"},
        {"[reconstruction]\nsupport = 1000.5\n", {},
         "scenes/x.toml:2: [reconstruction] support = 1000.5 must be in (0, 1000]"},
        {"[reconstruction]\nsupport = inf\n", {},
         "scenes/x.toml:2: [reconstruction] support = inf must be finite"},
        {"[reconstruction]\nsupport = \"big\"\n", {},
         "scenes/x.toml:2: [reconstruction] support must be a number, got string"},
        {"[reconstruction]\ngradient = \"exact\"\n", {},
         "scenes/x.toml:2: [reconstruction] gradient = \"exact\" must be one of \"approximate\", \"analytic\""},
        {"[reconstruction]\ngradient = 1\n", {},
         "scenes/x.toml:2: [reconstruction] gradient must be a string, got integer"},
        {"[reconstruction]\nneighbour_search = \"kd\"\n", {},
         "scenes/x.toml:2: [reconstruction] neighbour_search = \"kd\" must be one of \"grid\", \"octree\""},
        {"[reconstruction]\nneighbours = 0\n", {},
         "scenes/x.toml:2: [reconstruction] neighbours = 0 must be in [1, 256]"},
        {"[reconstruction]\nneighbours = 257\n", {},
         "scenes/x.toml:2: [reconstruction] neighbours = 257 must be in [1, 256]"},
        {"[reconstruction]\nneighbours = 2.0\n", {},
         "scenes/x.toml:2: [reconstruction] neighbours must be an integer, got float"},
        {"[reconstruction]\npivot = 0\n", {},
         "scenes/x.toml:2: [reconstruction] pivot = 0 must be in [1e-8, 0.5]: the relative LDL^T pivot below which MLS falls back to a smaller basis"},
        {"[reconstruction]\npivot = 0.6\n", {},
         "scenes/x.toml:2: [reconstruction] pivot = 0.6 must be in [1e-8, 0.5]: the relative LDL^T pivot below which MLS falls back to a smaller basis"},
        {"[reconstruction]\ngpu_frame = \"local\"\n", {},
         "scenes/x.toml:2: [reconstruction] gpu_frame = \"local\" must be one of \"centred\", \"world\""},
        {"[reconstruction]\ngpu_frame = false\n", {},
         "scenes/x.toml:2: [reconstruction] gpu_frame must be a string, got boolean"},
        {"[reconstruction]\nsupport_shape = \"box\"\n", {},
         "scenes/x.toml:2: [reconstruction] support_shape = \"box\" must be one of \"ball\", \"ellipsoid\""},
        {"[reconstruction]\nanisotropy_limit = 0.5\n", {},
         "scenes/x.toml:2: [reconstruction] anisotropy_limit = 0.5 must be in [1, 1e4]: the longest over the shortest semi-axis of an ellipsoid (1 gives balls in the one-ring's scale)"},
        {"[reconstruction]\nanisotropy_limit = 20000\n", {},
         "scenes/x.toml:2: [reconstruction] anisotropy_limit = 20000 must be in [1, 1e4]: the longest over the shortest semi-axis of an ellipsoid (1 gives balls in the one-ring's scale)"},
        {"[reconstruction]\nmethod = \"tet_linear\"\n", {},
         "scenes/x.toml: [reconstruction] method = \"tet_linear\" interpolates in the tets of a mesh and needs [volume] source = \"mesh\" or \"plot3d\""},
        {"[reconstruction]\nsupport_shape = \"ellipsoid\"\n", {},
         "scenes/x.toml: [reconstruction] support_shape = \"ellipsoid\" fits each sample's ellipsoid to its mesh or grid neighbours and needs [volume] source = \"mesh\" or \"plot3d\"; a regular grid's supports are per axis already"},
        {"[reconstruction]\nmethod = \"analytic\"\n[volume]\ntranslate = [1, 0, 0]\n", {},
         "scenes/x.toml: [volume] translate moves the samples, but method = \"analytic\" evaluates the Marschner-Lobb function at world positions; translate the camera instead"},
        {"[reconstruction]\nmethod = \"analytic\"\n[volume]\nsource = \"raw\"\nfile = \"a\"\n", {},
         "scenes/x.toml: [reconstruction] method = \"analytic\" evaluates the Marschner-Lobb function itself and needs [volume] source = \"marschner_lobb\""},
        {"[reconstruction]\nmethod = \"tet_linear\"\nsupport_shape = \"ellipsoid\"\n", {},
         "scenes/x.toml: [reconstruction] method = \"tet_linear\" interpolates in the tets of a mesh and needs [volume] source = \"mesh\" or \"plot3d\""},
        {"[transfer]\npoints = 3\n", {},
         "scenes/x.toml:2: [transfer] points must be an array of [s, r, g, b, tau] arrays, got integer"},
        {"[transfer]\npoints = []\n", {},
         "scenes/x.toml:2: [transfer] points must not be empty (leave the key out for the default ramp over the range)"},
        {"[transfer]\npoints = [[0, 1, 1, 1, 0],\n  [1, 1, 1, 1]]\n", {},
         "scenes/x.toml:3: [transfer] points[1] must be an array of 5 numbers [s, r, g, b, tau], got 4 elements"},
        {"[transfer]\npoints = [3]\n", {},
         "scenes/x.toml:2: [transfer] points[0] must be an array of 5 numbers [s, r, g, b, tau], got integer"},
        {"[transfer]\npoints = [[0, 1, 1, 1, 1, 2]]\n", {},
         "scenes/x.toml:2: [transfer] points[0] must be an array of 5 numbers [s, r, g, b, tau], got 6 elements"},
        {"[transfer]\npoints = [[0, 1, 1, 1, -1]]\n", {},
         "scenes/x.toml:2: [transfer] points[0] tau = -1 must be >= 0"},
        {"[transfer]\npoints = [\n[0.5, 1, 1, 1, 1],\n[0.2, 1, 1, 1, 1]]\n", {},
         "scenes/x.toml:4: [transfer] points[1] s = 0.2 must be greater than s = 0.5 of the previous point (s must be ascending)"},
        {"[transfer]\npoints = [[0, 1, 1, 1, 1], [0, 1, 1, 1, 1]]\n", {},
         "scenes/x.toml:2: [transfer] points[1] s = 0 must be greater than s = 0 of the previous point (s must be ascending)"},
        {"[transfer]\npoints = [[0, 1, -1, 1, 1]]\n", {},
         "scenes/x.toml:2: [transfer] points[0] colour g = -1 must be >= 0"},
        {"[transfer]\npoints = [[0, 1, 1, -2, 1]]\n", {},
         "scenes/x.toml:2: [transfer] points[0] colour b = -2 must be >= 0"},
        {"[transfer]\npoints = [[0, -1, 1, 1, 1]]\n", {},
         "scenes/x.toml:2: [transfer] points[0] colour r = -1 must be >= 0"},
        {"[transfer]\npoints = [[0, 1, 1, 1, nan]]\n", {},
         "scenes/x.toml:2: [transfer] points[0][4] = nan must be finite"},
        {"[transfer]\npoints = [[0, \"r\", 1, 1, 1]]\n", {},
         "scenes/x.toml:2: [transfer] points[0][1] must be a number, got string"},
        {"[transfer]\n[[transfer.iso]]\nvalue = 1\n[[transfer.iso]]\ntau = 2\n", {},
         "scenes/x.toml:4: [[transfer.iso]] needs value = ... (the isovalue, in scalar units)"},
        {"[[transfer.iso]]\nvalue = 1\ntau = -2\n", {},
         "scenes/x.toml:3: [[transfer.iso]] tau = -2 must be >= 0"},
        {"[[transfer.iso]]\nvalue = 1\ncolor = [1, -1, 0]\n", {},
         "scenes/x.toml:3: [[transfer.iso]] color[1] = -1 must be >= 0"},
        {"[[transfer.iso]]\nvalue = 1\ncolor = [1, 1]\n", {},
         "scenes/x.toml:3: [[transfer.iso]] color must be an array of 3 numbers [r, g, b], got 2 elements"},
        {"[[transfer.iso]]\nvalue = 1\ncolor = 1\n", {},
         "scenes/x.toml:3: [[transfer.iso]] color must be an array of 3 numbers [r, g, b], got integer"},
        {"[[transfer.iso]]\nvalue = 1\nwidth = 0\n", {},
         "scenes/x.toml:3: [[transfer.iso]] width = 0 must be > 0 (half-width in scalar units; leave it out for 1% of the transfer range)"},
        {"[[transfer.iso]]\nvalue = 1\nwidth = -1\n", {},
         "scenes/x.toml:3: [[transfer.iso]] width = -1 must be > 0 (half-width in scalar units; leave it out for 1% of the transfer range)"},
        {"[[transfer.iso]]\nvalue = \"high\"\n", {},
         "scenes/x.toml:2: [[transfer.iso]] value must be a number, got string"},
        {"[transfer]\niso = 3\n", {},
         "scenes/x.toml:2: [transfer] iso must be an array of tables (write each as [[transfer.iso]]), got integer"},
        {"[transfer]\niso = [1]\n", {},
         "scenes/x.toml:2: [transfer] iso[0] must be a table (write each as [[transfer.iso]]), got integer"},
        {"[transfer]\niso = [{ value = 1 }, 2]\n", {},
         "scenes/x.toml:2: [transfer] iso[1] must be a table (write each as [[transfer.iso]]), got integer"},
        {"[integration]\nscheme = \"preintegrated\"\n", {},
         "scenes/x.toml:2: [integration] scheme = \"preintegrated\" must be one of \"standard\", \"adaptive\", \"truth\", \"auto\""},
        {"[integration]\nscheme = 2\n", {},
         "scenes/x.toml:2: [integration] scheme must be a string, got integer"},
        {"[integration]\nstep = 0\n", {},
         "scenes/x.toml:2: [integration] step = 0 must be > 0 (units of the smallest grid spacing)"},
        {"[integration]\nstep = true\n", {},
         "scenes/x.toml:2: [integration] step must be a number, got boolean"},
        {"[integration]\nstep = inf\n", {},
         "scenes/x.toml:2: [integration] step = inf must be finite"},
        {"[integration]\ntarget_rmse = 0\n", {},
         "scenes/x.toml:2: [integration] target_rmse = 0 must be in (0, 1] (scheme = \"auto\": the RMSE over premultiplied RGB against the truth to meet)"},
        {"[integration]\ntarget_rmse = -0.01\n", {},
         "scenes/x.toml:2: [integration] target_rmse = -0.01 must be in (0, 1] (scheme = \"auto\": the RMSE over premultiplied RGB against the truth to meet)"},
        {"[integration]\ntarget_rmse = nan\n", {},
         "scenes/x.toml:2: [integration] target_rmse = nan must be finite"},
        {"[integration]\nopacity_cutoff = 0\n", {},
         "scenes/x.toml:2: [integration] opacity_cutoff = 0 must be in (0, 1]"},
        {"[integration]\nopacity_cutoff = 1.5\n", {},
         "scenes/x.toml:2: [integration] opacity_cutoff = 1.5 must be in (0, 1]"},
        {"[integration]\ntable_size = 1\n", {},
         "scenes/x.toml:2: [integration] table_size = 1 must be in [2, 4096]"},
        {"[integration]\ntable_size = 4097\n", {},
         "scenes/x.toml:2: [integration] table_size = 4097 must be in [2, 4096]"},
        {"[integration]\ntable_size = 512.0\n", {},
         "scenes/x.toml:2: [integration] table_size must be an integer, got float"},
        {"[integration]\ntable_step = 0\n", {},
         "scenes/x.toml:2: [integration] table_step = 0 must be in [1e-05, 100] (units of the smallest grid spacing: the quadrature step of the preintegration tables)"},
        {"[integration]\ntable_step = 101\n", {},
         "scenes/x.toml:2: [integration] table_step = 101 must be in [1e-05, 100] (units of the smallest grid spacing: the quadrature step of the preintegration tables)"},
        {"[integration]\nl_min = 0\n", {},
         "scenes/x.toml:2: [integration] l_min = 0 must be > 0 (units of the smallest grid spacing)"},
        {"[integration]\nl_max = -1\n", {},
         "scenes/x.toml:2: [integration] l_max = -1 must be > 0 (units of the smallest grid spacing)"},
        {"[integration]\nepsilon = 0\n", {},
         "scenes/x.toml:2: [integration] epsilon = 0 must be > 0 (the relative error threshold of Eq. 17)"},
        {"[integration]\ntruth_step = 0\n", {},
         "scenes/x.toml:2: [integration] truth_step = 0 must be > 0 (units of the smallest grid spacing)"},
        {"[integration]\nextrema = 1\n", {},
         "scenes/x.toml:2: [integration] extrema must be true or false, got integer"},
        {"[integration]\nl_min = 3\nl_max = 2\n", {},
         "scenes/x.toml:3: [integration] l_min = 3 is greater than l_max = 2; the shortest interval must not exceed the longest"},
        {"[integration]\nl_min = 3\n", {},
         "scenes/x.toml:2: [integration] l_min = 3 is greater than l_max = 2; the shortest interval must not exceed the longest"},
        {"[integration]\nl_max = 0.1\n", {},
         "scenes/x.toml:2: [integration] l_min = 0.16 is greater than l_max = 0.1; the shortest interval must not exceed the longest"},
        {"[integration]\nl_min = 0.001\nl_max = 8\n", {},
         "scenes/x.toml:3: [integration] l_max / l_min = 8000 exceeds 4096 (2^12): the subdivision would need more than 13 levels"},
        {"[integration]\nl_min = 0.0001\n", {},
         "scenes/x.toml:2: [integration] l_max / l_min = 20000 exceeds 4096 (2^12): the subdivision would need more than 13 levels"},
        {"[integration]\nl_max = 1000\n", {},
         "scenes/x.toml:2: [integration] l_max / l_min = 6250 exceeds 4096 (2^12): the subdivision would need more than 13 levels"},
        {"[lighting]\nambient = -0.1\n", {},
         "scenes/x.toml:2: [lighting] ambient = -0.1 must be >= 0"},
        {"[lighting]\ndiffuse = -1\n", {},
         "scenes/x.toml:2: [lighting] diffuse = -1 must be >= 0"},
        {"[lighting]\nspecular = -1\n", {},
         "scenes/x.toml:2: [lighting] specular = -1 must be >= 0"},
        {"[lighting]\nshininess = 0\n", {},
         "scenes/x.toml:2: [lighting] shininess = 0 must be > 0 (the Blinn-Phong exponent)"},
        {"[lighting]\nenabled = 1\n", {},
         "scenes/x.toml:2: [lighting] enabled must be true or false, got integer"},
        {"[lighting]\nheadlight = \"yes\"\n", {},
         "scenes/x.toml:2: [lighting] headlight must be true or false, got string"},
        {"[lighting]\nambient = \"a\"\n", {},
         "scenes/x.toml:2: [lighting] ambient must be a number, got string"},
        {"[[lighting.lights]]\ndirection = [0, 0, 0]\n", {},
         "scenes/x.toml:2: [[lighting.lights]] direction = [0, 0, 0] must not be zero (the direction the light travels)"},
        {"[[lighting.lights]]\ndirection = [0, 0]\n", {},
         "scenes/x.toml:2: [[lighting.lights]] direction must be an array of 3 numbers, got 2 elements"},
        {"[[lighting.lights]]\nintensity = -1\n", {},
         "scenes/x.toml:2: [[lighting.lights]] intensity = -1 must be >= 0"},
        {"[lighting]\nlights = { direction = [1, 0, 0] }\n", {},
         "scenes/x.toml:2: [lighting] lights must be an array of tables (write each as [[lighting.lights]]), got table"},
        {"[lighting]\nlights = [1]\n", {},
         "scenes/x.toml:2: [lighting] lights[0] must be a table (write each as [[lighting.lights]]), got integer"},
        {"[lightning]\n", {},
         "scenes/x.toml:1: unknown table [lightning] (known tables: [camera], [volume], [reconstruction], [transfer], [integration], [lighting])"},
        {"", {"integration.step=-1"},
         "--set integration.step=-1: [integration] step = -1 must be > 0 (units of the smallest grid spacing)"},
        {"", {"integration.stp=1"},
         "--set integration.stp=1: unknown key 'stp' in [integration] (known keys: scheme, target_rmse, step, opacity_cutoff, table_size, table_step, l_min, l_max, epsilon, extrema, subdivision, truth_step, skip_empty)"},
        {"", {"foo.bar=1"},
         "--set foo.bar=1: unknown table [foo] (known tables: camera, volume, reconstruction, transfer, integration, lighting)"},
        {"", {"nodot"},
         "--set nodot: expected TABLE.KEY=VALUE, for example --set integration.step=0.5"},
        {"", {"a=b.c"},
         "--set a=b.c: expected TABLE.KEY=VALUE, for example --set integration.step=0.5"},
        {"", {".x=1"},
         "--set .x=1: expected TABLE.KEY=VALUE, for example --set integration.step=0.5"},
        {"", {"camera.=1"},
         "--set camera.=1: expected TABLE.KEY=VALUE, for example --set integration.step=0.5"},
        {"", {"camera.width=wide"},
         "--set camera.width=wide: [camera] width must be an integer, got string"},
        {"", {"camera.width=[1"},
         "--set camera.width=[1: [camera] width must be an integer, got string"},
        {"", {"camera.width='"},
         "--set camera.width=': Error while parsing literal string: encountered end-of-file"},
        {"camera = 3\n", {"camera.width=1"},
         "--set camera.width=1: [camera] in the scene is not a table"},
        {"", {"camera.up=[0,0,0]"},
         "--set camera.up=[0,0,0]: [camera] up = [0, 0, 0] must not be zero"},
        {"", {"lighting.shininess=0"},
         "--set lighting.shininess=0: [lighting] shininess = 0 must be > 0 (the Blinn-Phong exponent)"},
        {"", {"transfer.points=[]"},
         "--set transfer.points=[]: [transfer] points must not be empty (leave the key out for the default ramp over the range)"},
        {"", {"volume.source=nrrd"},
         "--set volume.source=nrrd: [volume] source = \"nrrd\" must be one of \"marschner_lobb\", \"raw\", \"mesh\", \"plot3d\", \"memory\""},
        {"", {"integration.l_min=5"},
         "--set integration.l_min=5: [integration] l_min = 5 is greater than l_max = 2; the shortest interval must not exceed the longest"},
        {"[integration]\nl_max = 0.5\n", {"integration.l_min=1"},
         "scenes/x.toml:2: [integration] l_min = 1 is greater than l_max = 0.5; the shortest interval must not exceed the longest"},
        {"", {"camera.eye=[1,1,1]", "camera.target=[1,1,1]"},
         "--set camera.target=[1,1,1]: [camera] eye and target must differ (both are [1, 1, 1])"},
        {"[volume]\nsource = \"raw\"\n", {"volume.dtype=u16"},
         "scenes/x.toml:1: [volume] source = \"raw\" needs file = \"...\" (the raw sample file, relative to the scene file's folder)"},
        {"", {"camera.fov.x=1"},
         "--set camera.fov.x=1: [camera] fov must be a number, got table"},
        {"", {"camera.a.b=1"},
         "--set camera.a.b=1: unknown key 'a' in [camera] (known keys: eye, target, up, fov, width, height)"},
        {"", {"camera.fov=1=2"},
         "--set camera.fov=1=2: [camera] fov must be a number, got string"},
        {"[camera]\nfov = 3\nwidth = 0\nheight = 0\n", {},
         "scenes/x.toml:4: [camera] height = 0 must be in [1, 16384]"},
        {"[volume]\nsource = \"raw\"\ndims = [1, 1, 1]\nfile = \"\"\n", {},
         "scenes/x.toml:3: [volume] dims[0] = 1 must be >= 2: a grid needs at least two samples per axis"},
        {"[integration]\nscheme = \"x\"\nstep = 0\n", {},
         "scenes/x.toml:2: [integration] scheme = \"x\" must be one of \"standard\", \"adaptive\", \"truth\", \"auto\""},
        {"[camera]\nfov = 0\n[volume]\ndims = [0, 0, 0]\n", {},
         "scenes/x.toml:2: [camera] fov = 0 must be in (0, 180) degrees"},
    };
    for (const MessageCase& c : cases) {
        std::string message = "(no error)";
        try {
            parseScene(c.text, "scenes/x.toml", c.overrides);
        } catch (const Error& e) {
            message = e.what();
        }
        EXPECT_EQ(message, c.message) << "for\n" << c.text;
    }
    EXPECT_EQ(cases.size(), 194u);
}

TEST(SceneSettingsText, ListsEveryKey) {
    Scene s;
    s.file = "/scenes/x.toml";
    EXPECT_EQ(sceneSettingsText(s),
              "[camera] eye = (derived from the box), target = (centre of the volume box), "
              "up = [0.0, 0.0, 1.0], fov = 30.0, width = 512, height = 512\n"
              "[volume] source = \"marschner_lobb\", dims = [41, 41, 41], origin = [-1.0, -1.0, "
              "-1.0], spacing = [0.05, 0.05, 0.05], range = (data min..max), array = (the first "
              "scalar array; plot3d: \"density\"), translate = [0.0, 0.0, 0.0]\n"
              "[reconstruction] method = \"mls\", basis = \"linear\", weight = \"wendland\", "
              "support = 2.4, neighbours = 12, neighbour_search = \"grid\", gradient = "
              "\"approximate\", support_shape = \"ball\", anisotropy_limit = 100.0, octree_subcells = 4, "
              "pivot = 0.01, "
              "gpu_frame = \"centred\"\n"
              "[transfer] points = (a ramp over the range; transparent when isos are given), "
              "iso = []\n"
              "[integration] scheme = \"standard\", target_rmse = 0.01, step = 0.5, "
              "opacity_cutoff = 0.99, "
              "table_size = 512, table_step = (the longest table length), l_min = 0.16, "
              "l_max = 2.0, epsilon = 0.03, extrema = true, subdivision = \"predicted\", "
              "truth_step = 0.01, "
              "skip_empty = true\n"
              "[lighting] enabled = false, ambient = 0.2, diffuse = 0.7, specular = 0.3, "
              "shininess = 32.0, headlight = true, lights = []\n");

    // Irregular data show the support they use, raw keys appear with raw data only, arrays of
    // tables one line per element, and a value no file could hold does not throw.
    const Scene mesh = parseScene(R"([volume]
source = "mesh"
file = "m.vtk"
[transfer]
points = [[0, 0, 0, 0, 0], [1, 1, 1, 1, 1]]
[[transfer.iso]]
value = 0.5
[[lighting.lights]]
direction = [1, 0, 0]
)",
                                  "/scenes/x.toml");
    const std::string text = sceneSettingsText(mesh);
    EXPECT_NE(text.find("support = 1.4,"), std::string::npos) << text;
    EXPECT_NE(text.find("file = \"/scenes/m.vtk\""), std::string::npos) << text;
    EXPECT_EQ(text.find("dtype"), std::string::npos) << text;
    EXPECT_EQ(text.find("solution"), std::string::npos) << text;
    EXPECT_NE(text.find("[transfer] points = [[0.0, 0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 1.0, 1.0, "
                        "1.0]]\n[[transfer.iso]] value = 0.5, color = [1.0, 1.0, 1.0], tau = 1.0, "
                        "width = (1% of the transfer range)\n"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("\n[[lighting.lights]] direction = [1.0, 0.0, 0.0], intensity = 1.0\n"),
              std::string::npos)
        << text;
    Scene raw = parseScene("[volume]\nsource = \"raw\"\nfile = \"v.raw\"\n", "/scenes/x.toml");
    raw.lighting.shininess = std::numeric_limits<double>::quiet_NaN();
    const std::string rawText = sceneSettingsText(raw);
    EXPECT_NE(rawText.find(", dtype = \"u8\", byte_order = \"little\", header_bytes = 0\n"),
              std::string::npos)
        << rawText;
    EXPECT_NE(rawText.find("shininess = nan,"), std::string::npos) << rawText;
    EXPECT_THROW(sceneToToml(raw), Error);

    // Every key of every section is listed once per table (the sources' keys where they apply).
    size_t lines = 0;
    std::istringstream listing(sceneSettingsText(mesh));
    for (std::string line; std::getline(listing, line); ++lines) {}
    EXPECT_EQ(lines, 8u);
}

TEST(SceneSettings, WriterWritesEveryKeySet) {
    // A plot3d scene and a raw scene with a value for every key: each key of the tables is written.
    const std::string common = R"(
[camera]
eye = [3, 0, 0]
target = [0, 0, 0]
[volume]
range = [0, 1]
array = "pressure"
[reconstruction]
support = 2
[transfer]
points = [[0, 0, 0, 0, 0], [1, 1, 1, 1, 1]]
[[transfer.iso]]
value = 0.5
width = 0.1
[integration]
table_step = 0.5
[[lighting.lights]]
)";
    std::string written = sceneToToml(parseScene(
                              common, "/s/x.toml",
                              {"volume.source=plot3d", "volume.file=\"g\"", "volume.solution=\"q\""})) +
                          sceneToToml(parseScene(common, "/s/x.toml",
                                                 {"volume.source=raw", "volume.file=\"v\""}));
    forEverySection([&](const auto& section) {
        EXPECT_NE(written.find(cat("\n", section.header, "\n")), std::string::npos)
            << section.header;
        for (const auto& s : section.keys) {
            if (s.type == SettingType::Tables) continue;
            EXPECT_NE(written.find(cat("\n", s.key, " = ")), std::string::npos)
                << section.header << " " << s.key << " is not written";
        }
    });
}

}  // namespace
}  // namespace vmls
