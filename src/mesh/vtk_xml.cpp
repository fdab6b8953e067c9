// VTK XML data sets: pugixml parses the document, the appended section is cut out first (it is
// raw bytes, not XML), and each DataArray is decoded from text, base64 or raw bytes through VTK's
// block header and zlib, LZ4 or LZMA into doubles.
#include "mesh/vtk_xml.h"

#include <lz4.h>
#include <lzma.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <pugixml.hpp>

#include "core/error.h"
#include "core/file_bytes.h"
#include "mesh/cells.h"

namespace fs = std::filesystem;

namespace vmls {

namespace {

constexpr std::string_view kAppendedOpen = "<AppendedData";
constexpr std::string_view kAppendedClose = "</AppendedData>";
// Per-axis point count of a grid, as the legacy reader allows for DIMENSIONS.
constexpr long long kMaxDim = 65536;
constexpr uint64_t kLzmaMemory = uint64_t(512) << 20;

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

struct TypeInfo {
    const char* name;
    Scalar scalar;
    size_t size;
};
constexpr std::array<TypeInfo, 10> kTypes{{{"Int8", Scalar::Int8, 1},
                                           {"UInt8", Scalar::UInt8, 1},
                                           {"Int16", Scalar::Int16, 2},
                                           {"UInt16", Scalar::UInt16, 2},
                                           {"Int32", Scalar::Int32, 4},
                                           {"UInt32", Scalar::UInt32, 4},
                                           {"Int64", Scalar::Int64, 8},
                                           {"UInt64", Scalar::UInt64, 8},
                                           {"Float32", Scalar::Float32, 4},
                                           {"Float64", Scalar::Float64, 8}}};

/// Reads `size` bytes (1, 2, 4 or 8) as an unsigned integer in the file's byte order.
uint64_t loadUnsigned(const unsigned char* p, size_t size, bool bigEndian) {
    uint64_t v = 0;
    for (size_t i = 0; i < size; ++i) {
        const size_t shift = 8 * (bigEndian ? size - 1 - i : i);
        v |= uint64_t(p[i]) << shift;
    }
    return v;
}

double loadValue(const unsigned char* p, const TypeInfo& t, bool bigEndian) {
    const uint64_t u = loadUnsigned(p, t.size, bigEndian);
    switch (t.scalar) {
        case Scalar::Int8: return double(int8_t(uint8_t(u)));
        case Scalar::UInt8: return double(uint8_t(u));
        case Scalar::Int16: return double(int16_t(uint16_t(u)));
        case Scalar::UInt16: return double(uint16_t(u));
        case Scalar::Int32: return double(int32_t(uint32_t(u)));
        case Scalar::UInt32: return double(uint32_t(u));
        case Scalar::Int64: return double(int64_t(u));
        case Scalar::UInt64: return double(u);
        case Scalar::Float32: return double(std::bit_cast<float>(uint32_t(u)));
        case Scalar::Float64: return std::bit_cast<double>(u);
    }
    return 0.0;
}

/// a * b, or false when it does not fit in size_t.
bool mulFits(size_t a, size_t b, size_t& out) {
    if (a != 0 && b > std::numeric_limits<size_t>::max() / a) return false;
    out = a * b;
    return true;
}

/// A stream of decoded bytes: raw bytes of the appended section, or base64 text (inline or
/// appended). Base64 is decoded a quartet at a time, and a padded quartet may be followed by more:
/// VTK encodes a compressed array's block header and its blocks separately.
class ByteSource {
public:
    ByteSource(std::string_view bytes, bool base64) : m_in(bytes), m_base64(base64) {}

    /// An upper bound of the bytes left (what the text can still hold).
    size_t bound() const {
        const size_t left = m_in.size() - m_pos;
        return (m_base64 ? left / 4 * 3 : left) + m_pendingCount;
    }

    /// Appends the next n bytes to out; false when the data ends first. Throws for a character
    /// that is not base64.
    bool read(size_t n, std::vector<unsigned char>& out, const std::string& where) {
        if (n > bound()) return false;
        out.reserve(out.size() + n);
        if (!m_base64) {
            const auto* p = reinterpret_cast<const unsigned char*>(m_in.data() + m_pos);
            out.insert(out.end(), p, p + n);
            m_pos += n;
            return true;
        }
        while (n > 0) {
            if (m_pendingCount > 0) {
                const size_t k = std::min(n, m_pendingCount);
                out.insert(out.end(), m_pending.begin() + long(m_pendingAt),
                           m_pending.begin() + long(m_pendingAt + k));
                m_pendingAt += k;
                m_pendingCount -= k;
                n -= k;
                continue;
            }
            if (!decodeQuartet(where)) return false;
        }
        return true;
    }

private:
    static int sextet(char c) {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    }

    bool decodeQuartet(const std::string& where) {
        std::array<int, 4> s{};
        size_t got = 0, pad = 0;
        while (got < 4) {
            if (m_pos >= m_in.size()) return false;
            const char c = m_in[m_pos++];
            if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
            if (c == '=') {
                if (got < 2) fail(where, ": misplaced '=' in the base64 data");
                s[got++] = 0;
                ++pad;
                continue;
            }
            const int v = sextet(c);
            if (v < 0 || pad > 0)
                fail(where, ": the base64 data has the invalid character ",
                     v < 0 ? cat("code ", int(static_cast<unsigned char>(c))) : "after '='");
            s[got++] = v;
        }
        const uint32_t bits = uint32_t(s[0]) << 18 | uint32_t(s[1]) << 12 | uint32_t(s[2]) << 6 |
                              uint32_t(s[3]);
        m_pending = {static_cast<unsigned char>(bits >> 16),
                     static_cast<unsigned char>(bits >> 8), static_cast<unsigned char>(bits)};
        m_pendingAt = 0;
        m_pendingCount = 3 - pad;
        return true;
    }

