// Raw sample files, decoded independently of the host's byte order.
#include "volume/raw_volume.h"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/error.h"

namespace vmls {
namespace {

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

}  // namespace

RegularGrid readRawVolume(const VolumeParams& desc, const std::filesystem::path& sceneFile) {
    return readRawVolumeBox(desc, sceneFile, glm::uvec3(0u), glm::max(desc.dims, glm::uvec3(1u)) - glm::uvec3(1u));
}

RegularGrid readRawVolumeBox(const VolumeParams& desc, const std::filesystem::path& sceneFile,
                             const glm::uvec3& lo, const glm::uvec3& hi) {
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
    if (glm::any(glm::greaterThan(lo, hi)) || glm::any(glm::greaterThanEqual(hi, desc.dims)))
        fail("internal: a box of samples outside the grid of raw volume file '", path.string(), "'");

    RegularGrid grid;
    grid.dims = hi - lo + glm::uvec3(1u);
    grid.origin = desc.origin + dvec3(lo) * desc.spacing;
    grid.spacing = desc.spacing;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) fail("cannot open raw volume file '", path.string(), "': ", std::strerror(errno));
    // Whole rows of x; one read when the box is the whole grid.
    const bool whole = grid.dims == desc.dims;
    const size_t rowBytes = size_t(grid.dims.x) * sampleBytes;
    const size_t rows = whole ? 1 : size_t(grid.dims.y) * grid.dims.z;
    const size_t chunk = whole ? size_t(count) * sampleBytes : rowBytes;
    std::vector<unsigned char> bytes(chunk * rows);
    bool ok = true;
    for (size_t r = 0; r < rows && ok; ++r) {
        const uint64_t j = lo.y + r % grid.dims.y, k = lo.z + r / grid.dims.y;
        const uint64_t first = whole ? 0 : (k * desc.dims.y + j) * desc.dims.x + lo.x;
        ok = fseeko(f, off_t(desc.headerBytes + first * sampleBytes), SEEK_SET) == 0 &&
             std::fread(bytes.data() + r * chunk, 1, chunk, f) == chunk;
    }
    const int err = errno;
    std::fclose(f);
    if (!ok) fail("cannot read raw volume file '", path.string(), "': ", std::strerror(err));

    const size_t n = size_t(grid.dims.x) * grid.dims.y * grid.dims.z;
    grid.values.resize(n);
    for (size_t i = 0; i < n; ++i)
        grid.values[i] = float(decode(bytes.data() + i * sampleBytes, desc.dtype, desc.bigEndian));
    grid.checkFinite(cat("raw volume file '", path.string(), "'"));
    grid.updateValueRange();
    return grid;
}

}  // namespace vmls
