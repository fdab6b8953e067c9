// The options a scene chooses among, shared by every layer: each enum's numeric values come from
// shaders/shared/options.h (what the shaders compare) and its scene-file spellings are declared
// once here, in value order, for the reader, the writer, the panel and messages.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <type_traits>

#include "shared/options.h"

namespace vmls {

/// The polynomial basis of MLS (Sec. 3.1.1): (1), (1, x, y, z), or the 10 monomials of degree <= 2.
enum class Basis : uint32_t {
    Constant = VMLS_BASIS_CONSTANT,
    Linear = VMLS_BASIS_LINEAR,
    Quadratic = VMLS_BASIS_QUADRATIC,
};

/// The MLS weight theta: the compactly supported (1-x^2)^4 of Eq. 6, or the interpolating
/// ln(x)^2 - x^2 + 2x - 1 of Eq. 8 (Adamson et al.), singular at the samples.
enum class Weight : uint32_t {
    Wendland = VMLS_WEIGHT_WENDLAND,
    Interpolating = VMLS_WEIGHT_INTERPOLATING,
};

/// The reconstruction: MLS (the subject of the paper) or a reference method. Trilinear: value and
/// central-difference gradients trilinearly interpolated; Bspline: cubic B-spline convolution with
/// its analytic derivative. Both extend the grid linearly by one sample beyond its faces.
/// Analytic: the Marschner-Lobb function itself (the ground truth of that volume). TetLinear:
/// barycentric interpolation in the tets of a mesh with interpolated solid-angle-weighted vertex
/// gradients.
enum class Method : uint32_t {
    Mls = VMLS_METHOD_MLS,
    Trilinear = VMLS_METHOD_TRILINEAR,
    Bspline = VMLS_METHOD_BSPLINE,
    Analytic = VMLS_METHOD_ANALYTIC,
    TetLinear = VMLS_METHOD_TET_LINEAR,
};

/// Approximate: gradient of the local fit (Eq. 10); Analytic: of the MLS function (Eq. 9).
enum class Gradient : uint32_t {
    Approximate = VMLS_GRADIENT_APPROXIMATE,
    Analytic = VMLS_GRADIENT_ANALYTIC,
};

/// How MLS finds the neighbours of a point of a regular grid: the index window (default), or the
/// redundant octree of irregular data over the grid's samples (to measure that path on the same
/// data; balls of radius support x the smallest spacing).
enum class NeighbourSearch : uint32_t {
    Grid = VMLS_NEIGHBOURS_GRID,
    Octree = VMLS_NEIGHBOURS_OCTREE,
};

/// Supports of MLS over irregular samples: balls of radius h_i, or ellipsoids from the covariance
/// of each sample's one-ring (Sec. 3.1.2, Eq. 7), for stretched cells.
enum class SupportShape : uint32_t {
    Ball = VMLS_SUPPORT_BALL,
    Ellipsoid = VMLS_SUPPORT_ELLIPSOID,
};

/// Standard: constant step; Adaptive: Sec. 4 subdivision; Truth: constant step truth_step; Auto:
/// the cheapest standard or adaptive setting that meets target_rmse, chosen by a pilot
/// (scene/auto_scheme.h) before tables are built (no integrator sees Auto).
enum class Scheme : uint32_t { Standard = 0, Adaptive = 1, Truth = 2, Auto = 3 };

/// How the adaptive scheme subdivides an interval Eq. 17 or 18 rejects. Bisection: the paper's
/// recursive halving, each half judged again (raycast_adaptive.comp); Predicted: the piece is cut
/// at once into 2^L equal parts, L from how far the test missed (raycast_predicted.comp).
enum class Subdivision : uint32_t { Bisection = 0, Predicted = 1 };

/// Where the samples of [volume] come from; Memory: from the Python module (scene.volume = ...).
enum class VolumeSource : uint32_t { MarschnerLobb = 0, Raw = 1, Mesh = 2, Plot3d = 3, Memory = 4 };

/// The sample type of a raw file.
enum class DType : uint32_t { U8 = 0, U16 = 1, I16 = 2, F32 = 3 };

/// The byte order of a raw file's samples (VolumeParams::bigEndian is Big).
enum class ByteOrder : uint32_t { Little = 0, Big = 1 };

/// The frame of the GPU's positions (ReconstructionParams::gpuWorldFrame is World): relative to
/// the domain's centre, or world coordinates.
enum class GpuFrame : uint32_t { Centred = 0, World = 1 };

/// The scene-file spellings of an enum, indexed by its value.
template <class E>
struct OptionNames;

template <>
struct OptionNames<Basis> {
    static constexpr std::array<std::string_view, 3> names{"constant", "linear", "quadratic"};
};
template <>
struct OptionNames<Weight> {
    static constexpr std::array<std::string_view, 2> names{"wendland", "interpolating"};
};
template <>
struct OptionNames<Method> {
    static constexpr std::array<std::string_view, 5> names{"mls", "trilinear", "bspline",
                                                           "analytic", "tet_linear"};
};
template <>
struct OptionNames<Gradient> {
    static constexpr std::array<std::string_view, 2> names{"approximate", "analytic"};
};
template <>
struct OptionNames<NeighbourSearch> {
    static constexpr std::array<std::string_view, 2> names{"grid", "octree"};
};
template <>
struct OptionNames<SupportShape> {
    static constexpr std::array<std::string_view, 2> names{"ball", "ellipsoid"};
};
template <>
struct OptionNames<Scheme> {
    static constexpr std::array<std::string_view, 4> names{"standard", "adaptive", "truth",
                                                           "auto"};
};
template <>
struct OptionNames<Subdivision> {
    static constexpr std::array<std::string_view, 2> names{"bisection", "predicted"};
};
template <>
struct OptionNames<VolumeSource> {
    static constexpr std::array<std::string_view, 5> names{"marschner_lobb", "raw", "mesh",
                                                           "plot3d", "memory"};
};
template <>
struct OptionNames<DType> {
    static constexpr std::array<std::string_view, 4> names{"u8", "u16", "i16", "f32"};
};
template <>
struct OptionNames<ByteOrder> {
    static constexpr std::array<std::string_view, 2> names{"little", "big"};
};
template <>
struct OptionNames<GpuFrame> {
    static constexpr std::array<std::string_view, 2> names{"centred", "world"};
};

/// An enum with scene-file spellings.
template <class E>
concept Option = std::is_enum_v<E> && requires { OptionNames<E>::names; };

/// Every spelling of E, in value order.
template <Option E>
constexpr std::span<const std::string_view> optionNames() {
    return OptionNames<E>::names;
}

/// The scene-file spelling of an enum value ("u16", "linear", "standard", "raw").
template <Option E>
constexpr std::string_view toString(E value) {
    const auto& names = OptionNames<E>::names;
    const auto i = static_cast<size_t>(value);
    return i < names.size() ? names[i] : std::string_view("?");
}

/// The value spelled `name`, if any.
template <Option E>
constexpr std::optional<E> optionFromString(std::string_view name) {
    const auto& names = OptionNames<E>::names;
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<E>(i);
    return std::nullopt;
}

/// Bytes per sample of a raw dtype.
constexpr size_t dtypeSize(DType dtype) {
    constexpr std::array<size_t, 4> bytes{1, 2, 2, 4};
    return bytes[static_cast<size_t>(dtype)];
}

}  // namespace vmls