    std::string_view m_in;
    size_t m_pos = 0;
    bool m_base64;
    std::array<unsigned char, 3> m_pending{};
    size_t m_pendingAt = 0, m_pendingCount = 0;
};

enum class Compressor { None, ZLib, LZ4, LZMA };

/// Everything the arrays of one file share.
struct XmlFile {
    std::string name;  // the path, for messages
    std::string bytes;
    pugi::xml_document doc;
    bool bigEndian = false;
    size_t headerSize = 4;
    Compressor compressor = Compressor::None;
    bool haveAppended = false, appendedBase64 = false;
    std::string_view appended;  // after the '_' up to </AppendedData>
    std::vector<std::string> encodings;  // as met: "ascii", "binary", "appended raw", ...
    bool compressedUsed = false;

    void noteEncoding(std::string e) {
        if (std::find(encodings.begin(), encodings.end(), e) == encodings.end())
            encodings.push_back(std::move(e));
    }
};

/// Appends one compressed block, which must inflate to exactly `size` bytes, to out. The output
/// grows with what the decoder really produces, never with what a header claims.
void decompressBlock(const XmlFile& f, const unsigned char* in, size_t inSize, size_t size,
                     std::vector<unsigned char>& out, const std::string& where) {
    const size_t start = out.size();
    std::array<unsigned char, 65536> chunk{};
    auto corrupt = [&](const std::string& why) {
        fail(where, ": a compressed block is corrupt (", why, ")");
    };
    auto take = [&](size_t produced) {
        if (out.size() - start + produced > size)
            corrupt(cat("it inflates to more than the ", size, " bytes its header gives"));
        out.insert(out.end(), chunk.begin(), chunk.begin() + long(produced));
    };
    if (f.compressor == Compressor::ZLib) {
        z_stream z{};
        if (inflateInit(&z) != Z_OK) fail(where, ": zlib could not start");
        z.next_in = const_cast<unsigned char*>(in);
        z.avail_in = 0;
        size_t fed = 0;
        int rc = Z_OK;
        while (rc != Z_STREAM_END) {
            if (z.avail_in == 0 && fed < inSize) {
                const size_t k = std::min<size_t>(inSize - fed, 1u << 30);
                z.next_in = const_cast<unsigned char*>(in + fed);
                z.avail_in = uInt(k);
                fed += k;
            }
            z.next_out = chunk.data();
            z.avail_out = uInt(chunk.size());
            rc = inflate(&z, Z_NO_FLUSH);
            const size_t produced = chunk.size() - z.avail_out;
            if (rc != Z_OK && rc != Z_STREAM_END && !(rc == Z_BUF_ERROR && produced > 0)) {
                const std::string msg = z.msg ? z.msg : rc == Z_BUF_ERROR ? "it ends early"
                                                                          : cat("zlib code ", rc);
                inflateEnd(&z);
                corrupt(cat("zlib: ", msg));
            }
            try {
                take(produced);
            } catch (...) {
                inflateEnd(&z);
                throw;
            }
        }
        inflateEnd(&z);
    } else if (f.compressor == Compressor::LZMA) {
        lzma_stream z = LZMA_STREAM_INIT;
        // VTK's presets need at most 64 MiB of dictionary; the limit keeps a forged header from
        // asking for gigabytes.
        if (lzma_stream_decoder(&z, kLzmaMemory, 0) != LZMA_OK)
            fail(where, ": liblzma could not start");
        z.next_in = in;
        z.avail_in = inSize;
        lzma_ret rc = LZMA_OK;
        while (rc != LZMA_STREAM_END) {
            z.next_out = chunk.data();
            z.avail_out = chunk.size();
            rc = lzma_code(&z, LZMA_FINISH);
            const size_t produced = chunk.size() - z.avail_out;
            if (rc != LZMA_OK && rc != LZMA_STREAM_END) {
                lzma_end(&z);
                corrupt(rc == LZMA_BUF_ERROR      ? std::string("lzma: it ends early")
                        : rc == LZMA_MEMLIMIT_ERROR ? cat("lzma: it needs more than ",
                                                          kLzmaMemory >> 20, " MiB to decode")
                                                    : cat("lzma error ", int(rc)));
            }
            try {
                take(produced);
            } catch (...) {
                lzma_end(&z);
                throw;
            }
        }
        lzma_end(&z);
    } else {
        // LZ4 blocks (no frame) need the whole output at once; one input byte expands to at most
        // 255 output bytes, which bounds what a header may claim.
        if (size / 255 > inSize + 16)
            corrupt(cat("its header gives ", size, " bytes, more than LZ4 makes of ", inSize));
        if (size > size_t(std::numeric_limits<int>::max()) ||
            inSize > size_t(std::numeric_limits<int>::max()))
            fail(where, ": an LZ4 block over 2 GiB");
        out.resize(start + size);
        const int n = LZ4_decompress_safe(reinterpret_cast<const char*>(in),
                                          reinterpret_cast<char*>(out.data() + start), int(inSize),
                                          int(size));
        if (n < 0) corrupt("lz4: malformed data");
        out.resize(start + size_t(n));
    }
    if (out.size() - start != size)
        corrupt(cat("it inflates to ", out.size() - start, " bytes, its header gives ", size));
}

/// The bytes of a binary (base64 or appended) array: VTK's header (the byte count, or for
/// compressed data the block count, block size, last block size and compressed sizes) and the
/// data after it. `expected` is the byte count the array must have.
std::vector<unsigned char> readBinary(XmlFile& f, ByteSource& src, size_t expected,
                                      const std::string& where) {
    std::vector<unsigned char> head;
    auto headerValue = [&](size_t i) {
        return loadUnsigned(head.data() + i * f.headerSize, f.headerSize, f.bigEndian);
    };
    auto ends = [&](const char* what) {
        fail(where, ": the data ends inside ", what, " (the file is truncated or an offset is wrong)");
    };
    std::vector<unsigned char> out;
    if (f.compressor == Compressor::None) {
        if (!src.read(f.headerSize, head, where)) ends("the array's header");
        const uint64_t n = headerValue(0);
        if (n != expected)
            fail(where, ": the header gives ", n, " bytes, the array needs ", expected);
        if (!src.read(size_t(n), out, where))
            fail(where, ": the header gives ", n, " bytes, but only ", src.bound(), " follow");
        return out;
    }
    f.compressedUsed = true;
    if (!src.read(3 * f.headerSize, head, where)) ends("the compression header");
    const uint64_t blocks = headerValue(0), blockSize = headerValue(1), lastSize = headerValue(2);
    if (blocks > src.bound() / f.headerSize)
        fail(where, ": the compression header gives ", blocks, " blocks, more than the ",
             src.bound(), " bytes left can hold");
    if (!src.read(size_t(blocks) * f.headerSize, head, where)) ends("the compression header");
    if (blocks > 0 && (blockSize == 0 || lastSize > blockSize))
        fail(where, ": the compression header gives block size ", blockSize,
             " and last block size ", lastSize);
    // The uncompressed total: every block full but the last, which is lastSize when not 0.
    uint64_t total = 0;
    if (blocks > 0) {
        const uint64_t last = lastSize == 0 ? blockSize : lastSize;
        if (blockSize > 0 && blocks - 1 > (UINT64_MAX - last) / blockSize)
            fail(where, ": the compression header gives an absurd size");
        total = (blocks - 1) * blockSize + last;
    }
    if (total != expected)
        fail(where, ": the compression header gives ", total, " bytes, the array needs ", expected);
    std::vector<unsigned char> block;
    for (uint64_t b = 0; b < blocks; ++b) {
        const uint64_t csize = headerValue(3 + b);
        if (csize > src.bound())
            fail(where, ": block ", b, " is ", csize, " bytes compressed, but only ", src.bound(),
                 " follow");
        block.clear();
        if (!src.read(size_t(csize), block, where)) ends("a compressed block");
        const uint64_t usize = b + 1 == blocks && lastSize != 0 ? lastSize : blockSize;
        decompressBlock(f, block.data(), block.size(), size_t(usize), out, where);
    }
    return out;
}

/// One DataArray's values as doubles, `tuples` x its components; the array must have exactly
/// that many.
struct Array {
    std::string name;
    size_t components = 1;
    const TypeInfo* type = nullptr;
    std::vector<double> data;
};

const TypeInfo* typeOf(pugi::xml_node a, const std::string& where) {
    const std::string t = a.attribute("type").as_string();
    for (const auto& k : kTypes)
        if (t == k.name) return &k;
    fail(where, ": type '", t, "' is not one vmls reads (Int8 .. UInt64, Float32, Float64)");
}

size_t componentsOf(pugi::xml_node a, const std::string& where) {
    const pugi::xml_attribute c = a.attribute("NumberOfComponents");
    if (!c) return 1;
    long long n = 0;
    const std::string s = c.as_string();
    auto r = std::from_chars(s.data(), s.data() + s.size(), n);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || n < 1 || n > 1024)
        fail(where, ": NumberOfComponents='", s, "' must be 1 .. 1024");
    return size_t(n);
}

std::string arrayWhere(const XmlFile& f, pugi::xml_node a, const std::string& role) {
    return cat(f.name, ": ", role, " DataArray '", a.attribute("Name").as_string(), "' (byte ",
               a.offset_debug(), ")");
}

Array readArray(XmlFile& f, pugi::xml_node a, size_t tuples, const std::string& role,
                size_t needComponents = 0) {
    const std::string where = arrayWhere(f, a, role);
    Array out;
    out.name = a.attribute("Name").as_string();
    out.type = typeOf(a, where);
    out.components = componentsOf(a, where);
    if (needComponents != 0 && out.components != needComponents)
        fail(where, ": has ", out.components, " components, ", needComponents, " are needed");
    size_t count = 0, bytes = 0;
    if (!mulFits(tuples, out.components, count) || !mulFits(count, out.type->size, bytes))
        fail(where, ": ", tuples, " tuples of ", out.components, " is an absurd size");
    const std::string format = a.attribute("format").as_string();
    if (format == "ascii") {
        f.noteEncoding("ascii");
        const std::string_view text = a.child_value();
        size_t pos = 0;
        while (true) {
            pos = text.find_first_not_of(" \t\r\n", pos);
            if (pos == std::string_view::npos) break;
            size_t end = text.find_first_of(" \t\r\n", pos);
            if (end == std::string_view::npos) end = text.size();
            std::string_view tok = text.substr(pos, end - pos);
            if (out.data.size() == count)
                fail(where, ": has more than the ", count, " values ", tuples, " tuples need");
            double v = 0;
            const char* b = tok.data();
            if (*b == '+') ++b;
            auto r = std::from_chars(b, tok.data() + tok.size(), v);
            if (r.ec != std::errc() || r.ptr != tok.data() + tok.size())
                fail(where, ": value ", out.data.size(), " '", tok.substr(0, 40),
                     "' is not a number");
            out.data.push_back(v);
            pos = end;
        }
        if (out.data.size() != count)
            fail(where, ": has ", out.data.size(), " values, ", tuples, " tuples of ",
                 out.components, " need ", count);
        return out;
    }
    std::vector<unsigned char> raw;
    if (format == "binary") {
        f.noteEncoding("binary");
        ByteSource src(a.child_value(), true);
        raw = readBinary(f, src, bytes, where);
    } else if (format == "appended") {
        if (!f.haveAppended) fail(where, ": is appended, but the file has no <AppendedData>");
        f.noteEncoding(f.appendedBase64 ? "appended base64" : "appended raw");
        const std::string off = a.attribute("offset").as_string();
        unsigned long long offset = 0;
        auto r = std::from_chars(off.data(), off.data() + off.size(), offset);
        if (off.empty() || r.ec != std::errc() || r.ptr != off.data() + off.size())
            fail(where, ": offset='", off, "' is not a byte offset");
        if (offset > f.appended.size())
            fail(where, ": offset ", offset, " is past the end of the appended data (",
                 f.appended.size(), " bytes; the file is truncated?)");
        ByteSource src(f.appended.substr(size_t(offset)), f.appendedBase64);
        raw = readBinary(f, src, bytes, where);
    } else {
        fail(where, ": format='", format, "' must be ascii, binary or appended");
    }
    out.data.resize(count);
    for (size_t i = 0; i < count; ++i)
        out.data[i] = loadValue(raw.data() + i * out.type->size, *out.type, f.bigEndian);
    return out;
}

/// Strict whitespace-separated numbers of an attribute; exactly n of them.
template <class T>
std::vector<T> attributeNumbers(const XmlFile& f, pugi::xml_node e, const char* attr, size_t n,
                                bool required) {
    const pugi::xml_attribute a = e.attribute(attr);
    if (!a) {
        if (required) fail(f.name, ": <", e.name(), "> has no ", attr, " attribute");
        return {};
    }
    std::vector<T> out;
    std::string_view s = a.as_string();
    size_t pos = 0;
    while ((pos = s.find_first_not_of(" \t\r\n", pos)) != std::string_view::npos) {
        size_t end = std::min(s.find_first_of(" \t\r\n", pos), s.size());
        std::string_view tok = s.substr(pos, end - pos);
        T v{};
        auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
        if (r.ec != std::errc() || r.ptr != tok.data() + tok.size() || out.size() == n)
            fail(f.name, ": <", e.name(), "> ", attr, "='", s.substr(0, 80), "' must be ", n,
                 " numbers");
        out.push_back(v);
        pos = end;
    }
    if (out.size() != n)
        fail(f.name, ": <", e.name(), "> ", attr, "='", s.substr(0, 80), "' must be ", n,
             " numbers");
    return out;
}

size_t attributeCount(const XmlFile& f, pugi::xml_node e, const char* attr) {
    const pugi::xml_attribute a = e.attribute(attr);
    if (!a) fail(f.name, ": <", e.name(), "> has no ", attr, " attribute");
    const std::string_view s = a.as_string();
    unsigned long long v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() ||
        v > std::numeric_limits<size_t>::max())
        fail(f.name, ": <", e.name(), "> ", attr, "='", s.substr(0, 40),
             "' is not a count (a whole number >= 0)");
    return size_t(v);
}

