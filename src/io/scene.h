// Scene description read from a TOML file: every key has a default, unknown keys and wrong types
// are errors naming the file, the line and the key. scenes/README.md documents every key.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/math.h"

namespace vmls {

/// [camera]: pinhole camera; see scenes/README.md for the exact ray formula.
struct CameraDesc {
    std::optional<dvec3> eye;     // world position; default: derived from the volume box
    std::optional<dvec3> target;  // world position looked at; default: box centre
    dvec3 up{0.0, 0.0, 1.0};      // world up hint
    double fov = 30.0;            // vertical field of view, degrees, in (0, 180)
    uint32_t width = 512;         // pixels, > 0
    uint32_t height = 512;        // pixels, > 0
};

enum class VolumeSource { MarschnerLobb, Raw, Mesh, Plot3d };
enum class DType { U8, U16, I16, F32 };

/// [volume]: a regular grid. Sample (i,j,k) sits at origin + (i,j,k)*spacing, stored x fastest.
struct VolumeDesc {
    VolumeSource source = VolumeSource::MarschnerLobb;
    uvec3 dims{41, 41, 41};           // samples per axis, each >= 2
    dvec3 origin{-1.0, -1.0, -1.0};   // world position of sample (0,0,0)
    dvec3 spacing{0.05, 0.05, 0.05};  // world distance between samples per axis, each > 0
    std::optional<dvec2> range;       // scalar range of the transfer function; default data min..max
    std::filesystem::path file;       // raw, mesh: absolute path (resolved relative to the scene file)
    std::string array;                // mesh (VTK): the point array of the values; empty = first;
                                      // plot3d: the variable (default "density")
    std::filesystem::path solution;   // plot3d: the q file (file is the xyz grid)
    dvec3 translate{0.0};             // added to every position of the data (world)
    DType dtype = DType::U8;          // raw: sample type
    bool bigEndian = false;           // raw: byte_order = "little" | "big"
    uint64_t headerBytes = 0;         // raw: bytes skipped at the start of the file
};

/// The polynomial basis of MLS (Sec. 3.1.1): (1), (1, x, y, z), or the 10 monomials of degree <= 2.
enum class Basis { Constant = 0, Linear = 1, Quadratic = 2 };

/// The MLS weight theta: the compactly supported (1-x^2)^4 of Eq. 6, or the interpolating
/// ln(x)^2 - x^2 + 2x - 1 of Eq. 8 (Adamson et al.), singular at the samples.
enum class Weight { Wendland = 0, Interpolating = 1 };

/// The reconstruction of a regular grid: MLS (the subject of the paper) or a reference method.
/// Trilinear: value and central-difference gradients trilinearly interpolated; Bspline: cubic
/// B-spline convolution with its analytic derivative. Both extend the grid linearly by one sample
/// beyond its faces. Analytic: the Marschner-Lobb function itself (the ground truth of that
/// volume; needs source = "marschner_lobb"). TetLinear: barycentric interpolation in the tets of a
/// mesh with interpolated solid-angle-weighted vertex gradients (needs source = "mesh" with tets).
enum class Method { Mls = 0, Trilinear = 1, Bspline = 2, Analytic = 3, TetLinear = 4 };

/// Approximate: gradient of the local fit (Eq. 10); Analytic: of the MLS function (Eq. 9).
enum class Gradient { Approximate = 0, Analytic = 1 };

/// How MLS finds the neighbours of a point of a regular grid: the index window (default), or the
/// redundant octree of irregular data over the grid's samples (to measure that path on the same
/// data; balls of radius support x the smallest spacing).
enum class NeighbourSearch { Grid = 0, Octree = 1 };

/// Supports of MLS over irregular samples: balls of radius h_i, or ellipsoids from the covariance
/// of each sample's one-ring (Sec. 3.1.2, Eq. 7), for stretched cells.
enum class SupportShape { Ball = 0, Ellipsoid = 1 };

/// [reconstruction]: the method; for MLS its basis, weight, support and gradient.
struct ReconstructionDesc {
    Method method = Method::Mls;  // "mls" | "trilinear" | "bspline" | "analytic" | "tet_linear"
    Basis basis = Basis::Linear;  // "constant" | "linear" | "quadratic"
    Weight weight = Weight::Wendland;  // "wendland" | "interpolating"
    double support = 2.4;         // grids: radius in spacings (per axis), >= 1; meshes and points:
                                  // c of h_i = c * (distance to the k-th nearest sample)
    bool supportGiven = false;    // the scene set support (meshes default to kMeshSupport)
    uint32_t neighbours = 12;     // meshes and points: k
    NeighbourSearch neighbourSearch = NeighbourSearch::Grid;  // grids: "grid" | "octree"
    Gradient gradient = Gradient::Approximate;  // "approximate" | "analytic"
    SupportShape supportShape = SupportShape::Ball;  // meshes and curvilinear grids
    double anisotropyLimit = 100.0;  // ellipsoids: longest / shortest semi-axis at most
    double pivot = 1e-2;          // relative LDL^T pivot threshold, in [1e-8, 0.5]
    bool gpuWorldFrame = false;   // gpu_frame = "world": GPU positions in world coordinates
                                  // instead of relative to the domain's centre (for studies)
};

/// Support factor c of meshes and points when the scene does not give one: 1.4 (was 1.2) has the
/// lowest error and no fallback inside the torso mesh (docs/stability.md, study 1).
constexpr double kMeshSupport = 1.4;

/// One control point of the piecewise-linear transfer function.
struct TransferPoint {
    double s = 0.0;            // scalar value
    dvec3 color{0.0};          // emitted colour c(s), linear RGB
    double tau = 0.0;          // extinction per unit length (sample-spacing units), >= 0
};

/// [[transfer.iso]]: an isosurface as a narrow triangular peak of the transfer function.
struct IsoPeak {
    double value = 0.0;  // isovalue s
    dvec3 color{1.0};    // colour at the peak
    double tau = 1.0;    // extinction at the peak (per unit), >= 0
    double width = 0.0;  // half-width of the peak in scalar units, > 0 (default 1% of the range)
};

/// [transfer]: points = [[s, r, g, b, tau], ...], s ascending. Empty = default ramp over range.
struct TransferDesc {
    std::vector<TransferPoint> points;
    std::vector<IsoPeak> isos;  // merged into points as narrow peaks (mergeIsoPeaks)
};

/// [[lighting.lights]]: a directional light (white).
struct DirectionalLight {
    dvec3 direction{0.0, 0.0, -1.0};  // direction the light travels (world), non-zero
    double intensity = 1.0;           // scales its diffuse and specular terms, >= 0
};

/// [lighting]: two-sided Blinn-Phong on the normalized MLS gradient, preintegrated (Lum et al.).
struct LightingDesc {
    bool enabled = false;
    double ambient = 0.2;    // >= 0
    double diffuse = 0.7;    // >= 0
    double specular = 0.3;   // >= 0, white highlights
    double shininess = 32.0; // > 0
    bool headlight = true;   // a light shining along each ray
    std::vector<DirectionalLight> lights;
};

/// Standard: constant step; Adaptive: Sec. 4 subdivision; Truth: constant step truthStep.
enum class Scheme { Standard, Adaptive, Truth };

/// Largest l_max / l_min: the subdivision stack is log2 of it + 1 deep (and one table per level).
constexpr double kMaxAdaptiveRatio = 4096.0;

/// [integration]: lengths in units of the smallest grid spacing.
struct IntegrationDesc {
    Scheme scheme = Scheme::Standard;
    double step = 0.5;            // standard-scheme step, > 0
    double opacityCutoff = 0.99;  // early ray termination threshold, in (0, 1]
    uint32_t tableSize = 512;     // N of the N x N preintegration tables, >= 2
    std::optional<double> tableStep;  // quadrature step of the tables, units, in [1e-5, 100];
                                      // default: the longest table length
    double lMin = 0.16;           // adaptive: shortest interval, > 0
    double lMax = 2.0;            // adaptive: longest interval, >= lMin, lMax/lMin <= 4096
                                  // (2, not the paper's 2.6: docs/stability.md, study 4)
    double epsilon = 0.03;        // adaptive: error threshold of Eq. 17, > 0
    bool extrema = true;          // adaptive: subdivide on a derivative sign change (Eq. 18)
    double truthStep = 0.01;      // truth: the very small constant step, > 0
};

/// A whole rendering description. `file` is the scene file it was read from (for messages).
struct Scene {
    std::filesystem::path file;
    CameraDesc camera;
    VolumeDesc volume;
    ReconstructionDesc reconstruction;
    TransferDesc transfer;
    IntegrationDesc integration;
    LightingDesc lighting;
};

/// Reads and validates a scene file; throws Error naming the file (and line and key) on any problem.
/// overrides are "table.key=value" strings (vmls --set) applied on top of the file.
Scene loadScene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

/// Parses scene text; `path` is used for messages and to resolve relative paths.
Scene parseScene(std::string_view text, const std::filesystem::path& path,
                 const std::vector<std::string>& overrides = {});

/// The scene as TOML text that parseScene reads back into an equal Scene (scene_writer.cpp): every
/// table and key in the reader's spelling, optional values only when set, paths absolute, numbers
/// in their shortest exact form. Throws Error naming the key for a value no scene file can hold
/// (NaN, infinity).
std::string sceneToToml(const Scene& scene);

/// Writes sceneToToml(scene) to `path`; throws Error naming the path when it cannot be written.
void saveScene(const std::filesystem::path& path, const Scene& scene);

/// The transfer function to use over scalar range [range.x, range.y]: desc.points, or when empty
/// the default ramp from (colour 1, tau 0) at range.x to (colour 1, tau 1) at range.y.
std::vector<TransferPoint> transferPoints(const TransferDesc& desc, dvec2 range);

/// Bytes per sample of a raw dtype.
size_t dtypeSize(DType dtype);

/// The scene-file spelling of an enum value ("u16", "linear", "standard", "raw"), for messages.
std::string_view toString(DType dtype);
std::string_view toString(Basis basis);
std::string_view toString(Weight weight);
std::string_view toString(Method method);
std::string_view toString(Gradient gradient);
std::string_view toString(NeighbourSearch search);
std::string_view toString(SupportShape shape);
std::string_view toString(Scheme scheme);
std::string_view toString(VolumeSource source);

}  // namespace vmls
