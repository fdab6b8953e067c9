// Regular grids: Marschner-Lobb sampled at the grid positions, or raw sample files read with
// their dtype, byte order and header, with the file size and every sample checked.
#include "volume/regular_grid.h"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>

#include "core/error.h"

namespace vmls {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFm = 6.0;      // Marschner-Lobb f_M
constexpr double kAlpha = 0.25;  // Marschner-Lobb alpha

std::string formatVec(const dvec3& v) { return cat("[", v.x, ", ", v.y, ", ", v.z, "]"); }

uint16_t loadU16(const unsigned char* p, bool bigEndian) {
    return bigEndian ? uint16_t((unsigned(p[0]) << 8) | p[1])
                     : uint16_t((unsigned(p[1]) << 8) | p[0]);
}

uint32_t loadU32(const unsigned char* p, bool bigEndian) {
    if (bigEndian)
        return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3];
    return (uint32_t(p[3]) << 24) | (uint32_t(p[2]) << 16) | (uint32_t(p[1]) << 8) | p[0];
}

/// Decodes one sample of `dtype` at p (byte order given explicitly, independent of the host).
double decode(const unsigned char* p, DType dtype, bool bigEndian) {
    switch (dtype) {
        case DType::U8: return double(p[0]);
        case DType::U16: return double(loadU16(p, bigEndian));
        case DType::I16: return double(std::bit_cast<int16_t>(loadU16(p, bigEndian)));
        case DType::F32: return double(std::bit_cast<float>(loadU32(p, bigEndian)));
    }
    return 0.0;
}

void checkDims(const VolumeDesc& desc, const std::filesystem::path& sceneFile) {
    for (int a = 0; a < 3; ++a)
        if (desc.dims[a] < 2)
            fail(sceneFile.string(), ": [volume] dims = [", desc.dims.x, ", ", desc.dims.y, ", ",
                 desc.dims.z, "]: every axis needs at least 2 samples");
    for (int a = 0; a < 3; ++a)
        if (!(desc.spacing[a] > 0.0) || !std::isfinite(desc.spacing[a]))
            fail(sceneFile.string(), ": [volume] spacing = ", formatVec(desc.spacing),
                 ": every spacing must be finite and > 0");
}

void readRaw(const VolumeDesc& desc, const std::filesystem::path& sceneFile, RegularGrid& grid) {
    const std::filesystem::path& path = desc.file;
    const std::string from = cat(" (the [volume] file of scene '", sceneFile.string(), "')");
    if (path.empty()) fail(sceneFile.string(), ": [volume] source = \"raw\" needs file = \"...\"");
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        fail("raw volume file '", path.string(), "' does not exist", from);
    if (std::filesystem::is_directory(path, ec))
        fail("raw volume file '", path.string(), "' is a directory", from);
    const uint64_t actual = std::filesystem::file_size(path, ec);
    if (ec) fail("cannot read the size of raw volume file '", path.string(), "': ", ec.message());

    const uint64_t count = uint64_t(desc.dims.x) * desc.dims.y * desc.dims.z;
    const size_t sampleBytes = dtypeSize(desc.dtype);
    const uint64_t expected = desc.headerBytes + count * sampleBytes;
    if (actual != expected)
        fail("raw volume file '", path.string(), "' has ", actual, " bytes, expected ", expected,
             " = header_bytes ", desc.headerBytes, " + ", desc.dims.x, " x ", desc.dims.y, " x ",
             desc.dims.z, " samples x ", sampleBytes, " bytes (", toString(desc.dtype),
             "); check dims, dtype and header_bytes in [volume] of '", sceneFile.string(), "'");

    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) fail("cannot open raw volume file '", path.string(), "': ", std::strerror(errno));
    std::vector<unsigned char> bytes(size_t(count) * sampleBytes);
    const bool ok = fseeko(f, off_t(desc.headerBytes), SEEK_SET) == 0 &&
                    std::fread(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const int err = errno;
    std::fclose(f);
    if (!ok) fail("cannot read raw volume file '", path.string(), "': ", std::strerror(err));

    grid.values.resize(size_t(count));
    for (size_t n = 0; n < size_t(count); ++n) {
        const double v = decode(bytes.data() + n * sampleBytes, desc.dtype, desc.bigEndian);
        if (!std::isfinite(v)) {
            const size_t i = n % grid.dims.x;
            const size_t j = (n / grid.dims.x) % grid.dims.y;
            const size_t k = n / (size_t(grid.dims.x) * grid.dims.y);
            fail("raw volume file '", path.string(), "': sample (i, j, k) = (", i, ", ", j, ", ",
                 k, ") is ", v, "; every sample must be finite (this is the first bad one)");
        }
        grid.values[n] = float(v);
    }
}

}  // namespace