using Extent = std::array<long long, 6>;

Extent readExtent(const XmlFile& f, pugi::xml_node e, const char* attr) {
    const auto v = attributeNumbers<long long>(f, e, attr, 6, true);
    Extent x{};
    for (size_t a = 0; a < 3; ++a) {
        x[2 * a] = v[2 * a];
        x[2 * a + 1] = v[2 * a + 1];
        // Bounded first, so that the difference cannot overflow.
        constexpr long long kFar = 1ll << 40;
        const bool far = v[2 * a] < -kFar || v[2 * a] > kFar || v[2 * a + 1] < -kFar ||
                         v[2 * a + 1] > kFar;
        const long long n = far ? 0 : v[2 * a + 1] - v[2 * a] + 1;
        if (n < 1 || n > kMaxDim)
            fail(f.name, ": <", e.name(), "> ", attr, " '", e.attribute(attr).as_string(),
                 "' is not an extent of 1 .. ", kMaxDim, " points per axis");
    }
    return x;
}

glm::uvec3 extentDims(const Extent& e) {
    return {uint32_t(e[1] - e[0] + 1), uint32_t(e[3] - e[2] + 1), uint32_t(e[5] - e[4] + 1)};
}
size_t extentPoints(const Extent& e) {
    const glm::uvec3 d = extentDims(e);
    return size_t(d.x) * d.y * d.z;
}

