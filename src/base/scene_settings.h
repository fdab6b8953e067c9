// The keys of every scene-file section, declared once: for each key its name, how its value is
// written, the member it sets (whose default is the section struct's own), its range with the
// note that messages print, and for enums their spellings (OptionNames). The reader and writer
// (io/scene_file.h), vmls info, the panel and the test that scenes/README.md documents every key
// all read these tables, so adding a key is one row plus its use.
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "base/options.h"
#include "base/scene.h"

namespace vmls {

/// How a key's value is written in a scene file.
enum class SettingType : uint32_t {
    Number,    // a TOML integer or float, finite
    Integer,   // a TOML integer
    Boolean,   // true or false
    Choice,    // a string among the key's spellings (an enum's, or two words for a bool)
    String,
    Path,      // a non-empty string naming a file relative to the scene file's folder
    Vector,    // 3 numbers
    Color,     // 3 numbers [r, g, b]
    Dims,      // 3 integers
    Interval,  // 2 numbers [lo, hi], lo < hi
    Points,    // the transfer function's control points [[s, r, g, b, tau], ...]
    Tables,    // an array of tables [[section.key]], each a section of its own
};

/// The type as scenes/README.md's "type" column names it ("number", "3 numbers", "string").
std::string_view settingTypeName(SettingType type);

/// The values a number, an integer or each element of a vector may take, spelled as messages
/// print it: an interval "(0, 180)", "[1e-8, 0.5]", "(0, 1]", or a bound "> 0", ">= 0". The
/// text is the declaration; the bounds are parsed from it. Empty: any value.
struct SettingRange {
    std::string_view text;
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool loOpen = false;
    bool hiOpen = false;

    /// The range spelled `text`; throws std::invalid_argument (at compile time in the tables) on
    /// a spelling it does not know.
    static constexpr SettingRange of(std::string_view text);

    constexpr bool bounded() const { return !text.empty(); }
    constexpr bool contains(double v) const {
        return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
    }
    /// What messages print after "must be ": "in (0, 180)", "> 0".
    std::string describe() const;
};

/// An enum member, or a bool spelled as two words, as the index of its spelling.
template <class S>
struct ChoiceMember {
    std::span<const std::string_view> names;
    uint32_t (*get)(const S&);
    void (*set)(S&, uint32_t);
};

/// The member a key sets, by its type.
template <class S>
using SettingMember =
    std::variant<double S::*, std::optional<double> S::*, uint32_t S::*, uint64_t S::*, bool S::*,
                 dvec3 S::*, std::optional<dvec3> S::*, uvec3 S::*, std::optional<dvec2> S::*,
                 std::string S::*, std::filesystem::path S::*, ChoiceMember<S>,
                 std::vector<TransferPoint> S::*, std::vector<IsoPeak> S::*,
                 std::vector<DirectionalLight> S::*>;

/// A set of [volume] sources, one bit each.
constexpr uint32_t sourceSet(std::initializer_list<VolumeSource> sources) {
    uint32_t bits = 0;
    for (VolumeSource s : sources) bits |= 1u << uint32_t(s);
    return bits;
}
constexpr uint32_t kEverySource = ~0u;
constexpr bool usesSource(uint32_t sources, VolumeSource s) {
    return (sources >> uint32_t(s)) & 1u;
}

/// One key of section S.
template <class S>
struct Setting {
    std::string_view key;
    SettingType type;
    SettingMember<S> member;
    SettingRange range{};          // numbers and integers; vectors and dims: each element
    std::string_view note{};       // printed after a range or a constraint (" degrees", ": ...")
    std::string_view unset{};      // a key that may stay unset (an empty optional, string, path
                                   // or list, or a number 0): what that means; written only
                                   // when set
    bool nonZero = false;          // vectors: must not be [0, 0, 0]
    bool required = false;         // the section needs it ("needs KEY = ..." and the note)
    bool S::* given = nullptr;     // set to true when a file gives the key
    uint32_t sources = kEverySource;  // [volume]: the sources that use the key (the writer
                                      // leaves it out for the others and the reader rejects it)
};

/// A section: a table of a scene file, or one element of an array of tables.
template <class S>
struct SettingsSection {
    std::string_view name;    // its TOML path: "camera", "transfer.iso"
    std::string_view header;  // as files and messages write it: "[camera]", "[[transfer.iso]]"
    std::span<const Setting<S>> keys;