double marschnerLobb(const dvec3& p) {
    const double r = std::sqrt(p.x * p.x + p.y * p.y);
    const double rhoR = std::cos(2.0 * kPi * kFm * std::cos(kPi * r / 2.0));
    return (1.0 - std::sin(kPi * p.z / 2.0) + kAlpha * (1.0 + rhoR)) / (2.0 * (1.0 + kAlpha));
}

dvec3 marschnerLobbGradient(const dvec3& p) {
    const double scale = 1.0 / (2.0 * (1.0 + kAlpha));
    const double r = std::sqrt(p.x * p.x + p.y * p.y);
    // d rho_r / dr = sin(2 pi f_M cos(pi r/2)) * pi^2 f_M * sin(pi r/2); divided by r for x/r, y/r,
    // with the limit sin(pi r/2)/r -> pi/2 at the axis.
    const double sinOverR = r < 1e-12 ? kPi / 2.0 : std::sin(kPi * r / 2.0) / r;
    const double radial =
        std::sin(2.0 * kPi * kFm * std::cos(kPi * r / 2.0)) * kPi * kPi * kFm * sinOverR;
    return scale * dvec3(kAlpha * radial * p.x, kAlpha * radial * p.y,
                         -(kPi / 2.0) * std::cos(kPi * p.z / 2.0));
}

RegularGrid loadRegularGrid(const VolumeDesc& desc, const std::filesystem::path& sceneFile) {
    checkDims(desc, sceneFile);
    RegularGrid grid;
    grid.dims = desc.dims;
    grid.origin = desc.origin;
    grid.spacing = desc.spacing;
    if (desc.source == VolumeSource::Raw) {
        readRaw(desc, sceneFile, grid);
    } else {
        grid.values.resize(size_t(desc.dims.x) * desc.dims.y * desc.dims.z);
        for (uint32_t k = 0; k < desc.dims.z; ++k)
            for (uint32_t j = 0; j < desc.dims.y; ++j)
                for (uint32_t i = 0; i < desc.dims.x; ++i)
                    grid.values[grid.index(i, j, k)] = float(marschnerLobb(grid.position(i, j, k)));
    }
    const auto [lo, hi] = std::minmax_element(grid.values.begin(), grid.values.end());
    grid.minValue = double(*lo);
    grid.maxValue = double(*hi);
    return grid;
}

dvec2 transferRange(const VolumeDesc& desc, const RegularGrid& grid) {
    if (desc.range) return *desc.range;
    if (grid.minValue < grid.maxValue) return {grid.minValue, grid.maxValue};
    return {grid.minValue - 0.5, grid.maxValue + 0.5};
}

void resolveCamera(CameraDesc& camera, const RegularGrid& grid) { resolveCamera(camera, grid.box()); }

void resolveCamera(CameraDesc& camera, const Box& box) {
    if (!camera.target) camera.target = 0.5 * (box.lo + box.hi);
    if (!camera.eye) {
        const double halfDiagonal = 0.5 * glm::length(box.hi - box.lo);
        const double d = 1.1 * halfDiagonal / std::sin(glm::radians(camera.fov) / 2.0);
        camera.eye = *camera.target + d * glm::normalize(dvec3(1.0, -1.6, 0.8));
    }
    const dvec3 forward = *camera.target - *camera.eye;
    if (forward == dvec3(0.0))
        fail("[camera] eye and target must differ (both are ", formatVec(*camera.eye), ")");
    if (camera.up == dvec3(0.0)) fail("[camera] up must not be zero");
    if (glm::length(glm::cross(glm::normalize(forward), glm::normalize(camera.up))) < 1e-6)
        fail("[camera] up = ", formatVec(camera.up),
             " is parallel to the view direction target - eye = ", formatVec(forward),
             "; choose another up");
}

}  // namespace vmls