/// The pieces of a data set element, at least one.
std::vector<pugi::xml_node> piecesOf(const XmlFile& f, pugi::xml_node set) {
    std::vector<pugi::xml_node> pieces;
    for (pugi::xml_node p : set.children("Piece")) pieces.push_back(p);
    if (pieces.empty()) fail(f.name, ": <", set.name(), "> has no <Piece>");
    return pieces;
}

std::string arrayNames(pugi::xml_node data) {
    std::string names;
    for (pugi::xml_node a : data.children("DataArray"))
        names += cat(names.empty() ? "" : ", ", a.attribute("Name").as_string());
    return names;
}

/// The name of the point array that gives the values (from the first piece).
std::string chooseArray(const XmlFile& f, pugi::xml_node piece, const MeshReadOptions& options) {
    const pugi::xml_node pd = piece.child("PointData");
    const std::string names = arrayNames(pd);
    if (!options.arrayName.empty()) {
        for (pugi::xml_node a : pd.children("DataArray"))
            if (options.arrayName == a.attribute("Name").as_string()) return options.arrayName;
        fail(f.name, ": no point array named '", options.arrayName, "' (it has: ",
             names.empty() ? std::string("none") : names, ")");
    }
    if (names.empty() && !pd.child("DataArray")) {
        const std::string cells = arrayNames(piece.child("CellData"));
        fail(f.name, ": has no point data arrays",
             cells.empty() ? std::string() : cat(" (only cell arrays: ", cells, ")"),
             "; vmls needs one value per point");
    }
    const std::string scalars = pd.attribute("Scalars").as_string();
    if (!scalars.empty())
        for (pugi::xml_node a : pd.children("DataArray"))
            if (scalars == a.attribute("Name").as_string()) return scalars;
    for (pugi::xml_node a : pd.children("DataArray"))
        if (componentsOf(a, arrayWhere(f, a, "point")) == 1) return a.attribute("Name").as_string();
    return pd.child("DataArray").attribute("Name").as_string();
}

