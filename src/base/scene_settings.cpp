// The tables of scene_settings.h, one row per key in the order messages list the keys and files
// write them (scenes/README.md documents each key).
#include "base/scene_settings.h"

#include <array>

namespace vmls {
namespace {

using T = SettingType;
using R = SettingRange;

constexpr std::string_view kUnits = " (units of the smallest grid spacing)";

constexpr Setting<CameraParams> kCamera[] = {
    {.key = "eye", .type = T::Vector, .member = &CameraParams::eye,
     .unset = "derived from the box"},
    {.key = "target", .type = T::Vector, .member = &CameraParams::target,
     .unset = "centre of the volume box"},
    {.key = "up", .type = T::Vector, .member = &CameraParams::up, .nonZero = true},
    {.key = "fov", .type = T::Number, .member = &CameraParams::fov, .range = R::of("(0, 180)"),
     .note = " degrees"},
    {.key = "width", .type = T::Integer, .member = &CameraParams::width,
     .range = R::of("[1, 16384]")},
    {.key = "height", .type = T::Integer, .member = &CameraParams::height,
     .range = R::of("[1, 16384]")},
};

constexpr uint32_t kRawOnly = sourceSet({VolumeSource::Raw});
// Samples in memory bring their own geometry and values.
constexpr uint32_t kFromParams = kEverySource & ~sourceSet({VolumeSource::Memory});

constexpr Setting<VolumeParams> kVolume[] = {
    {.key = "source", .type = T::Choice, .member = choiceMember<&VolumeParams::source>()},
    // The note is the lower bound's: above the upper one the message says only "<= 65536".
    {.key = "dims", .type = T::Dims, .member = &VolumeParams::dims, .range = R::of("[2, 65536]"),
     .note = ": a grid needs at least two samples per axis", .sources = kFromParams},
    {.key = "origin", .type = T::Vector, .member = &VolumeParams::origin, .sources = kFromParams},
    {.key = "spacing", .type = T::Vector, .member = &VolumeParams::spacing, .range = R::of("> 0"),
     .sources = kFromParams},
    {.key = "range", .type = T::Interval, .member = &VolumeParams::range,
     .note = ": [lo, hi] with lo < hi", .unset = "data min..max"},
    {.key = "file", .type = T::Path, .member = &VolumeParams::file, .unset = "none",
     .sources = sourceSet({VolumeSource::Raw, VolumeSource::Mesh, VolumeSource::Plot3d})},
    {.key = "solution", .type = T::Path, .member = &VolumeParams::solution, .unset = "none",
     .sources = sourceSet({VolumeSource::Plot3d})},
    {.key = "array", .type = T::String, .member = &VolumeParams::array,
     .unset = "the first scalar array; plot3d: \"density\"",
     .sources = kFromParams},
    {.key = "block", .type = T::Integer, .member = &VolumeParams::block,
     .range = R::of("[0, 2147483647]"), .note = ": the grid number, 1-based; 0 = every block",
     .sources = sourceSet({VolumeSource::Plot3d})},
    {.key = "translate", .type = T::Vector, .member = &VolumeParams::translate},
    {.key = "dtype", .type = T::Choice, .member = choiceMember<&VolumeParams::dtype>(),
     .sources = kRawOnly},
    {.key = "byte_order", .type = T::Choice,
     .member = choiceMember<&VolumeParams::bigEndian, ByteOrder>(), .sources = kRawOnly},
    {.key = "header_bytes", .type = T::Integer, .member = &VolumeParams::headerBytes,
     .range = R::of("[0, 9223372036854775807]"), .sources = kRawOnly},
};

constexpr Setting<ReconstructionParams> kReconstruction[] = {
    {.key = "method", .type = T::Choice, .member = choiceMember<&ReconstructionParams::method>()},
    {.key = "basis", .type = T::Choice, .member = choiceMember<&ReconstructionParams::basis>()},
    {.key = "weight", .type = T::Choice, .member = choiceMember<&ReconstructionParams::weight>()},
    // Small supports are allowed (the stability study sweeps them): they fall back to smaller
    // bases, counted, and vmls warns below the safe minimum of the basis.
    {.key = "support", .type = T::Number, .member = &ReconstructionParams::support,
     .range = R::of("(0, 1000]"), .given = &ReconstructionParams::supportGiven},
    {.key = "neighbours", .type = T::Integer, .member = &ReconstructionParams::neighbours,
     .range = R::of("[1, 256]")},
    {.key = "neighbour_search", .type = T::Choice,
     .member = choiceMember<&ReconstructionParams::neighbourSearch>()},
    {.key = "gradient", .type = T::Choice,
     .member = choiceMember<&ReconstructionParams::gradient>()},
    {.key = "support_shape", .type = T::Choice,
     .member = choiceMember<&ReconstructionParams::supportShape>()},
    {.key = "anisotropy_limit", .type = T::Number, .member = &ReconstructionParams::anisotropyLimit,
     .range = R::of("[1, 1e4]"),
     .note = ": the longest over the shortest semi-axis of an ellipsoid (1 gives balls in the "
             "one-ring's scale)"},
    {.key = "octree_subcells", .type = T::Integer, .member = &ReconstructionParams::octreeSubcells,
     .range = R::of("[1, 8]"),
     .note = ": sub-cells per axis of an octree leaf, each listing the samples that reach it (1: "
             "the whole leaf)"},
    {.key = "pivot", .type = T::Number, .member = &ReconstructionParams::pivot,
     .range = R::of("[1e-8, 0.5]"),
     .note = ": the relative LDL^T pivot below which MLS falls back to a smaller basis"},
    {.key = "gpu_frame", .type = T::Choice,
     .member = choiceMember<&ReconstructionParams::gpuWorldFrame, GpuFrame>()},
};

constexpr Setting<TransferParams> kTransfer[] = {
    {.key = "points", .type = T::Points, .member = &TransferParams::points,
     .unset = "a ramp over the range; transparent when isos are given"},
    {.key = "iso", .type = T::Tables, .member = &TransferParams::isos},
};

constexpr Setting<IsoPeak> kIso[] = {
    {.key = "value", .type = T::Number, .member = &IsoPeak::value,
     .note = " (the isovalue, in scalar units)", .required = true},
    {.key = "color", .type = T::Color, .member = &IsoPeak::color, .range = R::of(">= 0")},
    {.key = "tau", .type = T::Number, .member = &IsoPeak::tau, .range = R::of(">= 0")},
    // Width 0 stands for 1% of the transfer range (mergeIsoPeaks); a file gives a width > 0.
    {.key = "width", .type = T::Number, .member = &IsoPeak::width, .range = R::of("> 0"),
     .note = " (half-width in scalar units; leave it out for 1% of the transfer range)",
     .unset = "1% of the transfer range"},
};

constexpr Setting<IntegrationParams> kIntegration[] = {
    {.key = "scheme", .type = T::Choice, .member = choiceMember<&IntegrationParams::scheme>()},
    {.key = "target_rmse", .type = T::Number, .member = &IntegrationParams::targetRmse,
     .range = R::of("(0, 1]"),
     .note = " (scheme = \"auto\": the RMSE over premultiplied RGB against the truth to meet)"},
    {.key = "step", .type = T::Number, .member = &IntegrationParams::step, .range = R::of("> 0"),
     .note = kUnits},
    {.key = "opacity_cutoff", .type = T::Number, .member = &IntegrationParams::opacityCutoff,
     .range = R::of("(0, 1]")},
    {.key = "table_size", .type = T::Integer, .member = &IntegrationParams::tableSize,
     .range = R::of("[2, 4096]")},
    // Below the bound a 512^2 table takes hours; above it, it is no longer a step.
    {.key = "table_step", .type = T::Number, .member = &IntegrationParams::tableStep,
     .range = R::of("[1e-05, 100]"),
     .note = " (units of the smallest grid spacing: the quadrature step of the preintegration "
             "tables)",
     .unset = "the longest table length"},
    {.key = "l_min", .type = T::Number, .member = &IntegrationParams::lMin, .range = R::of("> 0"),
     .note = kUnits},
    {.key = "l_max", .type = T::Number, .member = &IntegrationParams::lMax, .range = R::of("> 0"),
     .note = kUnits},
    {.key = "epsilon", .type = T::Number, .member = &IntegrationParams::epsilon,
     .range = R::of("> 0"), .note = " (the relative error threshold of Eq. 17)"},
    {.key = "extrema", .type = T::Boolean, .member = &IntegrationParams::extrema},
    {.key = "subdivision", .type = T::Choice,
     .member = choiceMember<&IntegrationParams::subdivision>()},
    {.key = "truth_step", .type = T::Number, .member = &IntegrationParams::truthStep,
     .range = R::of("> 0"), .note = kUnits},
    {.key = "skip_empty", .type = T::Boolean, .member = &IntegrationParams::skipEmpty},
};

constexpr Setting<LightingParams> kLighting[] = {
    {.key = "enabled", .type = T::Boolean, .member = &LightingParams::enabled},
    {.key = "ambient", .type = T::Number, .member = &LightingParams::ambient,
     .range = R::of(">= 0")},
    {.key = "diffuse", .type = T::Number, .member = &LightingParams::diffuse,
     .range = R::of(">= 0")},
    {.key = "specular", .type = T::Number, .member = &LightingParams::specular,
     .range = R::of(">= 0")},
    {.key = "shininess", .type = T::Number, .member = &LightingParams::shininess,
     .range = R::of("> 0"), .note = " (the Blinn-Phong exponent)"},
    {.key = "headlight", .type = T::Boolean, .member = &LightingParams::headlight},
    {.key = "lights", .type = T::Tables, .member = &LightingParams::lights},
};

constexpr Setting<DirectionalLight> kLight[] = {
    {.key = "direction", .type = T::Vector, .member = &DirectionalLight::direction,
     .note = " (the direction the light travels)", .nonZero = true},
    {.key = "intensity", .type = T::Number, .member = &DirectionalLight::intensity,
     .range = R::of(">= 0")},
};

}  // namespace

std::string_view settingTypeName(SettingType type) {
    switch (type) {
        case T::Number: return "number";
        case T::Integer: return "integer";
        case T::Boolean: return "boolean";
        case T::Choice: return "string";
        case T::String: return "string";
        case T::Path: return "string";
        case T::Vector: return "3 numbers";
        case T::Color: return "3 numbers";
        case T::Dims: return "3 integers";
        case T::Interval: return "2 numbers";
        case T::Points: return "array of `[s, r, g, b, tau]`";
        case T::Tables: return "array of tables";
    }
    return "?";
}

std::string SettingRange::describe() const {
    const bool interval = !text.empty() && (text.front() == '(' || text.front() == '[');
    return std::string(interval ? "in " : "") + std::string(text);
}

template <>
const SettingsSection<CameraParams>& settingsOf<CameraParams>() {
    static const SettingsSection<CameraParams> s{"camera", "[camera]", kCamera};
    return s;
}
template <>
const SettingsSection<VolumeParams>& settingsOf<VolumeParams>() {
    static const SettingsSection<VolumeParams> s{"volume", "[volume]", kVolume};
    return s;
}
template <>
const SettingsSection<ReconstructionParams>& settingsOf<ReconstructionParams>() {
    static const SettingsSection<ReconstructionParams> s{"reconstruction", "[reconstruction]",
                                                         kReconstruction};
    return s;
}
template <>
const SettingsSection<TransferParams>& settingsOf<TransferParams>() {
    static const SettingsSection<TransferParams> s{"transfer", "[transfer]", kTransfer};
    return s;
}
template <>
const SettingsSection<IsoPeak>& settingsOf<IsoPeak>() {
    static const SettingsSection<IsoPeak> s{"transfer.iso", "[[transfer.iso]]", kIso};
    return s;
}
template <>
const SettingsSection<IntegrationParams>& settingsOf<IntegrationParams>() {
    static const SettingsSection<IntegrationParams> s{"integration", "[integration]", kIntegration};
    return s;
}
template <>
const SettingsSection<LightingParams>& settingsOf<LightingParams>() {
    static const SettingsSection<LightingParams> s{"lighting", "[lighting]", kLighting};
    return s;
}
template <>
const SettingsSection<DirectionalLight>& settingsOf<DirectionalLight>() {
    static const SettingsSection<DirectionalLight> s{"lighting.lights", "[[lighting.lights]]",
                                                     kLight};
    return s;
}

std::span<const std::string_view> sceneSectionNames() {
    static const std::array<std::string_view, 6> names = [] {
        std::array<std::string_view, 6> n;
        size_t i = 0;
        const Scene scene;
        forEachSection(scene, [&](const auto& section, const auto&) { n[i++] = section.name; });
        return n;
    }();
    return names;
}

}  // namespace vmls
