#include "mesh/plot3d.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/file_bytes.h"

namespace fs = std::filesystem;

namespace vmls {

namespace {

constexpr double kGamma = 1.4;  // ratio of specific heats (air), PLOT3D's convention
// Mesh vertices are uint32; a header that claims more points is a misread, not a grid.
constexpr uint64_t kMaxPoints = uint64_t(1) << 31;
const char* const kQNames[5] = {"rho", "rho*u", "rho*v", "rho*w", "rho*E"};

/// Reads int32 and reals of one byte order from a file's bytes (positions checked by callers).
struct Decoder {
    const std::string& data;
    bool big;

    uint64_t bits(size_t pos, int bytes) const {
        const auto* p = reinterpret_cast<const unsigned char*>(data.data()) + pos;
        uint64_t v = 0;
        for (int i = 0; i < bytes; ++i) v = v << 8 | p[big ? i : bytes - 1 - i];
        return v;
    }
    uint32_t u32(size_t pos) const { return uint32_t(bits(pos, 4)); }
    int32_t i32(size_t pos) const { return int32_t(u32(pos)); }
    double real(size_t pos, bool dbl) const {
        return dbl ? std::bit_cast<double>(bits(pos, 8)) : double(std::bit_cast<float>(u32(pos)));
    }
};

/// The start of a file read one way: byte order, record markers, a block count, the dims of
/// each block, and where the data begins.
struct Header {
    bool big = true, records = false, blockCount = false;
    std::vector<uvec3> dims;
    size_t bytes = 0;
};

/// The header under one reading, or nullopt when its markers disagree, the file ends inside it,
/// or a dimension is < 1 or the points would exceed kMaxPoints.
std::optional<Header> parseHeader(const std::string& d, bool big, bool records, bool blockCount) {
    Decoder r{d, big};
    size_t pos = 0;
    uint64_t blocks = 1;
    if (blockCount) {
        if (records) {
            if (d.size() < 12 || r.u32(0) != 4 || r.u32(8) != 4) return {};
            blocks = r.u32(4);
            pos = 12;
        } else {
            if (d.size() < 4) return {};
            blocks = r.u32(0);
            pos = 4;
        }
        if (blocks < 1) return {};
    }
    const uint64_t dimBytes = 12 * blocks;
    if (records) {
        if (pos + dimBytes + 8 > d.size() || r.u32(pos) != dimBytes ||
            r.u32(pos + 4 + dimBytes) != dimBytes)
            return {};
        pos += 4;
    } else if (pos + dimBytes > d.size()) {
        return {};
    }
    Header h{big, records, blockCount, {}, 0};
    uint64_t total = 0;
    for (uint64_t b = 0; b < blocks; ++b, pos += 12) {
        int32_t n[3] = {r.i32(pos), r.i32(pos + 4), r.i32(pos + 8)};
        if (n[0] < 1 || n[1] < 1 || n[2] < 1) return {};
        uint64_t plane = uint64_t(n[0]) * uint64_t(n[1]);  // < 2^62: no overflow before the test
        if (plane > kMaxPoints) return {};
        total += plane * uint64_t(n[2]);
        if (total > kMaxPoints) return {};
        h.dims.emplace_back(n[0], n[1], n[2]);
    }
    h.bytes = pos + (records ? 4 : 0);
    return h;
}

size_t pointCount(uvec3 n) { return size_t(n.x) * n.y * n.z; }

/// Bytes a file with header h takes in a layout (record markers included), without checking.
size_t expectedSize(const Header& h, bool solution, bool dbl, bool iblank) {
    const size_t real = dbl ? 8 : 4, marks = h.records ? 8 : 0;
    size_t size = h.bytes;
    for (uvec3 n : h.dims)
        size += solution ? marks + 4 * real + marks + 5 * pointCount(n) * real
                         : marks + pointCount(n) * (3 * real + (iblank ? 4 : 0));
    return size;
}

/// Where the data of a file with header h ends in a layout, or nullopt when the file is shorter
/// or a record marker disagrees with the record's length.
std::optional<size_t> dataEnd(const std::string& d, const Header& h, bool solution, bool dbl,
                              bool iblank) {
    Decoder r{d, h.big};
    const size_t real = dbl ? 8 : 4;
    size_t pos = h.bytes;
    auto record = [&](size_t len) {
        size_t marks = h.records ? 8 : 0;
        if (pos + len + marks > d.size()) return false;
        if (h.records && (r.u32(pos) != len || r.u32(pos + 4 + len) != len)) return false;
        pos += len + marks;
        return true;
    };
    for (uvec3 n : h.dims) {
        size_t count = pointCount(n);
        bool ok = solution ? record(4 * real) && record(5 * count * real)
                           : record(count * (3 * real + (iblank ? 4 : 0)));
        if (!ok) return {};
    }
    return pos;
}

bool zeroFrom(const std::string& d, size_t pos) {
    return d.find_first_not_of('\0', pos) == std::string::npos;
}

/// A file's detected layout.
struct Detected {
    Header h;
    bool dbl = false, iblank = false;
};

std::string endianName(bool big) { return big ? "big-endian" : "little-endian"; }
std::string dimsText(uvec3 n) { return cat(n.x, "x", n.y, "x", n.z); }

std::string dimsText(const std::vector<uvec3>& dims) {
    if (dims.size() == 1) return dimsText(dims[0]);
    std::string s = cat(dims.size(), " blocks ");
    for (size_t b = 0; b < dims.size() && b < 4; ++b) s += cat(b ? ", " : "", dimsText(dims[b]));
    return s + (dims.size() > 4 ? ", ..." : "");
}

/// Finds the layout of an xyz (solution = false) or q file from its header and exact size; a q
/// file may end in zero bytes. preferDbl orders the precisions tried (the grid's, for its q file).
/// Throws Error for a file that fits no layout (why, with the sizes; for a q file, by the reading
/// with the grid's dims `grid` when there is one).
Detected detect(const std::string& d, const fs::path& file, bool solution, bool preferDbl,
                const std::vector<uvec3>* grid = nullptr) {
    const std::string name = file.string();
    if (d.size() < 12)
        fail(name, ": too short for a PLOT3D header: the dimensions alone need 12 bytes, the file ",
             "has ", d.size());
    std::vector<Header> headers;
    for (bool big : {true, false})
        for (bool records : {true, false})
            for (bool blockCount : {true, false})
                if (auto h = parseHeader(d, big, records, blockCount)) headers.push_back(*h);

    // Exact sizes first; zero padding after a q file's data only when nothing fits exactly.
    for (bool padded : {false, true}) {
        if (padded && !solution) break;
        for (const Header& h : headers)
            for (bool dbl : {preferDbl, !preferDbl})
                for (bool iblank : {false, true}) {
                    if (solution && iblank) continue;
                    std::optional<size_t> end = dataEnd(d, h, solution, dbl, iblank);
                    if (!end || (*end != d.size() && !(padded && zeroFrom(d, *end)))) continue;
                    return {h, dbl, iblank};
                }
    }

    // The reading to explain the failure by: the one whose smallest layout is nearest the file's
    // size (a truncated multi-block file also reads as a small single block, far from its size).
    const Header* h = nullptr;
    size_t nearest = SIZE_MAX;
    for (const Header& c : headers) {
        if (grid && c.dims == *grid) {
            h = &c;
            break;
        }
        const size_t need = expectedSize(c, solution, false, false);
        const size_t off = need > d.size() ? need - d.size() : d.size() - need;
        if (off < nearest) {
            nearest = off;
            h = &c;
        }
    }
    if (!h) {
        Decoder be{d, true}, le{d, false};
        std::string asCount;
        const uint32_t count = std::min(be.u32(0), le.u32(0));
        if (count > 1 && 12 * uint64_t(count) + 4 > d.size())
            asCount = cat("; nor is it a block count: ", count, " blocks need ",
                          12 * uint64_t(count), " bytes of dimensions, the file has ", d.size());
        fail(name, ": implausible PLOT3D dimensions ", be.i32(0), "x", be.i32(4), "x", be.i32(8),
             " (read big-endian; little-endian: ", le.i32(0), "x", le.i32(4), "x", le.i32(8),
             "): each must be at least 1 and the grid at most ", kMaxPoints, " points", asCount);
    }
    const std::string dims = dimsText(h->dims);
    const std::string how = h->records ? " with Fortran record markers" : "";
    if (solution) {
        size_t need = expectedSize(*h, true, preferDbl, false);
        if (d.size() < need)
            fail(name, " is truncated: dims ", dims, " need ", need, " bytes (",
                 preferDbl ? "float64" : "float32", how, "), the file has ", d.size());
        if (h->records && !dataEnd(d, *h, true, preferDbl, false))
            fail(name, ": the Fortran record markers do not match dims ", dims);
        fail(name, ": nonzero bytes after the data: dims ", dims, " take ", need,
             " bytes, the file has ", d.size(), " and byte ", d.find_first_not_of('\0', need),
             " is not zero; only zero padding may follow the last q array");
    }
    size_t sizes[4] = {expectedSize(*h, false, false, false), expectedSize(*h, false, false, true),
                       expectedSize(*h, false, true, false), expectedSize(*h, false, true, true)};
    if (d.size() < sizes[0])
        fail(name, " is truncated: dims ", dims, " need ", sizes[0], " bytes, the file has ",
             d.size());
    fail(name, ": ", d.size(), " bytes fit no layout of dims ", dims, how, ": float32 needs ",
         sizes[0], ", float32 + iblank ", sizes[1], ", float64 ", sizes[2], ", float64 + iblank ",
         sizes[3], " (truncated, or data after the grid?)");
}

std::string describe(const Detected& f, bool solution) {
    std::string s = cat(endianName(f.h.big), " ", f.dbl ? "float64" : "float32");
    if (!solution) s += f.iblank ? ", iblank" : ", no iblank";
    if (f.h.records) s += ", fortran records";
    if (f.h.blockCount) s += ", block count";
    return s;
}

/// "(i, j, k) = (3, 1, 0)" of point p, after "block 2 " in a file of several blocks.
std::string pointText(size_t p, uvec3 n, uint32_t block = 1, size_t blocks = 1) {
    return cat(blocks > 1 ? cat("block ", block, " ") : std::string(), "(i, j, k) = (", p % n.x,
               ", ", p / n.x % n.y, ", ", p / (size_t(n.x) * n.y), ")");
}

}  // namespace

const std::vector<std::string>& plot3dVariables() {
    static const std::vector<std::string> names = {
        "density", "momentum_x", "momentum_y", "momentum_z", "energy", "velocity", "pressure",
        "mach"};
    return names;
}

namespace {

/// Where each block's record(s) start in a file of header h and a layout (markers included).
std::vector<size_t> blockStarts(const Header& h, bool solution, bool dbl, bool iblank) {
    const size_t real = dbl ? 8 : 4, marks = h.records ? 8 : 0;
    std::vector<size_t> starts;
    size_t pos = h.bytes;
    for (uvec3 n : h.dims) {
        starts.push_back(pos);
        pos += solution ? marks + 4 * real + marks + 5 * pointCount(n) * real
                        : marks + pointCount(n) * (3 * real + (iblank ? 4 : 0));
    }
    return starts;
}

}  // namespace

CurvilinearGrid readPlot3d(const fs::path& xyz, const fs::path& q, const std::string& variable,
                           uint32_t block) {
    const auto& names = plot3dVariables();
    size_t var = size_t(std::find(names.begin(), names.end(), variable) - names.begin());
    if (var == names.size()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        fail(q.string(), ": unknown PLOT3D variable '", variable, "'; use one of ", list);
    }

    const std::string xyzData = readFileBytes(xyz, "PLOT3D grid file"),
                      qData = readFileBytes(q, "PLOT3D q file");
    const Detected g = detect(xyzData, xyz, false, false);
    const Detected s = detect(qData, q, true, g.dbl, &g.h.dims);
    if (s.h.big != g.h.big)
        fail(q.string(), " is ", endianName(s.h.big), " but ", xyz.string(), " is ",
             endianName(g.h.big),
             "; both files of a PLOT3D data set must have the same byte order");
    const size_t blocks = g.h.dims.size();
    if (s.h.dims.size() != blocks)
        fail(q.string(), ": wrong block count: q file ", s.h.dims.size(), " block(s) but grid ",
             blocks, " (", xyz.string(), ")");
    for (size_t b = 0; b < blocks; ++b)
        if (s.h.dims[b] != g.h.dims[b])
            fail(q.string(), ": wrong dimensions: q file ",
                 blocks > 1 ? cat("block ", b + 1, " ") : std::string(), dimsText(s.h.dims[b]),
                 " but grid ", dimsText(g.h.dims[b]), " (", xyz.string(), ")");
    if (block > blocks)
        fail(xyz.string(), ": [volume] block = ", block, " but the file has ", blocks,
             " block(s); blocks are numbered from 1, and 0 reads every block");

    std::string format = "plot3d " + describe(g, false);
    if (describe(s, true) != describe(Detected{g.h, g.dbl, false}, true))
        format += "; q file " + describe(s, true);
    if (blocks > 1) format += cat(", ", blocks, " blocks");
    const std::vector<size_t> gStarts = blockStarts(g.h, false, g.dbl, g.iblank);
    const std::vector<size_t> qStarts = blockStarts(s.h, true, s.dbl, false);

    // One block b (0-based) of both files.
    auto readBlock = [&](size_t b) {
        CurvilinearGrid grid;
        grid.dims = g.h.dims[b];
        grid.block = uint32_t(b + 1);
        grid.fileBlocks = uint32_t(blocks);
        const size_t n = pointCount(grid.dims);
        auto where = [&](size_t p) { return pointText(p, grid.dims, grid.block, blocks); };

        // Grid: one record of X[N], Y[N], Z[N] and IBLANK int32[N].
        Decoder gr{xyzData, g.h.big};
        const size_t greal = g.dbl ? 8 : 4;
        size_t pos = gStarts[b] + (g.h.records ? 4 : 0);
        grid.points.resize(n);
        for (int a = 0; a < 3; ++a)
            for (size_t p = 0; p < n; ++p, pos += greal) grid.points[p][a] = gr.real(pos, g.dbl);
        if (g.iblank) {
            grid.blank.resize(n);
            for (size_t p = 0; p < n; ++p, pos += 4) grid.blank[p] = gr.i32(pos);
        }
        for (size_t p = 0; p < n; ++p) {
            if (!grid.used(p)) continue;
            for (int a = 0; a < 3; ++a)
                if (!std::isfinite(grid.points[p][a]))
                    fail(xyz.string(), ": point ", where(p), " has a non-finite ", "XYZ"[a],
                         " coordinate (", grid.points[p][a], ")");
        }

        // q: a record of fsmach, alpha, re, time, then one record of the 5 arrays.
        Decoder qr{qData, s.h.big};
        const size_t qreal = s.dbl ? 8 : 4;
        pos = qStarts[b] + (s.h.records ? 4 : 0);
        grid.mach = qr.real(pos, s.dbl);
        grid.alpha = qr.real(pos + qreal, s.dbl);
        grid.reynolds = qr.real(pos + 2 * qreal, s.dbl);
        grid.time = qr.real(pos + 3 * qreal, s.dbl);
        pos += 4 * qreal + (s.h.records ? 8 : 0);
        std::array<std::vector<double>, 5> qa;
        for (int a = 0; a < 5; ++a) {
            qa[a].resize(n);
            for (size_t p = 0; p < n; ++p, pos += qreal) {
                qa[a][p] = qr.real(pos, s.dbl);
                if (grid.used(p) && !std::isfinite(qa[a][p]))
                    fail(q.string(), ": point ", where(p), " has a non-finite ", kQNames[a], " (",
                         qa[a][p], ")");
            }
        }

        // Derived variables: velocity |rho u| / rho, pressure p = (gamma - 1)(rho E - |rho u|^2 /
        // (2 rho)), Mach |u| / c with the speed of sound c = sqrt(gamma p / rho).
        grid.values.resize(n);
        for (size_t p = 0; p < n; ++p) {
            const double rho = qa[0][p];
            const dvec3 m(qa[1][p], qa[2][p], qa[3][p]);
            if (var < 5) {
                grid.values[p] = qa[var][p];
                continue;
            }
            if (!(rho > 0.0)) {
                if (!grid.used(p)) continue;
                fail(q.string(), ": density ", rho, " at point ", where(p), " is not positive; ",
                     variable, " needs rho > 0");
            }
            const double speed = glm::length(m) / rho;
            const double pressure = (kGamma - 1.0) * (qa[4][p] - 0.5 * glm::dot(m, m) / rho);
            if (var > 5 && !(pressure > 0.0)) {
                if (!grid.used(p)) continue;
                fail(q.string(), ": pressure ", pressure, " at point ", where(p),
                     " is not positive (rho E ", qa[4][p], ", kinetic energy |rho u|^2 / 2 rho ",
                     0.5 * glm::dot(m, m) / rho, "); ", variable, " needs p > 0");
            }
            grid.values[p] = var == 5   ? speed
                             : var == 6 ? pressure
                                        : speed / std::sqrt(kGamma * pressure / rho);
        }
        return grid;
    };

    CurvilinearGrid grid = readBlock(block > 0 ? block - 1 : 0);
    if (block == 0)
        for (size_t b = 1; b < blocks; ++b) grid.moreBlocks.push_back(readBlock(b));
    grid.file = xyz;
    grid.solution = q;
    grid.valueName = variable;
    grid.format = format;
    size_t used = 0, total = 0;
    auto count = [&](const CurvilinearGrid& part) {
        total += part.points.size();
        for (size_t p = 0; p < part.points.size(); ++p) used += part.used(p) ? 1 : 0;
    };
    count(grid);
    for (const CurvilinearGrid& part : grid.moreBlocks) count(part);
    if (used == 0)
        fail(xyz.string(), ": IBLANK blanks all ", total, " points",
             block > 0 && blocks > 1 ? cat(" of block ", block) : std::string());
    return grid;
}

namespace {

/// Builds a PLOT3D file: int32 and reals in one byte order, records with Fortran markers.
struct Encoder {
    bool big, dbl, records;
    std::string bytes;