pugi::xml_node findArray(const XmlFile& f, pugi::xml_node parent, const std::string& name,
                         const std::string& what) {
    for (pugi::xml_node a : parent.children("DataArray"))
        if (name == a.attribute("Name").as_string()) return a;
    fail(f.name, ": <Piece> (byte ", parent.parent().offset_debug(), ") has no ", what, " '", name,
         "'");
}

/// Values accumulated over the pieces: the chosen array's tuples, later reduced to one scalar.
struct Chosen {
    std::string name;
    size_t components = 0;
    const TypeInfo* type = nullptr;
};

Array readPointValues(XmlFile& f, pugi::xml_node piece, size_t tuples, Chosen& chosen) {
    pugi::xml_node a = findArray(f, piece.child("PointData"), chosen.name, "point array");
    Array arr = readArray(f, a, tuples, "point", chosen.components);
    if (chosen.components == 0) {
        chosen.components = arr.components;
        chosen.type = arr.type;
    }
    return arr;
}

/// Copies the tuples of a piece (extent pe, x fastest) into the whole (extent whole).
void placePiece(const Extent& whole, const Extent& pe, const std::vector<double>& src, size_t comps,
                std::vector<double>& dst, std::vector<char>& covered) {
    const glm::uvec3 wd = extentDims(whole), pd = extentDims(pe);
    for (uint32_t k = 0; k < pd.z; ++k)
        for (uint32_t j = 0; j < pd.y; ++j)
            for (uint32_t i = 0; i < pd.x; ++i) {
                const size_t s = (size_t(k) * pd.y + j) * pd.x + i;
                const size_t d = (size_t(pe[4] - whole[4] + k) * wd.y + size_t(pe[2] - whole[2] + j)) *
                                     wd.x + size_t(pe[0] - whole[0] + i);
                std::copy_n(src.begin() + long(s * comps), comps, dst.begin() + long(d * comps));
                covered[d] = 1;
            }
}

void checkInside(const XmlFile& f, const Extent& whole, const Extent& pe, pugi::xml_node piece) {
    for (size_t a = 0; a < 3; ++a)
        if (pe[2 * a] < whole[2 * a] || pe[2 * a + 1] > whole[2 * a + 1])
            fail(f.name, ": <Piece> (byte ", piece.offset_debug(), ") Extent '",
                 piece.attribute("Extent").as_string(), "' is outside the WholeExtent");
}

/// Turns the chosen array's tuples into mesh.values (magnitude for several components) and warns
/// once when a value is not exactly a float.
void setValues(XmlFile& f, TetMesh& mesh, const Chosen& c, std::vector<double>&& data) {
    const size_t nc = c.components, n = data.size() / nc;
    for (size_t i = 0; i < data.size(); ++i) {
        const double v = data[i];
        if (std::isfinite(v) && double(float(v)) != v) {
            std::cerr << "warning: " << f.name << ": point array '" << c.name << "' ("
                      << c.type->name << ") has values that are not exactly floats (the first: "
                      << cat(v) << " at point " << i / nc << "); vmls renders them as floats\n";
            break;
        }
    }
    mesh.valueName = nc == 1 ? c.name : "|" + c.name + "|";
    if (nc == 1) {
        mesh.values = std::move(data);
        return;
    }
    mesh.values.resize(n);
    for (size_t i = 0; i < n; ++i) {
        double s = 0;
        for (size_t k = 0; k < nc; ++k) s += data[i * nc + k] * data[i * nc + k];
        mesh.values[i] = std::sqrt(s);
    }
}

