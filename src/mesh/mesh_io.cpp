#include "mesh/mesh_io.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#define TETLIBRARY  // libtet is built with it: TetGen errors are thrown as int, never exit()
#include <tetgen.h>

#include "core/error.h"
#include "core/file_bytes.h"
#include "mesh/cells.h"
#include "mesh/vtk_xml.h"

namespace fs = std::filesystem;

namespace vmls {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

/// Strict number parsing: the whole token must be the number ("1.2.3", "1e", "abc" are errors).
bool parseDouble(std::string_view t, double& v) {
    if (t.empty()) return false;
    const char* b = t.data();
    if (*b == '+') ++b;  // from_chars rejects a leading '+', which text tables do use
    auto r = std::from_chars(b, t.data() + t.size(), v);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}
bool parseInt(std::string_view t, long long& v) {
    if (t.empty()) return false;
    const char* b = t.data();
    if (*b == '+') ++b;
    auto r = std::from_chars(b, t.data() + t.size(), v);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

/// A cursor over a legacy VTK file: whitespace-separated keywords and ASCII numbers with line
/// numbers, and raw big-endian blocks after a keyword line in BINARY files.
class VtkCursor {
public:
    VtkCursor(std::string data, fs::path file) : m_data(std::move(data)), m_file(std::move(file)) {}

    bool binary = false;

    /// "file:LINE" for ASCII, "file: byte N" for binary (line numbers mean nothing after a block).
    std::string where() const {
        return binary && m_sawBinary ? cat(m_file.string(), ": byte ", m_pos)
                                     : cat(m_file.string(), ":", m_line);
    }

    std::string line() {
        size_t e = m_data.find('\n', m_pos);
        if (e == std::string::npos) e = m_data.size();
        std::string l = m_data.substr(m_pos, e - m_pos);
        m_pos = std::min(m_data.size(), e + 1);
        ++m_line;
        if (!l.empty() && l.back() == '\r') l.pop_back();
        return l;
    }

    bool atEnd() {
        skipSpace();
        return m_pos >= m_data.size();
    }

    std::string_view word(const char* what) {
        skipSpace();
        if (m_pos >= m_data.size())
            fail(where(), ": unexpected end of file while reading ", what, " (truncated file?)");
        size_t b = m_pos;
        while (m_pos < m_data.size() && !std::isspace(static_cast<unsigned char>(m_data[m_pos])))
            ++m_pos;
        return std::string_view(m_data).substr(b, m_pos - b);
    }

    /// The next word without consuming it ("" at the end).
    std::string peek() {
        size_t pos = m_pos, line = m_line;
        skipSpace();
        std::string w;
        while (m_pos < m_data.size() && w.size() < 64 &&
               !std::isspace(static_cast<unsigned char>(m_data[m_pos])))
            w += m_data[m_pos++];
        m_pos = pos;
        m_line = line;
        return w;
    }

    /// The next word if it is on the current line ("" otherwise): optional trailing fields of a
    /// keyword line, which must not look into a binary block that follows.
    std::string peekSameLine() {
        size_t p = m_pos;
        while (p < m_data.size() && (m_data[p] == ' ' || m_data[p] == '\t')) ++p;
        std::string w;
        while (p < m_data.size() && w.size() < 64 &&
               !std::isspace(static_cast<unsigned char>(m_data[p])))
            w += m_data[p++];
        return w;
    }

    size_t count(const char* what) {
        std::string_view w = word(what);
        long long v = 0;
        if (!parseInt(w, v) || v < 0)
            fail(where(), ": malformed count '", w, "' for ", what, " (expected an integer >= 0)");
        return size_t(v);
    }

    /// Reads n numbers of VTK type `type` (ASCII text or big-endian binary) as doubles.
    void numbers(size_t n, const std::string& type, std::vector<double>& out, const char* what) {
        out.clear();
        if (binary) {
            size_t size = typeSize(type, what);
            startBinary();
            size_t left = m_data.size() - m_pos;
            if (n > left / size)
                fail(m_file.string(), ": truncated: ", what, " needs ", n, " x ", size,
                     " bytes from byte ", m_pos, ", but only ", left, " are left");
            out.resize(n);
            const unsigned char* p = reinterpret_cast<const unsigned char*>(m_data.data()) + m_pos;
            for (size_t i = 0; i < n; ++i, p += size) out[i] = decode(p, type);
            m_pos += n * size;
        } else {
            // Every number takes at least two bytes, so an absurd count fails here, not in resize.
            if (n > (m_data.size() - m_pos) / 2 + 1)
                fail(where(), ": truncated: ", what, " announces ", n, " numbers, but the file is ",
                     "too short for them");
            out.resize(n);
            bool integer = type != "float" && type != "double";
            for (size_t i = 0; i < n; ++i) {
                std::string_view w = word(what);
                double v = 0;
                if (!parseDouble(w, v) || (integer && std::isfinite(v) && v != std::floor(v)))
                    fail(where(), ": malformed number '", w, "' in ", what, " (expected ", type,
                         ")");
                out[i] = v;
            }
        }
    }

    /// Skips n strings of a string array (FIELD data: names, units): ASCII files hold one per
    /// line, binary files a length (1, 2, 4 or 8 big-endian bytes, the size in its top two bits)
    /// before each, as vtkDataWriter writes them.
    void skipStrings(size_t n, const char* what) {
        if (!binary) {
            line();  // the rest of the array's header line
            for (size_t i = 0; i < n; ++i) {
                if (m_pos >= m_data.size())
                    fail(where(), ": truncated: ", what, " ends after ", i, " of ", n, " strings");
                line();
            }
            return;
        }
        startBinary();
        const auto* p = reinterpret_cast<const unsigned char*>(m_data.data());
        for (size_t i = 0; i < n; ++i) {
            if (m_pos >= m_data.size())
                fail(m_file.string(), ": truncated: ", what, " ends after ", i, " of ", n,
                     " strings");
            const unsigned tag = p[m_pos] >> 6;
            const size_t bytes = tag == 3 ? 1 : tag == 2 ? 2 : tag == 1 ? 4 : 8;
            if (bytes > m_data.size() - m_pos)
                fail(m_file.string(), ": truncated: the length of string ", i, " of ", what);
            uint64_t length = p[m_pos] & (tag == 0 ? 0xffu : 0x3fu);
            for (size_t b = 1; b < bytes; ++b) length = length << 8 | p[m_pos + b];
            m_pos += bytes;
            if (length > m_data.size() - m_pos)
                fail(m_file.string(), ": truncated: string ", i, " of ", what, " needs ", length,
                     " bytes from byte ", m_pos, ", but only ", m_data.size() - m_pos,
                     " are left");
            m_pos += size_t(length);
        }
    }

    /// Skips to after the next empty line (a METADATA block ends with one).
    void skipBlock() {
        // The METADATA keyword's own line first, then INFORMATION lines until a blank one.
        line();
        while (m_pos < m_data.size()) {
            std::string l = line();
            if (l.find_first_not_of(" \t") == std::string::npos) return;
        }
    }

private:
    void skipSpace() {
        while (m_pos < m_data.size() && std::isspace(static_cast<unsigned char>(m_data[m_pos]))) {
            if (m_data[m_pos] == '\n') ++m_line;
            ++m_pos;
        }
    }
    /// Binary data starts right after the newline that ends the keyword line.
    void startBinary() {
        while (m_pos < m_data.size() && m_data[m_pos] != '\n') ++m_pos;
        if (m_pos < m_data.size()) ++m_pos;
        m_sawBinary = true;
    }
    size_t typeSize(const std::string& type, const char* what) const {
        if (type == "char" || type == "unsigned_char" || type == "bit") return 1;
        if (type == "short" || type == "unsigned_short") return 2;
        // VTK's legacy writer writes vtkIdType arrays as 32-bit ints (vtkDataWriter), whatever
        // the width of vtkIdType in the build that wrote them.
        if (type == "int" || type == "unsigned_int" || type == "float" || type == "vtkidtype")
            return 4;
        // "long" is written by the platform's sizeof(long); VTK's writers on LP64 systems (the
        // ones still writing it) use 8 bytes.
        if (type == "long" || type == "unsigned_long" || type == "double" ||
            type == "vtktypeint64" || type == "vtktypeuint64")
            return 8;
        fail(where(), ": unknown data type '", type, "' in ", what);
    }
    static double decode(const unsigned char* p, const std::string& type) {
        auto be = [&](int bytes) {
            uint64_t v = 0;
            for (int i = 0; i < bytes; ++i) v = v << 8 | p[i];
            return v;
        };
        if (type == "float") return double(std::bit_cast<float>(uint32_t(be(4))));
        if (type == "double") return std::bit_cast<double>(be(8));
        if (type == "char") return double(int8_t(p[0]));
        if (type == "unsigned_char" || type == "bit") return double(p[0]);
        if (type == "short") return double(int16_t(be(2)));
        if (type == "unsigned_short") return double(uint16_t(be(2)));
        if (type == "int" || type == "vtkidtype") return double(int32_t(be(4)));
        if (type == "unsigned_int") return double(uint32_t(be(4)));
        if (type == "unsigned_long" || type == "vtktypeuint64") return double(be(8));
        return double(int64_t(be(8)));
    }

    std::string m_data;
    fs::path m_file;
    size_t m_pos = 0;
    size_t m_line = 1;
    bool m_sawBinary = false;
};

/// At most 40 bytes of `word` with anything but printable ASCII as \xNN: a keyword read where
/// binary data is (a block of the wrong length) stays readable in a message.
std::string printable(std::string_view word) {
    std::string out;
    for (char ch : word.substr(0, 40)) {
        const auto c = static_cast<unsigned char>(ch);
        if (c >= 0x20 && c < 0x7f) {
            out += ch;
        } else {
            char buffer[8];
            std::snprintf(buffer, sizeof buffer, "\\x%02x", unsigned(c));
            out += buffer;
        }
    }
    if (word.size() > 40) out += "...";
    return out;
}

struct VtkArray {
    std::string name;
    std::string kind;  // SCALARS, FIELD, VECTORS, ...
    size_t components = 1;
    std::vector<double> data;
};

}  // namespace

VtkDataset readVtkDataset(const fs::path& file, const MeshReadOptions& options) {
    VtkCursor in(readFileBytes(file, "mesh file"), file);
    const std::string name = file.string();
    std::string magic = in.line();
    if (magic.rfind("# vtk DataFile", 0) != 0)
        fail(name, ": not a legacy VTK file (the first line is not '# vtk DataFile Version ...')");
    in.line();  // title
    // The encoding is the next word, as VTK reads it: version 1.0 files (ironProt.vtk) put blank
    // lines around it.
    std::string enc = in.atEnd() ? "" : lower(std::string(in.word("ASCII or BINARY")));
    if (enc == "binary")
        in.binary = true;
    else if (enc != "ascii")
        fail(in.where(), ": the encoding must be ASCII or BINARY, not '", printable(enc), "'");
    if (lower(std::string(in.word("DATASET"))) != "dataset")
        fail(in.where(), ": expected DATASET UNSTRUCTURED_GRID");
    std::string type = lower(std::string(in.word("the dataset type")));
    const bool structuredPoints = type == "structured_points";
    const bool rectilinear = type == "rectilinear_grid";
    if (type != "unstructured_grid" && type != "polydata" && !structuredPoints && !rectilinear &&
        type != "structured_grid")
        fail(in.where(), ": DATASET ", type, " is not a legacy VTK data set vmls knows "
             "(UNSTRUCTURED_GRID, POLYDATA, STRUCTURED_POINTS, STRUCTURED_GRID, RECTILINEAR_GRID)");
    VtkDataset out;
    out.type = type;
    bool haveDims = false;
    std::array<std::vector<double>, 3> coordinates;  // rectilinear: X, Y, Z_COORDINATES
    // Header values of structured data sets are text even in BINARY files.
    auto textNumber = [&](const char* what) {
        std::string_view w = in.word(what);
        double v = 0.0;
        if (!parseDouble(w, v) || !std::isfinite(v))
            fail(in.where(), ": malformed number '", w, "' for ", what);
        return v;
    };

    std::vector<double> points, cells, offsets, connectivity, cellTypes;
    bool haveCells = false, newCells = false, haveTypes = false, havePoints = false;
    size_t nPoints = 0, nCells = 0;
    std::vector<VtkArray> pointArrays;
    enum { None, PointData, CellData } target = None;
    size_t targetCount = 0;
    std::vector<double> scratch;

    auto readArray = [&](VtkArray a, size_t tuples, const std::string& dtype) {
        std::string what = cat(a.kind, " ", a.name);
        in.numbers(tuples * a.components, lower(dtype), a.data, what.c_str());
        if (target == PointData) pointArrays.push_back(std::move(a));
    };

    // VTK 5.1 layout of a cell list: OFFSETS (a entries) and CONNECTIVITY (b entries) arrays.
    auto readCellArrays = [&](size_t a, size_t b, std::vector<double>& offs,
                              std::vector<double>& conn) {
        in.word("OFFSETS");
        std::string t = lower(std::string(in.word("the OFFSETS type")));
        in.numbers(a, t, offs, "OFFSETS");
        if (lower(std::string(in.word("CONNECTIVITY"))) != "connectivity")
            fail(in.where(), ": expected CONNECTIVITY after OFFSETS");
        t = lower(std::string(in.word("the CONNECTIVITY type")));
        in.numbers(b, t, conn, "CONNECTIVITY");
    };

    while (!in.atEnd()) {
        std::string key = lower(std::string(in.word("a keyword")));
        if (key == "dimensions") {
            for (int a = 0; a < 3; ++a) {
                const size_t n = in.count("DIMENSIONS");
                if (n < 1 || n > 65536)
                    fail(in.where(), ": DIMENSIONS ", n, " must be in [1, 65536]");
                out.dims[a] = uint32_t(n);
            }
            haveDims = true;
        } else if (key == "spacing" || key == "aspect_ratio") {
            for (int a = 0; a < 3; ++a) out.spacing[a] = textNumber("SPACING");
        } else if (key == "origin") {
            for (int a = 0; a < 3; ++a) out.origin[a] = textNumber("ORIGIN");
        } else if (key == "x_coordinates" || key == "y_coordinates" || key == "z_coordinates") {
            const int a = key[0] - 'x';
            const size_t n = in.count("the coordinate count");
            std::string t = lower(std::string(in.word("the coordinate type")));
            in.numbers(n, t, coordinates[size_t(a)], key == "x_coordinates"   ? "X_COORDINATES"
                                                     : key == "y_coordinates" ? "Y_COORDINATES"
                                                                              : "Z_COORDINATES");
        } else if (key == "vertices" || key == "lines" || key == "polygons" ||
                   key == "triangle_strips") {
            // Polydata cells: the points are the samples, the cells are not used.
            size_t a = in.count("the cell count"), b = in.count("the cell list size");
            if (lower(in.peek()) == "offsets") {
                readCellArrays(a, b, scratch, scratch);
                out.skippedCells += a > 0 ? a - 1 : 0;
            } else {
                in.numbers(b, "int", scratch, "the cell list");
                out.skippedCells += a;
            }
        } else if (key == "points") {
            nPoints = in.count("the POINTS count");
            std::string t = lower(std::string(in.word("the POINTS type")));
            if (3 * nPoints / 3 != nPoints) fail(in.where(), ": POINTS count too large");
            in.numbers(3 * nPoints, t, points, "POINTS");
            havePoints = true;
        } else if (key == "cells") {
            size_t a = in.count("the CELLS count"), b = in.count("the CELLS size");
            haveCells = true;
            if (lower(in.peek()) == "offsets") {
                newCells = true;
                readCellArrays(a, b, offsets, connectivity);
                nCells = a > 0 ? a - 1 : 0;
            } else {
                nCells = a;
                in.numbers(b, "int", cells, "CELLS");
            }
        } else if (key == "cell_types") {
            size_t n = in.count("the CELL_TYPES count");
            in.numbers(n, "int", cellTypes, "CELL_TYPES");
            haveTypes = true;
        } else if (key == "point_data" || key == "cell_data") {
            target = key == "point_data" ? PointData : CellData;
            targetCount =
                in.count(key == "point_data" ? "the POINT_DATA count" : "the CELL_DATA count");
            if (target == PointData && havePoints && targetCount != nPoints)
                fail(in.where(), ": POINT_DATA ", targetCount, " does not match POINTS ", nPoints);
            const size_t gridPoints = size_t(out.dims.x) * out.dims.y * out.dims.z;
            if (target == PointData && haveDims && targetCount != gridPoints)
                fail(in.where(), ": POINT_DATA ", targetCount, " does not match DIMENSIONS ",
                     out.dims.x, " x ", out.dims.y, " x ", out.dims.z);
        } else if (key == "scalars") {
            if (target == None) fail(in.where(), ": SCALARS before POINT_DATA or CELL_DATA");
            VtkArray a{std::string(in.word("the SCALARS name")), "SCALARS", 1, {}};
            std::string t(in.word("the SCALARS type"));
            std::string next = in.peekSameLine();
            long long comps = 0;
            if (parseInt(next, comps)) {
                in.word("the SCALARS components");
                if (comps < 1 || comps > 4)
                    fail(in.where(), ": SCALARS ", a.name, " has ", comps, " components (1 .. 4)");
                a.components = size_t(comps);
            }
            if (lower(in.peek()) == "lookup_table") {
                in.word("LOOKUP_TABLE");
                in.word("the lookup table name");
            }
            readArray(std::move(a), targetCount, t);
        } else if (key == "vectors" || key == "normals" || key == "tensors" || key == "tensors6") {
            if (target == None) fail(in.where(), ": ", key, " before POINT_DATA or CELL_DATA");
            std::string upper = key;
            std::transform(upper.begin(), upper.end(), upper.begin(), ::toupper);
            VtkArray a{std::string(in.word("the array name")), upper,
                       key == "tensors" ? 9u : key == "tensors6" ? 6u : 3u, {}};
            std::string t(in.word("the array type"));
            readArray(std::move(a), targetCount, t);
        } else if (key == "texture_coordinates") {
            VtkArray a{std::string(in.word("the array name")), "TEXTURE_COORDINATES", 0, {}};
            a.components = in.count("the texture dimension");
            if (a.components < 1 || a.components > 3)
                fail(in.where(), ": TEXTURE_COORDINATES dimension must be 1 .. 3");
            std::string t(in.word("the array type"));
            readArray(std::move(a), targetCount, t);
        } else if (key == "color_scalars") {
            VtkArray a{std::string(in.word("the array name")), "COLOR_SCALARS", 0, {}};
            a.components = in.count("the number of colour components");
            if (a.components < 1 || a.components > 4)
                fail(in.where(), ": COLOR_SCALARS must have 1 .. 4 components");
            // VTK keeps colour scalars as bytes: BINARY files hold them, ASCII files hold
            // them as [0, 1] floats that VTK's reader turns into round(255 f). The same here.
            readArray(std::move(a), targetCount, in.binary ? "unsigned_char" : "float");
            if (!in.binary && target == PointData)
                for (double& v : pointArrays.back().data)
                    v = std::floor(255.0 * std::clamp(v, 0.0, 1.0) + 0.5);
        } else if (key == "lookup_table") {
            // A colour table of the data set: 4 components per entry, not point values.
            in.word("the table name");
            size_t n = in.count("the table size");
            in.numbers(4 * n, in.binary ? "unsigned_char" : "float", scratch, "LOOKUP_TABLE");
        } else if (key == "field") {
            // Before POINT_DATA or CELL_DATA it is the data set's own FIELD data (VTK writes
            // time values and metadata there, before POINTS): read past it.
            in.word("the FIELD name");
            size_t arrays = in.count("the FIELD array count");
            for (size_t i = 0; i < arrays; ++i) {
                if (lower(in.peek()) == "metadata") in.skipBlock();
                VtkArray a{std::string(in.word("the FIELD array name")), "FIELD", 0, {}};
                a.components = in.count("the FIELD array components");
                size_t tuples = in.count("the FIELD array tuples");
                std::string t(in.word("the FIELD array type"));
                if (lower(t) == "string" || lower(t) == "utf8_string") {
                    // Names and descriptions, not values: read past them.
                    if (a.components == 0 || tuples > SIZE_MAX / a.components)
                        fail(in.where(), ": FIELD array ", a.name, " has ", a.components, " x ",
                             tuples, " strings");
                    in.skipStrings(a.components * tuples, cat("FIELD ", a.name).c_str());
                    continue;
                }
                if (a.components == 0 || (target == PointData && tuples != targetCount))
                    fail(in.where(), ": FIELD array ", a.name, " has ", a.components, " x ", tuples,
                         " values; expected ", targetCount, " tuples of >= 1 component");
                readArray(std::move(a), tuples, t);
            }
        } else if (key == "metadata") {
            in.skipBlock();
        } else {
            fail(in.where(), ": unknown or unsupported keyword '", printable(key), "'");
        }
    }

    TetMesh& mesh = out.mesh;
    mesh.file = file;
    mesh.format = cat(in.binary ? "vtk binary" : "vtk ascii", type == "unstructured_grid" ? "" : " " + type);
    const bool structured = structuredPoints || rectilinear || type == "structured_grid";
    if (structured && !haveDims) fail(name, ": DATASET ", type, " without DIMENSIONS");
    if (structured && (haveCells || haveTypes))
        fail(name, ": DATASET ", type, " has CELLS, which only an UNSTRUCTURED_GRID has");
    if (rectilinear) {
        const char* axes[3] = {"X_COORDINATES", "Y_COORDINATES", "Z_COORDINATES"};
        for (size_t a = 0; a < 3; ++a)
            if (coordinates[a].size() != out.dims[int(a)])
                fail(name, ": ", axes[a], " has ", coordinates[a].size(), " values for DIMENSIONS ",
                     out.dims[int(a)]);
        nPoints = size_t(out.dims.x) * out.dims.y * out.dims.z;
        points.clear();
        points.reserve(3 * nPoints);
        for (uint32_t k = 0; k < out.dims.z; ++k)
            for (uint32_t j = 0; j < out.dims.y; ++j)
                for (uint32_t i = 0; i < out.dims.x; ++i) {
                    points.push_back(coordinates[0][i]);
                    points.push_back(coordinates[1][j]);
                    points.push_back(coordinates[2][k]);
                }
        havePoints = true;
    }
    if (structuredPoints) {
        nPoints = size_t(out.dims.x) * out.dims.y * out.dims.z;
    } else {
        if (!havePoints || nPoints == 0) fail(name, ": the mesh is empty (no POINTS)");
        if (type == "structured_grid" && nPoints != size_t(out.dims.x) * out.dims.y * out.dims.z)
            fail(name, ": POINTS ", nPoints, " does not match DIMENSIONS ", out.dims.x, " x ",
                 out.dims.y, " x ", out.dims.z);
        mesh.points.resize(nPoints);
        for (size_t i = 0; i < nPoints; ++i)
            mesh.points[i] = dvec3(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
    }

    if (haveCells) {
        if (!haveTypes) fail(name, ": has CELLS but no CELL_TYPES");
        if (cellTypes.size() != nCells)
            fail(name, ": CELL_TYPES has ", cellTypes.size(), " entries for ", nCells, " cells");
        VtkCells list;
        list.types.resize(nCells);
        for (size_t c = 0; c < nCells; ++c) {
            const double t = cellTypes[c];
            if (!(t >= 0 && t <= 255) || t != std::floor(t))
                fail(name, ": CELL_TYPES entry ", c, " is ", t, ", not a VTK cell type (0 .. 255)");
            list.types[c] = uint32_t(t);
        }
        // Both layouts become VTK 5.1's offsets + connectivity; ids are checked by addVtkCells.
        auto id = [&](double v, size_t c) {
            if (!(v >= 0 && v < 4294967296.0) || v != std::floor(v))
                fail(name, ": cell ", c, " has point index ", v, ", which is not an index");
            return uint64_t(v);
        };
        if (newCells) {
            if (offsets.size() != nCells + 1)
                fail(name, ": OFFSETS has ", offsets.size(), " entries for ", nCells, " cells");
            list.offsets.resize(nCells + 1);
            for (size_t c = 0; c <= nCells; ++c) list.offsets[c] = id(offsets[c], c);
            list.connectivity.reserve(connectivity.size());
            for (double v : connectivity) list.connectivity.push_back(id(v, 0));
        } else {
            size_t pos = 0;
            list.connectivity.reserve(cells.size());
            for (size_t c = 0; c < nCells; ++c) {
                if (pos >= cells.size())
                    fail(name, ": CELLS ends after ", c, " of ", nCells, " cells");
                double k = cells[pos];
                if (k < 0 || k > double(cells.size() - pos - 1))
                    fail(name, ": cell ", c, " has ", k, " points, more than CELLS holds");
                for (size_t j = 0; j < size_t(k); ++j)
                    list.connectivity.push_back(id(cells[pos + 1 + j], c));
                list.offsets.push_back(list.connectivity.size());
                pos += 1 + size_t(k);
            }
            if (pos != cells.size())
                fail(name, ": CELLS size ", cells.size(), " does not match its ", nCells, " cells");
        }
        addVtkCells(mesh, list, name);
    }

    // The value: the named array, or the first SCALARS, or the first one-component array.
    const VtkArray* chosen = nullptr;
    if (!options.arrayName.empty()) {
        for (const auto& a : pointArrays)
            if (a.name == options.arrayName) chosen = &a;
        if (!chosen) {
            std::string names;
            for (const auto& a : pointArrays) names += (names.empty() ? "" : ", ") + a.name;
            fail(name, ": no point array named '", options.arrayName, "' (it has: ",
                 names.empty() ? std::string("none") : names, ")");
        }
    } else {
        for (const auto& a : pointArrays)
            if (!chosen && a.kind == "SCALARS") chosen = &a;
        for (const auto& a : pointArrays)
            if (!chosen && a.components == 1) chosen = &a;
        if (!chosen && !pointArrays.empty()) chosen = &pointArrays[0];
        if (!chosen) fail(name, ": has no POINT_DATA array; vmls needs one value per point");
    }
    const size_t nc = chosen->components;
    if (chosen->data.size() < nPoints * nc)
        fail(name, ": point array '", chosen->name, "' has ", chosen->data.size() / nc,
             " values for ", nPoints, " points");
    mesh.values.resize(nPoints);
    for (size_t i = 0; i < nPoints; ++i) {
        if (nc == 1) {
            mesh.values[i] = chosen->data[i];
        } else {
            // Several components (a velocity): the norm is the scalar a renderer can use.
            double s = 0;
            for (size_t c = 0; c < nc; ++c) s += std::pow(chosen->data[i * nc + c], 2);
            mesh.values[i] = std::sqrt(s);
        }
    }
    mesh.valueName = nc == 1 ? chosen->name : "|" + chosen->name + "|";
    if (options.validate && !structured) validate(mesh, hasLinearSolids(mesh.cellCounts));
    return out;
}

namespace {

/// The mesh or points of a VTK data set; a structured one is an error naming its type.
TetMesh meshOf(VtkDataset d, const fs::path& file) {
    if (d.type != "unstructured_grid" && d.type != "polydata")
        fail(file.string(), ": DATASET ", d.type, " is a ",
             d.type == "structured_points" ? "regular" : "curvilinear",
             " grid, not a mesh; a scene reads it as one with [volume] file = \"",
             file.filename().string(), "\"");
    return std::move(d.mesh);
}

}  // namespace

TetMesh readVtk(const fs::path& file, const MeshReadOptions& options) {
    return meshOf(readVtkDataset(file, options), file);
}

fs::path stripMeshExtension(const fs::path& file) {
    fs::path base = file;
    std::string ext = lower(file.extension().string());
    if (ext == ".node" || ext == ".ele") base.replace_extension();
    return base;
}

namespace {

/// The non-empty lines of a TetGen text file, '#' comments removed, as (line number, words).
std::vector<std::pair<size_t, std::vector<std::string>>> tetgenLines(const fs::path& file) {
    std::istringstream in(readFileBytes(file, "mesh file"));
    std::vector<std::pair<size_t, std::vector<std::string>>> lines;
    std::string line;
    size_t no = 0;
    while (std::getline(in, line)) {
        ++no;
        size_t hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        std::istringstream w(line);
        std::vector<std::string> words;
        std::string s;
        while (w >> s) words.push_back(s);
        if (!words.empty()) lines.emplace_back(no, std::move(words));
    }
    return lines;
}

/// Checks a .node (ele = false) or .ele file before TetGen's loader sees it: the loader reads
/// past the end of a truncated file (a crash, not an error) and takes "1.2.3" for 1.2. Every
/// announced line must be there with enough words, every word a number, and .ele corners must
/// name existing nodes. Returns the node count and first index of a .node file.
std::pair<size_t, long long> precheckTetGen(const fs::path& file, bool ele, size_t nodes,
                                            long long first) {
    auto lines = tetgenLines(file);
    const std::string name = file.string();
    if (lines.empty()) fail(name, ": the mesh is empty (no header line)");
    auto number = [&](size_t l, size_t w) {
        double v = 0;
        const std::string& t = lines[l].second[w];
        if (!parseDouble(t, v)) fail(name, ":", lines[l].first, ": malformed number '", t, "'");
        return v;
    };
    auto integer = [&](size_t l, size_t w, const char* what) {
        double v = number(l, w);
        if (v != std::floor(v) || v < 0 || v > 4e9)
            fail(name, ":", lines[l].first, ": ", what, " must be a whole number >= 0, not '",
                 lines[l].second[w], "'");
        return size_t(v);
    };
    const auto& head = lines[0].second;
    size_t n = integer(0, 0, ele ? "the tet count" : "the point count");
    size_t perLine = 0;
    if (ele) {
        size_t corners = head.size() > 1 ? integer(0, 1, "the nodes per tet") : 4;
        size_t attrs = head.size() > 2 ? integer(0, 2, "the attribute count") : 0;
        if (corners != 4 && corners != 10)
            fail(name, ":", lines[0].first, ": ", corners, " nodes per tet (4 or 10)");
        perLine = 1 + corners + attrs;
    } else {
        size_t dim = head.size() > 1 ? integer(0, 1, "the dimension") : 3;
        size_t attrs = head.size() > 2 ? integer(0, 2, "the attribute count") : 0;
        size_t markers = head.size() > 3 ? integer(0, 3, "the marker flag") : 0;
        if (dim != 3) fail(name, ":", lines[0].first, ": dimension ", dim,
                           "; vmls reads 3-d meshes");
        if (markers > 1) fail(name, ":", lines[0].first, ": the marker flag must be 0 or 1");
        perLine = 1 + 3 + attrs + markers;
    }
    if (n > lines.size() - 1)
        fail(name, ": truncated: the header announces ", n, ele ? " tets" : " points",
             ", but only ", lines.size() - 1, " lines follow");
    for (size_t l = 1; l <= n; ++l) {
        if (lines[l].second.size() < perLine)
            fail(name, ":", lines[l].first, ": ", lines[l].second.size(), " words, ", perLine,
                 " expected");
        for (size_t w = 0; w < perLine; ++w) number(l, w);
        if (!ele && l == 1) first = (long long)integer(1, 0, "the first point index");
        if (ele)
            for (size_t c = 1; c <= 4; ++c) {
                double v = number(l, c);
                if (v != std::floor(v) || v < double(first) || v >= double(first) + double(nodes))
                    fail(name, ":", lines[l].first, ": tet ", l - 1, " corner ", c - 1,
                         " has point index ", lines[l].second[c], ", but the points are numbered ",
                         first, " .. ", (long long)nodes - 1 + first);
            }
    }
    return {n, first};
}

}  // namespace

TetMesh readTetGen(const fs::path& base, bool withEle, const MeshReadOptions& options) {
    fs::path node = fs::path(base).concat(".node"), ele = fs::path(base).concat(".ele");
    if (!fs::exists(node)) fail("cannot open mesh file ", node.string());
    if (withEle && !fs::exists(ele)) fail("cannot open mesh file ", ele.string());
    std::string b = base.string();
    if (b.size() >= FILENAMESIZE - 8) fail(node.string(), ": path too long for TetGen's loader");
    std::vector<char> arg(b.begin(), b.end());
    arg.push_back('\0');
    auto [nodes, first] = precheckTetGen(node, false, 0, 0);
    if (nodes == 0) fail(node.string(), ": the mesh is empty (no points)");
    if (withEle) precheckTetGen(ele, true, nodes, first);
    tetgenio io;
    fs::path current = node;
    try {
        // TetGen's loaders print their own complaint to stdout and return false (or throw an int
        // for an index out of range); ours names the file and what vmls expected.
        if (!io.load_node(arg.data()))
            fail(node.string(), ": TetGen could not read the node file (see its message above)");
        current = ele;
        if (withEle && !io.load_tet(arg.data()))
            fail(ele.string(), ": TetGen could not read the element file (see its message above)");
    } catch (int code) {
        fail(current.string(), ": TetGen's loader rejected the file (code ", code,
             "; see its message above)");
    }
    if (io.mesh_dim != 3) fail(node.string(), ": the mesh dimension is ", io.mesh_dim, ", not 3");
    TetMesh mesh;
    mesh.file = withEle ? ele : node;
    mesh.format = withEle ? "tetgen" : "tetgen nodes (scattered)";
    mesh.valueName = "attribute 1";
    if (io.numberofpoints <= 0) fail(node.string(), ": the mesh is empty (no points)");
    if (io.numberofpointattributes < 1)
        fail(node.string(), ": the nodes have no attribute; vmls takes the value from the first");
    size_t n = size_t(io.numberofpoints), na = size_t(io.numberofpointattributes);
    mesh.points.resize(n);
    mesh.values.resize(n);
    for (size_t i = 0; i < n; ++i) {
        mesh.points[i] = dvec3(io.pointlist[3 * i], io.pointlist[3 * i + 1],
                               io.pointlist[3 * i + 2]);
        mesh.values[i] = io.pointattributelist[na * i];
    }
    if (withEle) {
        size_t corners = size_t(io.numberofcorners);
        if (corners != 4 && corners != 10)
            fail(ele.string(), ": ", corners, " nodes per tet; vmls reads linear tets (4)");
        if (corners == 10) mesh.skippedCells = 0;  // quadratic: the first 4 are the linear tet
        for (int t = 0; t < io.numberoftetrahedra; ++t) {
            Tet tet;
            for (size_t c = 0; c < 4; ++c) {
                long long v = io.tetrahedronlist[size_t(t) * corners + c] - io.firstnumber;
                if (v < 0 || v >= (long long)n)
                    fail(ele.string(), ": tet ", t, " corner ", c, " has point index ",
                         v + io.firstnumber, ", but there are only ", n, " points (indices ",
                         io.firstnumber, " .. ", (long long)n - 1 + io.firstnumber, ")");
                tet[c] = uint32_t(v);
            }
            mesh.tets.push_back(tet);
        }
    }
    if (options.validate) validate(mesh, withEle);
    return mesh;
}

TetMesh readXyzf(const fs::path& file, const MeshReadOptions& options) {
    std::string text = readFileBytes(file, "mesh file");
    TetMesh mesh;
    mesh.file = file;
    mesh.format = "xyzf (scattered)";
    mesh.valueName = "f";
    std::istringstream lines(text);
    std::string line;
    size_t lineNo = 0;
    while (std::getline(lines, line)) {
        ++lineNo;
        size_t hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        std::istringstream words(line);
        std::vector<std::string> w;
        std::string s;
        while (words >> s) w.push_back(s);
        if (w.empty()) continue;
        if (w.size() != 4)
            fail(file.string(), ":", lineNo, ": expected 4 numbers 'x y z f', found ", w.size(),
                 " fields");
        double v[4];
        for (int i = 0; i < 4; ++i)
            if (!parseDouble(w[i], v[i]))
                fail(file.string(), ":", lineNo, ": malformed number '", w[i], "'");
        mesh.points.emplace_back(v[0], v[1], v[2]);
        mesh.values.push_back(v[3]);
    }
    if (options.validate) validate(mesh, false);
    return mesh;
}

TetMesh readMesh(const fs::path& file, const MeshReadOptions& options) {
    std::string ext = lower(file.extension().string());
    if (ext == ".vtk") return readVtk(file, options);
    if (ext == ".vti" || ext == ".vts" || ext == ".vtr" || ext == ".vtu" || ext == ".vtp")
        return meshOf(readVtkXml(file, options), file);
    if (ext == ".ele") return readTetGen(stripMeshExtension(file), true, options);
    if (ext == ".node") {
        fs::path base = stripMeshExtension(file);
        return readTetGen(base, fs::exists(fs::path(base).concat(".ele")), options);
    }
    if (ext == ".xyzf" || ext == ".txt") return readXyzf(file, options);
    fail(file.string(), ": unknown mesh format '", ext,
         "' (vmls reads .vtk, .vtu, .vtp, .node/.ele, .xyzf and .txt)");
}

std::vector<fs::path> writeTetGen(const TetMesh& mesh, const fs::path& base) {
    std::vector<fs::path> written;
    fs::path node = fs::path(base).concat(".node");
    {
        std::ofstream out(node);
        if (!out) fail("cannot write ", node.string());
        out << std::setprecision(17);
        out << "# " << mesh.points.size() << " points, value '" << mesh.valueName
            << "' as the attribute; written by vmls\n";
        out << mesh.points.size() << " 3 1 0\n";
        for (size_t i = 0; i < mesh.points.size(); ++i) {
            const dvec3& p = mesh.points[i];
            out << i << ' ' << p.x << ' ' << p.y << ' ' << p.z << ' ' << mesh.values[i] << '\n';
        }
        if (!out) fail("write error on ", node.string());
    }
    written.push_back(node);
    if (!mesh.tets.empty()) {
        fs::path ele = fs::path(base).concat(".ele");
        std::ofstream out(ele);
        if (!out) fail("cannot write ", ele.string());
        out << mesh.tets.size() << " 4 0\n";
        for (size_t t = 0; t < mesh.tets.size(); ++t) {
            const Tet& e = mesh.tets[t];
            out << t << ' ' << e[0] << ' ' << e[1] << ' ' << e[2] << ' ' << e[3] << '\n';
        }
        if (!out) fail("write error on ", ele.string());
        written.push_back(ele);
    }
    return written;
}

}  // namespace vmls