    void put(uint64_t v, int n) {
        for (int i = 0; i < n; ++i) {
            int shift = 8 * (big ? n - 1 - i : i);
            bytes += char((v >> shift) & 0xff);
        }
    }
    void i32(int64_t v) { put(uint32_t(int32_t(v)), 4); }
    void real(double v) {
        if (dbl)
            put(std::bit_cast<uint64_t>(v), 8);
        else
            put(std::bit_cast<uint32_t>(float(v)), 4);
    }
    void mark(size_t len) {
        if (records) i32(int64_t(len));
    }
    void save(const fs::path& file) const {
        std::ofstream out(file, std::ios::binary);
        out.write(bytes.data(), std::streamsize(bytes.size()));
        if (!out) fail("cannot write PLOT3D file ", file.string());
    }
};

void writeHeader(Encoder& e, const std::vector<Plot3dBlock>& blocks, bool blockCount) {
    if (blockCount || blocks.size() > 1) {
        e.mark(4);
        e.i32(int64_t(blocks.size()));
        e.mark(4);
    }
    e.mark(12 * blocks.size());
    for (const Plot3dBlock& b : blocks)
        for (int a = 0; a < 3; ++a) e.i32(b.dims[a]);
    e.mark(12 * blocks.size());
}

}  // namespace

void writePlot3d(const fs::path& xyz, const fs::path& q, const std::vector<Plot3dBlock>& blocks,
                 const Plot3dLayout& layout, double mach, double alpha, double re, double time) {
    const size_t real = layout.doublePrecision ? 8 : 4;
    if (blocks.empty()) fail(xyz.string(), ": writePlot3d got no blocks");
    Encoder e{layout.bigEndian, layout.doublePrecision, layout.fortranRecords, {}};
    writeHeader(e, blocks, layout.blockCount);
    for (const Plot3dBlock& b : blocks) {
        const size_t n = pointCount(b.dims);
        if (b.points.size() != n || (!b.blank.empty() && b.blank.size() != n))
            fail(xyz.string(), ": writePlot3d got ", b.points.size(), " points and ",
                 b.blank.size(), " IBLANK values for dims ", dimsText(b.dims));
        const size_t len = n * (3 * real + (layout.iblank ? 4 : 0));
        e.mark(len);
        for (int a = 0; a < 3; ++a)
            for (const dvec3& p : b.points) e.real(p[a]);
        if (layout.iblank)
            for (size_t p = 0; p < n; ++p) e.i32(b.blank.empty() ? 1 : b.blank[p]);
        e.mark(len);
    }
    e.save(xyz);
    if (q.empty()) return;

    Encoder f{layout.bigEndian, layout.doublePrecision, layout.fortranRecords, {}};
    writeHeader(f, blocks, layout.blockCount);
    for (const Plot3dBlock& b : blocks) {
        const size_t n = pointCount(b.dims);
        for (const auto& a : b.q)
            if (a.size() != n)
                fail(q.string(), ": writePlot3d got a q array of ", a.size(), " values for ", n,
                     " points");
        f.mark(4 * real);
        for (double v : {mach, alpha, re, time}) f.real(v);
        f.mark(4 * real);
        f.mark(5 * n * real);
        for (const auto& a : b.q)
            for (double v : a) f.real(v);
        f.mark(5 * n * real);
    }
    f.save(q);
}

void writePlot3d(const fs::path& xyz, const fs::path& q, uvec3 dims,
                 const std::vector<dvec3>& points, const std::vector<int32_t>& blank,
                 const std::array<std::vector<double>, 5>& qArrays, const Plot3dLayout& layout,
                 double mach, double alpha, double re, double time) {
    writePlot3d(xyz, q, {Plot3dBlock{dims, points, blank, qArrays}}, layout, mach, alpha, re,
                time);
}

}  // namespace vmls