std::string compressorName(Compressor c) {
    switch (c) {
        case Compressor::ZLib: return "zlib";
        case Compressor::LZ4: return "lz4";
        case Compressor::LZMA: return "lzma";
        case Compressor::None: break;
    }
    return "";
}

/// Reads the document: the appended section cut out, the XML parsed, the VTKFile attributes.
void openFile(XmlFile& f, const fs::path& file) {
    f.name = file.string();
    f.bytes = readFileBytes(file, "VTK XML file");
    std::string_view all = f.bytes;
    std::string text;
    const size_t open = all.find(kAppendedOpen);
    std::string_view xml = all;
    size_t cutAt = all.size(), cutBytes = 0;  // the appended bytes left out of `xml`
    if (open != std::string_view::npos) {
        const size_t gt = all.find('>', open);
        if (gt == std::string_view::npos)
            fail(f.name, ": the <AppendedData> tag does not end (the file is truncated)");
        const size_t close = all.rfind(kAppendedClose);
        if (close == std::string_view::npos || close < gt)
            fail(f.name, ": <AppendedData> has no </AppendedData> (the file is truncated)");
        const size_t underscore = all.find_first_not_of(" \t\r\n", gt + 1);
        if (underscore >= close || all[underscore] != '_')
            fail(f.name, ": the appended data does not start with '_' as VTK writes it");
        f.haveAppended = true;
        f.appended = all.substr(underscore + 1, close - underscore - 1);
        text.reserve(gt + 1 + (all.size() - close));
        text.append(all.substr(0, gt + 1));
        text.append(all.substr(close));
        xml = text;
        cutAt = gt + 1;
        cutBytes = close - cutAt;
    }
    const pugi::xml_parse_result r =
        f.doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!r)
        fail(f.name, ": bad XML at byte ",
             size_t(r.offset) + (size_t(r.offset) >= cutAt ? cutBytes : 0), ": ", r.description());
    const pugi::xml_node root = f.doc.child("VTKFile");
    if (!root) fail(f.name, ": not a VTK XML file (no <VTKFile> element)");
    const std::string order = root.attribute("byte_order").as_string("LittleEndian");
    if (order == "BigEndian")
        f.bigEndian = true;
    else if (order != "LittleEndian")
        fail(f.name, ": byte_order='", order, "' must be LittleEndian or BigEndian");
    const std::string header = root.attribute("header_type").as_string("UInt32");
    if (header == "UInt64")
        f.headerSize = 8;
    else if (header != "UInt32")
        fail(f.name, ": header_type='", header, "' must be UInt32 or UInt64");
    const std::string comp = root.attribute("compressor").as_string();
    if (comp == "vtkZLibDataCompressor")
        f.compressor = Compressor::ZLib;
    else if (comp == "vtkLZ4DataCompressor")
        f.compressor = Compressor::LZ4;
    else if (comp == "vtkLZMADataCompressor")
        f.compressor = Compressor::LZMA;
    else if (!comp.empty())
        fail(f.name, ": compressor='", comp, "' is not one vmls reads (vtkZLibDataCompressor, "
             "vtkLZ4DataCompressor, vtkLZMADataCompressor)");
    if (f.haveAppended) {
        const pugi::xml_node ad = root.child("AppendedData");
        const std::string enc = ad.attribute("encoding").as_string();
        if (enc == "base64")
            f.appendedBase64 = true;
        else if (enc != "raw")
            fail(f.name, ": <AppendedData encoding='", enc, "'> must be raw or base64");
    }
}

/// Points of a piece (3 components) appended to mesh.points.
void readPoints(XmlFile& f, pugi::xml_node piece, size_t n, std::vector<double>& out) {
    const pugi::xml_node pts = piece.child("Points");
    const pugi::xml_node a = pts.child("DataArray");
    if (!a) fail(f.name, ": <Piece> (byte ", piece.offset_debug(), ") has no <Points> array");
    Array p = readArray(f, a, n, "Points", 3);
    out.insert(out.end(), p.data.begin(), p.data.end());
}