    /// The row of `key`, or nullptr.
    const Setting<S>* find(std::string_view key) const {
        for (const Setting<S>& s : keys)
            if (s.key == key) return &s;
        return nullptr;
    }
    /// The row that sets `member` (of a number or an integer); throws std::logic_error if none.
    template <class T>
    const Setting<S>& of(T S::* member) const {
        for (const Setting<S>& s : keys)
            if (const auto* m = std::get_if<T S::*>(&s.member); m && *m == member) return s;
        throw std::logic_error("no key of " + std::string(header) + " sets the member");
    }
    /// Every key, in table order, as messages list them: "eye, target, up, fov, width, height".
    std::string keyList() const {
        std::string list;
        for (const Setting<S>& s : keys) {
            if (!list.empty()) list += ", ";
            list += s.key;
        }
        return list;
    }
};

/// The section of S: CameraParams, VolumeParams, ReconstructionParams, TransferParams, IsoPeak
/// ([[transfer.iso]]), IntegrationParams, LightingParams, DirectionalLight ([[lighting.lights]]).
template <class S>
const SettingsSection<S>& settingsOf() = delete;

template <> const SettingsSection<CameraParams>& settingsOf<CameraParams>();
template <> const SettingsSection<VolumeParams>& settingsOf<VolumeParams>();
template <> const SettingsSection<ReconstructionParams>& settingsOf<ReconstructionParams>();
template <> const SettingsSection<TransferParams>& settingsOf<TransferParams>();
template <> const SettingsSection<IsoPeak>& settingsOf<IsoPeak>();
template <> const SettingsSection<IntegrationParams>& settingsOf<IntegrationParams>();
template <> const SettingsSection<LightingParams>& settingsOf<LightingParams>();
template <> const SettingsSection<DirectionalLight>& settingsOf<DirectionalLight>();

/// A type with a section of its own (the element of an array of tables, or a top-level section).
template <class S>
concept HasSettings = requires { settingsOf<S>(); };

/// Calls f(settingsOf<S>(), section) for the six top-level sections of a (const) Scene, in the
/// order files and messages list them.
template <class SceneT, class F>
void forEachSection(SceneT& scene, F&& f) {
    f(settingsOf<CameraParams>(), scene.camera);
    f(settingsOf<VolumeParams>(), scene.volume);
    f(settingsOf<ReconstructionParams>(), scene.reconstruction);
    f(settingsOf<TransferParams>(), scene.transfer);
    f(settingsOf<IntegrationParams>(), scene.integration);
    f(settingsOf<LightingParams>(), scene.lighting);
}

/// The names of the top-level sections, in that order: camera, volume, ..., lighting.
std::span<const std::string_view> sceneSectionNames();

namespace detail {
template <class M>
struct MemberOf;
template <class S, class T>
struct MemberOf<T S::*> {
    using Struct = S;
    using Type = T;
};
}  // namespace detail

/// The choice of an enum member with its OptionNames, or of a bool spelled as the two names of
/// the enum `Spelling` (false is its value 0).
template <auto Member, class Spelling = typename detail::MemberOf<decltype(Member)>::Type>
constexpr auto choiceMember() {
    using S = typename detail::MemberOf<decltype(Member)>::Struct;
    using T = typename detail::MemberOf<decltype(Member)>::Type;
    return ChoiceMember<S>{optionNames<Spelling>(),
                           [](const S& s) { return static_cast<uint32_t>(s.*Member); },
                           [](S& s, uint32_t i) { s.*Member = static_cast<T>(i); }};
}

namespace detail {
/// A decimal number ("0.5", "1e-8", "16384", "-2"): the digits as an integer scaled once by an
/// exact power of ten, so correctly rounded for the short spellings ranges use.
constexpr double parseDecimal(std::string_view t) {
    size_t i = 0;
    const bool negative = i < t.size() && t[i] == '-';
    if (negative || (i < t.size() && t[i] == '+')) ++i;
    uint64_t digits = 0;
    int exponent = 0;
    bool any = false, point = false;
    for (; i < t.size() && ((t[i] >= '0' && t[i] <= '9') || t[i] == '.'); ++i) {
        if (t[i] == '.') {
            point = true;
            continue;
        }
        digits = digits * 10 + uint64_t(t[i] - '0');
        any = true;
        if (point) --exponent;
    }
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
        ++i;
        const bool negativeExponent = i < t.size() && t[i] == '-';
        if (negativeExponent || (i < t.size() && t[i] == '+')) ++i;
        int e = 0;
        bool anyExponent = false;
        for (; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i) {
            e = e * 10 + (t[i] - '0');
            anyExponent = true;
        }
        if (!anyExponent) throw std::invalid_argument("range: bad exponent");
        exponent += negativeExponent ? -e : e;
    }
    if (!any || i != t.size() || exponent > 22 || exponent < -22)
        throw std::invalid_argument("range: bad number");
    double scale = 1.0;
    for (int k = 0; k < (exponent < 0 ? -exponent : exponent); ++k) scale *= 10.0;
    const double v = exponent < 0 ? double(digits) / scale : double(digits) * scale;
    return negative ? -v : v;
}
}  // namespace detail

constexpr SettingRange SettingRange::of(std::string_view text) {
    SettingRange r;
    r.text = text;
    if (text.starts_with(">= ")) {
        r.lo = detail::parseDecimal(text.substr(3));
    } else if (text.starts_with("> ")) {
        r.lo = detail::parseDecimal(text.substr(2));
        r.loOpen = true;
    } else {
        const size_t comma = text.find(", ");
        if (text.size() < 5 || (text.front() != '(' && text.front() != '[') ||
            (text.back() != ')' && text.back() != ']') || comma == std::string_view::npos)
            throw std::invalid_argument("range: expected (lo, hi), [lo, hi], > lo or >= lo");
        r.loOpen = text.front() == '(';
        r.hiOpen = text.back() == ')';
        r.lo = detail::parseDecimal(text.substr(1, comma - 1));
        r.hi = detail::parseDecimal(text.substr(comma + 2, text.size() - comma - 3));
    }
    return r;
}

}  // namespace vmls