/// Structured pieces (ImageData, StructuredGrid, RectilinearGrid) assembled into the whole extent.
void readStructured(XmlFile& f, pugi::xml_node set, const std::string& type,
                    const MeshReadOptions& options, VtkDataset& out) {
    const Extent whole = readExtent(f, set, "WholeExtent");
    out.dims = extentDims(whole);
    const size_t n = extentPoints(whole);
    const auto pieces = piecesOf(f, set);
    Chosen chosen{chooseArray(f, pieces[0], options), 0, nullptr};
    const bool grid = type == "structured_grid";
    const bool rect = type == "rectilinear_grid";
    // Read every piece first: their arrays have been checked against their extents, so their
    // total bounds what the whole may allocate.
    struct Part {
        Extent e;
        Array values;
        std::vector<double> points;
        std::array<std::vector<double>, 3> coords;
    };
    std::vector<Part> parts;
    size_t total = 0;
    for (pugi::xml_node piece : pieces) {
        Part p;
        p.e = readExtent(f, piece, "Extent");
        checkInside(f, whole, p.e, piece);
        const size_t pn = extentPoints(p.e);
        p.values = readPointValues(f, piece, pn, chosen);
        if (grid) readPoints(f, piece, pn, p.points);
        if (rect) {
            const pugi::xml_node c = piece.child("Coordinates");
            size_t axis = 0;
            for (pugi::xml_node a : c.children("DataArray")) {
                if (axis == 3) break;
                const glm::uvec3 d = extentDims(p.e);
                p.coords[axis] = readArray(f, a, d[int(axis)], "Coordinates", 1).data;
                ++axis;
            }
            if (axis != 3)
                fail(f.name, ": <Piece> (byte ", piece.offset_debug(),
                     ") needs <Coordinates> with three DataArrays (x, y, z)");
        }
        total += pn;
        parts.push_back(std::move(p));
    }
    if (total < n)
        fail(f.name, ": the pieces hold ", total, " points, fewer than the WholeExtent's ", n);
    const size_t nc = chosen.components;
    std::vector<double> values, points;
    std::array<std::vector<double>, 3> coords;
    for (size_t a = 0; a < 3; ++a) coords[a].assign(out.dims[int(a)], 0.0);
    for (const Part& p : parts)
        if (rect)
            for (size_t a = 0; a < 3; ++a)
                std::copy(p.coords[a].begin(), p.coords[a].end(),
                          coords[a].begin() + (p.e[2 * a] - whole[2 * a]));
    if (parts.size() == 1 && parts[0].e == whole) {
        // The usual file: one piece, already in order; no second copy of a large volume.
        values = std::move(parts[0].values.data);
        points = std::move(parts[0].points);
    } else {
        values.assign(n * nc, 0.0);
        points.assign(grid ? 3 * n : 0, 0.0);
        std::vector<char> covered(n, 0), scratch(n, 0);
        for (const Part& p : parts) {
            placePiece(whole, p.e, p.values.data, nc, values, covered);
            if (grid) placePiece(whole, p.e, p.points, 3, points, scratch);
        }
        const auto hole = std::find(covered.begin(), covered.end(), 0);
        if (hole != covered.end())
            fail(f.name, ": no <Piece> covers point ", hole - covered.begin(), " of the WholeExtent");
    }
    parts.clear();
    TetMesh& mesh = out.mesh;
    setValues(f, mesh, chosen, std::move(values));
    for (size_t i = 0; i < n; ++i)
        if (!std::isfinite(mesh.values[i])) {
            const size_t x = i % out.dims.x, y = i / out.dims.x % out.dims.y,
                         z = i / out.dims.x / out.dims.y;
            fail(f.name, ": the value of point ", i, " (i, j, k = ", x, ", ", y, ", ", z, ") is ",
                 mesh.values[i]);
        }
    if (grid) {
        mesh.points.resize(n);
        for (size_t i = 0; i < n; ++i)
            mesh.points[i] = dvec3(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
    }
    if (rect) {
        mesh.points.reserve(n);
        for (uint32_t k = 0; k < out.dims.z; ++k)
            for (uint32_t j = 0; j < out.dims.y; ++j)
                for (uint32_t i = 0; i < out.dims.x; ++i)
                    mesh.points.emplace_back(coords[0][i], coords[1][j], coords[2][k]);
    }
    for (size_t i = 0; i < mesh.points.size(); ++i)
        for (int a = 0; a < 3; ++a)
            if (!std::isfinite(mesh.points[i][a]))
                fail(f.name, ": point ", i, " has the coordinate ", mesh.points[i][a]);
}

/// A cell array of a piece as non-negative integers (point ids, offsets, types).
std::vector<uint64_t> readIndices(XmlFile& f, pugi::xml_node cells, const char* name, size_t n,
                                  pugi::xml_node piece) {
    for (pugi::xml_node a : cells.children("DataArray"))
        if (std::string_view(a.attribute("Name").as_string()) == name) {
            Array arr = readArray(f, a, n, "Cells", 1);
            std::vector<uint64_t> out(n);
            for (size_t i = 0; i < n; ++i) {
                const double v = arr.data[i];
                if (!(v >= 0) || v > 9007199254740992.0 || v != std::floor(v))
                    fail(arrayWhere(f, a, "Cells"), ": entry ", i, " is ", v,
                         ", not an index (a whole number >= 0)");
                out[i] = uint64_t(v);
            }
            return out;
        }
    fail(f.name, ": <Piece> (byte ", piece.offset_debug(), ") <Cells> has no '", name, "' array");
}

void readUnstructured(XmlFile& f, pugi::xml_node set, bool poly, const MeshReadOptions& options,
                      VtkDataset& out) {
    const auto pieces = piecesOf(f, set);
    Chosen chosen{chooseArray(f, pieces[0], options), 0, nullptr};
    std::vector<double> points, values;
    VtkCells cells;
    bool onlyVertices = true;
    for (pugi::xml_node piece : pieces) {
        const size_t np = attributeCount(f, piece, "NumberOfPoints");
        const size_t base = points.size() / 3;
        readPoints(f, piece, np, points);
        Array v = readPointValues(f, piece, np, chosen);
        if (values.empty())
            values = std::move(v.data);
        else
            values.insert(values.end(), v.data.begin(), v.data.end());
        if (poly) {
            for (const char* k : {"NumberOfVerts", "NumberOfLines", "NumberOfStrips", "NumberOfPolys"})
                if (piece.attribute(k)) out.skippedCells += attributeCount(f, piece, k);
            continue;
        }
        const size_t nc = attributeCount(f, piece, "NumberOfCells");
        if (nc == 0) continue;
        const pugi::xml_node c = piece.child("Cells");
        if (!c) fail(f.name, ": <Piece> (byte ", piece.offset_debug(), ") has ", nc,
                     " cells but no <Cells>");
        const std::vector<uint64_t> offsets = readIndices(f, c, "offsets", nc, piece);
        const std::vector<uint64_t> types = readIndices(f, c, "types", nc, piece);
        // The connectivity's length is the last end offset (VTK writes end offsets, no 0).
        const std::vector<uint64_t> conn = readIndices(f, c, "connectivity", offsets.back(), piece);
        const uint64_t connBase = cells.connectivity.size();
        for (size_t i = 0; i < nc; ++i) {
            if (types[i] > 255) fail(f.name, ": cell ", cells.size(), " has type ", types[i]);
            cells.types.push_back(uint32_t(types[i]));
            cells.offsets.push_back(connBase + offsets[i]);
            if (types[i] != 1 && types[i] != 2) onlyVertices = false;
        }
        // Ids are the piece's own; one past its points would name a point of the next piece.
        for (uint64_t id : conn) {
            if (pieces.size() > 1 && id >= np)
                fail(f.name, ": <Piece> (byte ", piece.offset_debug(), ") has a cell with point id ",
                     id, ", but the piece has only ", np, " points");
            cells.connectivity.push_back(base + id);
        }
    }
    TetMesh& mesh = out.mesh;
    const size_t n = points.size() / 3;
    if (n == 0) fail(f.name, ": the data set has no points");
    mesh.points.resize(n);
    for (size_t i = 0; i < n; ++i)
        mesh.points[i] = dvec3(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
    setValues(f, mesh, chosen, std::move(values));
    if (!poly && cells.size() > 0) addVtkCells(mesh, cells, f.name);
    const bool scattered = poly || onlyVertices;
    if (options.validate) validate(mesh, !scattered);
}

}  // namespace

VtkDataset readVtkXml(const fs::path& file, const MeshReadOptions& options) {
    XmlFile f;
    openFile(f, file);
    const pugi::xml_node root = f.doc.child("VTKFile");
    const std::string xmlType = root.attribute("type").as_string();
    VtkDataset out;
    const pugi::xml_node set = root.child(xmlType.c_str());
    if (xmlType.empty() || !set)
        fail(f.name, ": <VTKFile type='", xmlType, "'> has no <", xmlType, "> element");
    if (xmlType == "ImageData") {
        out.type = "structured_points";
        const auto origin = attributeNumbers<double>(f, set, "Origin", 3, false);
        const auto spacing = attributeNumbers<double>(f, set, "Spacing", 3, false);
        const auto direction = attributeNumbers<double>(f, set, "Direction", 9, false);
        for (size_t i = 0; i < direction.size(); ++i)
            if (direction[i] != (i % 4 == 0 ? 1.0 : 0.0))
                fail(f.name, ": the ImageData's Direction '", set.attribute("Direction").as_string(),
                     "' is not the identity; vmls reads only axis-aligned grids");
        const Extent whole = readExtent(f, set, "WholeExtent");
        for (int a = 0; a < 3; ++a) {
            if (!origin.empty()) out.origin[a] = origin[size_t(a)];
            if (!spacing.empty()) out.spacing[a] = spacing[size_t(a)];
            if (!std::isfinite(out.origin[a]) || !std::isfinite(out.spacing[a]))
                fail(f.name, ": the ImageData's Origin and Spacing must be finite");
            out.origin[a] += double(whole[size_t(2 * a)]) * out.spacing[a];
        }
        readStructured(f, set, out.type, options, out);
    } else if (xmlType == "StructuredGrid") {
        out.type = "structured_grid";
        readStructured(f, set, out.type, options, out);
    } else if (xmlType == "RectilinearGrid") {
        out.type = "rectilinear_grid";
        readStructured(f, set, out.type, options, out);
    } else if (xmlType == "UnstructuredGrid") {
        out.type = "unstructured_grid";
        out.mesh.file = file;
        readUnstructured(f, set, false, options, out);
    } else if (xmlType == "PolyData") {
        out.type = "polydata";
        out.mesh.file = file;
        readUnstructured(f, set, true, options, out);
    } else {
        fail(f.name, ": VTKFile type '", xmlType, "' is not one vmls reads (ImageData, "
             "StructuredGrid, RectilinearGrid, UnstructuredGrid, PolyData)");
    }
    TetMesh& mesh = out.mesh;
    mesh.file = file;
    std::string enc;
    for (const auto& e : f.encodings) enc += (enc.empty() ? "" : "+") + e;
    mesh.format = cat("vtk xml ", xmlType, enc.empty() ? "" : " " + enc,
                      f.compressedUsed ? " " + compressorName(f.compressor) : "",
                      f.bigEndian ? " big-endian" : "");
    return out;
}

}  // namespace vmls
