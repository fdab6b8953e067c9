// NRRD header parsing and data decoding, independent of the host's byte order; every length the
// header claims is checked against the data before memory is sized by it.
#include "volume/nrrd.h"

#include <bzlib.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace vmls {
namespace {

namespace fs = std::filesystem;
using Bytes = std::span<const unsigned char>;

enum class Scalar { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };
enum class Encoding { Raw, Text, Hex, Gzip, Bzip2 };
enum class Center { Unknown, Node, Cell };

size_t scalarSize(Scalar s) {
    switch (s) {
        case Scalar::I8:
        case Scalar::U8: return 1;
        case Scalar::I16:
        case Scalar::U16: return 2;
        case Scalar::I32:
        case Scalar::U32:
        case Scalar::F32: return 4;
        case Scalar::I64:
        case Scalar::U64:
        case Scalar::F64: return 8;
    }
    return 1;
}

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> words(std::string_view s) {
    std::vector<std::string_view> out;
    size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        size_t j = i;
        while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        if (j > i) out.push_back(s.substr(i, j - i));
        i = j;
    }
    return out;
}

/// A printable excerpt of header text for messages (binary junk is shown as '?').
std::string quoted(std::string_view s) {
    std::string out;
    for (char c : s.substr(0, 80)) out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
    if (s.size() > 80) out += "...";
    return "'" + out + "'";
}

std::optional<double> parseDouble(std::string_view s) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
}

std::optional<int64_t> parseInt(std::string_view s) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
}

std::optional<Scalar> parseType(std::string_view desc) {
    // Every spelling of the NRRD specification, section "type".
    static const std::map<std::string, Scalar> kTypes = {
        {"signed char", Scalar::I8}, {"int8", Scalar::I8}, {"int8_t", Scalar::I8},
        {"uchar", Scalar::U8}, {"unsigned char", Scalar::U8}, {"uint8", Scalar::U8},
        {"uint8_t", Scalar::U8}, {"short", Scalar::I16}, {"short int", Scalar::I16},
        {"signed short", Scalar::I16}, {"signed short int", Scalar::I16}, {"int16", Scalar::I16},
        {"int16_t", Scalar::I16}, {"ushort", Scalar::U16}, {"unsigned short", Scalar::U16},
        {"unsigned short int", Scalar::U16}, {"uint16", Scalar::U16}, {"uint16_t", Scalar::U16},
        {"int", Scalar::I32}, {"signed int", Scalar::I32}, {"int32", Scalar::I32},
        {"int32_t", Scalar::I32}, {"uint", Scalar::U32}, {"unsigned int", Scalar::U32},
        {"uint32", Scalar::U32}, {"uint32_t", Scalar::U32}, {"longlong", Scalar::I64},
        {"long long", Scalar::I64}, {"long long int", Scalar::I64},
        {"signed long long", Scalar::I64}, {"signed long long int", Scalar::I64},
        {"int64", Scalar::I64}, {"int64_t", Scalar::I64}, {"ulonglong", Scalar::U64},
        {"unsigned long long", Scalar::U64}, {"unsigned long long int", Scalar::U64},
        {"uint64", Scalar::U64}, {"uint64_t", Scalar::U64}, {"float", Scalar::F32},
        {"double", Scalar::F64}};
    std::string key;
    for (std::string_view w : words(desc)) {
        if (!key.empty()) key += ' ';
        key += lower(w);
    }
    const auto it = kTypes.find(key);
    if (it == kTypes.end()) return std::nullopt;
    return it->second;
}

/// What the header says, every field as given (checked when the grid is built).
struct Header {
    fs::path file;
    std::map<std::string, std::string> fields;  // canonical field name -> description
    std::vector<std::string> listedFiles;       // the lines after "data file: LIST"
    size_t dataOffset = 0;  // attached data: where it starts in the header file
    bool hasBlankLine = false;
};

/// The field names of the specification, with their older or shorter spellings.
std::string canonicalField(std::string name) {
    static const std::map<std::string, std::string> kAliases = {
        {"datafile", "data file"},      {"lineskip", "line skip"},
        {"byteskip", "byte skip"},      {"centerings", "centers"},
        {"axismins", "axis mins"},      {"axismaxs", "axis maxs"},
        {"blocksize", "block size"},    {"oldmin", "old min"},
        {"oldmax", "old max"},          {"spacedimension", "space dimension"},
        {"spacedirections", "space directions"}, {"spaceorigin", "space origin"}};
    const auto it = kAliases.find(name);
    return it == kAliases.end() ? name : it->second;
}

class Reader {
public:
    explicit Reader(fs::path file) : m_file(std::move(file)) {}

    RegularGrid read() {
        m_bytes = readWhole(m_file, "");
        parseHeader();
        interpretHeader();
        dvec3 step(1.0), origin(0.0);
        placeAxes(step, origin);
        return buildGrid(readData(), step, origin);
    }

private:
    template <class... Args>
    [[noreturn]] void bad(Args&&... args) const {
        fail("NRRD file '", m_file.string(), "' ", std::forward<Args>(args)...);
    }

    std::vector<unsigned char> readWhole(const fs::path& path, const std::string& role) const {
        std::error_code ec;
        if (!fs::exists(path, ec)) {
            if (role.empty()) fail("NRRD file '", path.string(), "' does not exist");
            bad("names ", role, " '", path.string(), "', which does not exist");
        }
        if (fs::is_directory(path, ec)) {
            if (role.empty()) fail("NRRD file '", path.string(), "' is a directory");
            bad("names ", role, " '", path.string(), "', which is a directory");
        }
        // Only regular files: a FIFO or device named as data would block or never end.
        if (!fs::is_regular_file(path, ec)) {
            if (role.empty()) fail("NRRD file '", path.string(), "' is not a regular file");
            bad("names ", role, " '", path.string(), "', which is not a regular file");
        }
        std::ifstream in(path, std::ios::binary);
        std::vector<unsigned char> bytes;
        if (in) {
            in.seekg(0, std::ios::end);
            const std::streamoff size = in.tellg();
            in.seekg(0, std::ios::beg);
            if (size >= 0) {
                bytes.resize(size_t(size));
                in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size));
            }
        }
        if (!in) {
            if (role.empty()) fail("cannot read NRRD file '", path.string(), "'");
            bad("names ", role, " '", path.string(), "', which cannot be read");
        }
        return bytes;
    }

    void parseHeader() {
        const std::string_view all(reinterpret_cast<const char*>(m_bytes.data()), m_bytes.size());
        size_t at = 0;
        size_t lineNumber = 0;
        bool inList = false;
        while (at < all.size()) {
            size_t end = all.find('\n', at);
            const size_t next = end == std::string_view::npos ? all.size() : end + 1;
            if (end == std::string_view::npos) end = all.size();
            std::string_view line = all.substr(at, end - at);
            if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
            at = next;
            ++lineNumber;
            if (lineNumber == 1) {
                if (line.size() != 8 || line.substr(0, 7) != "NRRD000" || line[7] < '1' ||
                    line[7] > '5')
                    bad("is not a NRRD file: it starts with ", quoted(line),
                        " where NRRD0001 to NRRD0005 is expected");
                continue;
            }
            if (line.empty()) {
                m_header.hasBlankLine = true;
                break;
            }
            if (line.front() == '#') continue;
            if (inList) {
                m_header.listedFiles.emplace_back(trim(line));
                continue;
            }
            const size_t colon = line.find(':');
            if (colon == std::string_view::npos)
                bad("has line ", lineNumber, ", ", quoted(line),
                    ", which is neither 'field: description', 'key:=value' nor a comment");
            // key:=value pairs are free-form metadata (DWI gradients, Slicer's segment names).
            if (line.find(":=") != std::string_view::npos &&
                line.find(":=") <= line.find(": "))
                continue;
            const std::string name = canonicalField(lower(trim(line.substr(0, colon))));
            const std::string_view desc = trim(line.substr(colon + 1));
            if (!m_header.fields.emplace(name, std::string(desc)).second)
                bad("gives the field '", name, "' twice (line ", lineNumber, ")");
            if (name == "data file") {
                const auto w = words(desc);
                inList = !w.empty() && w[0] == "LIST";
            }
        }
        m_header.dataOffset = at;
        if (lineNumber == 0) bad("is empty");
    }

    const std::string* field(const std::string& name) const {
        const auto it = m_header.fields.find(name);
        return it == m_header.fields.end() ? nullptr : &it->second;
    }

    const std::string& required(const std::string& name) const {
        const std::string* value = field(name);
        if (!value)
            bad("has no '", name,
                "' field; a NRRD header needs dimension, type, sizes and encoding");
        return *value;
    }

    /// The per-axis field `name` as `dimension` words ("nan" and "none" are allowed words).
    std::vector<std::string_view> perAxis(const std::string& name) const {
        const std::vector<std::string_view> w = words(*field(name));
        if (w.size() != m_dimension)
            bad("has ", w.size(), " value(s) in '", name, ": ", *field(name), "', expected ",
                m_dimension, " (one per axis)");
        return w;
    }

    std::vector<double> perAxisNumbers(const std::string& name) const {
        std::vector<double> out;
        for (std::string_view w : perAxis(name)) {
            const std::optional<double> v = parseDouble(w);
            if (!v) bad("has ", quoted(w), " in '", name, "', which is not a number");
            out.push_back(*v);
        }
        return out;
    }

    /// Parses "(x,y,z)" with `m_spaceDim` components (spaces allowed inside).
    std::vector<double> parseVector(std::string_view text, const std::string& name) const {
        text = trim(text);
        if (text.size() < 2 || text.front() != '(' || text.back() != ')')
            bad("has ", quoted(text), " in '", name, "', expected a vector like (1,0,0)");
        std::vector<double> out;
        std::string_view inner = text.substr(1, text.size() - 2);
        while (true) {
            const size_t comma = inner.find(',');
            const std::optional<double> v = parseDouble(inner.substr(0, comma));
            if (!v) bad("has ", quoted(text), " in '", name, "', which is not a vector of numbers");
            out.push_back(*v);
            if (comma == std::string_view::npos) break;
            inner.remove_prefix(comma + 1);
        }
        if (out.size() != m_spaceDim)
            bad("has the vector ", quoted(text), " in '", name, "' with ", out.size(),
                " components in a space of dimension ", m_spaceDim);
        return out;
    }

    /// Splits "(a,b,c) none (d,e,f)" into one entry per axis (empty for "none").
    std::vector<std::optional<std::vector<double>>> parseDirections() const {
        const std::string& text = *field("space directions");
        std::vector<std::optional<std::vector<double>>> out;
        size_t i = 0;
        while (i < text.size()) {
            if (std::isspace(static_cast<unsigned char>(text[i]))) {
                ++i;
                continue;
            }
            if (text[i] == '(') {
                const size_t close = text.find(')', i);
                if (close == std::string::npos)
                    bad("has an unclosed '(' in 'space directions: ", text, "'");
                out.emplace_back(parseVector(std::string_view(text).substr(i, close + 1 - i),
                                             "space directions"));
                i = close + 1;
            } else {
                size_t j = i;
                while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
                const std::string_view w = std::string_view(text).substr(i, j - i);
                if (lower(w) != "none")
                    bad("has ", quoted(w), " in 'space directions', expected (x,y,z) or none");
                out.emplace_back(std::nullopt);
                i = j;
            }
        }
        if (out.size() != m_dimension)
            bad("has ", out.size(), " entries in 'space directions: ", text, "', expected ",
                m_dimension, " (one per axis)");
        return out;
    }

    void interpretHeader() {
        const std::string& dimText = required("dimension");
        const std::optional<int64_t> dim = parseInt(dimText);
        if (!dim) bad("has 'dimension: ", dimText, "', which is not a whole number");
        m_dimension = size_t(std::max<int64_t>(*dim, 0));

        const std::string& typeText = required("type");
        if (lower(trim(typeText)) == "block")
            bad("has 'type: block' (opaque blocks of bytes), which vmls cannot read as samples");
        const std::optional<Scalar> type = parseType(typeText);
        if (!type) bad("has the unknown 'type: ", typeText, "'");
        m_type = *type;

        const std::string& encText = required("encoding");
        const std::string enc = lower(trim(encText));
        if (enc == "raw") m_encoding = Encoding::Raw;
        else if (enc == "txt" || enc == "text" || enc == "ascii") m_encoding = Encoding::Text;
        else if (enc == "hex") m_encoding = Encoding::Hex;
        else if (enc == "gz" || enc == "gzip") m_encoding = Encoding::Gzip;
        else if (enc == "bz2" || enc == "bzip2") m_encoding = Encoding::Bzip2;
        else
            bad("has the unknown 'encoding: ", encText,
                "'; vmls reads raw, text (txt, ascii), hex, gzip (gz) and bzip2 (bz2)");

        const std::string& sizesText = required("sizes");
        const std::vector<std::string_view> sizeWords = words(sizesText);
        for (std::string_view w : sizeWords) {
            const std::optional<int64_t> v = parseInt(w);
            if (!v || *v <= 0)
                bad("has ", quoted(w), " in 'sizes: ", sizesText,
                    "', but every size must be a whole number of at least 1");
            if (uint64_t(*v) > std::numeric_limits<uint32_t>::max())
                bad("has the size ", *v, " in 'sizes: ", sizesText,
                    "', more samples along one axis than vmls can index (4294967295)");
            m_sizes.push_back(uint64_t(*v));
        }

        if (m_dimension != 3 && m_dimension != 4)
            bad("has 'dimension: ", dimText,
                "'; vmls reads 3-D volumes (or 4-D ones whose first axis is a vector)");
        if (m_sizes.size() != m_dimension)
            bad("has ", m_sizes.size(), " value(s) in 'sizes: ", sizesText, "' for dimension ",
                m_dimension);

        // A 4-D file is a 3-D field of vectors or colours when its first axis says so.
        static const std::vector<std::string> kVectorKinds = {
            "vector", "covariant-vector", "normal", "2-vector", "3-vector", "4-vector",
            "3-gradient", "3-normal", "3-color", "rgb-color", "hsv-color", "xyz-color", "4-color",
            "rgba-color", "quaternion", "complex", "point", "scalar", "stub", "list"};
        std::vector<std::string> kinds(m_dimension, "");
        if (field("kinds"))
            for (size_t a = 0; a < m_dimension; ++a) kinds[a] = lower(perAxis("kinds")[a]);
        const auto isVector = [&](const std::string& k) {
            return std::find(kVectorKinds.begin(), kVectorKinds.end(), k) != kVectorKinds.end();
        };
        m_first = m_dimension == 4 ? 1 : 0;
        if (m_dimension == 4 && !isVector(kinds[0]))
            bad("is 4-D with ", kinds[0].empty() ? "no 'kinds' field" : "a first axis of kind '" +
                kinds[0] + "'",
                "; vmls reads a 4-D file only as a 3-D field whose first axis is a vector or "
                "colour (kinds: vector domain domain domain), and uses its magnitude");
        for (size_t a = m_first; a < m_dimension; ++a)
            if (isVector(kinds[a]) && !(kinds[a] == "scalar" || kinds[a] == "stub"))
                bad("has kind '", kinds[a], "' on axis ", a,
                    ", which vmls needs as a spatial axis (domain or space)");

        uint64_t count = 1;
        for (uint64_t s : m_sizes)
            if (__builtin_mul_overflow(count, s, &count))
                bad("has 'sizes: ", sizesText, "', whose product overflows 64 bits");
        uint64_t bytes = 0;
        if (__builtin_mul_overflow(count, uint64_t(scalarSize(m_type)), &bytes) ||
            bytes > uint64_t(std::numeric_limits<int64_t>::max()))
            bad("has 'sizes: ", sizesText, "', whose byte count overflows 64 bits");
        m_count = count;

        const bool binary = m_encoding != Encoding::Text;
        if (const std::string* e = field("endian")) {
            const std::string v = lower(trim(*e));
            if (v == "big") m_bigEndian = true;
            else if (v != "little") bad("has 'endian: ", *e, "', expected little or big");
        } else if (binary && scalarSize(m_type) > 1) {
            bad("has no 'endian' field, which a binary encoding of ", scalarSize(m_type),
                "-byte samples needs (endian: little or endian: big)");
        }

        if (const std::string* s = field("line skip")) {
            const std::optional<int64_t> v = parseInt(*s);
            if (!v || *v < 0) bad("has 'line skip: ", *s, "', expected a whole number >= 0");
            m_lineSkip = uint64_t(*v);
        }
        if (const std::string* s = field("byte skip")) {
            const std::optional<int64_t> v = parseInt(*s);
            if (!v || *v < -1) bad("has 'byte skip: ", *s, "', expected -1 or a whole number >= 0");
            if (*v == -1 && m_encoding != Encoding::Raw)
                bad("has 'byte skip: -1' (data at the end of the file), which only the raw "
                    "encoding allows");
            m_byteSkip = *v;
        }

        if (const std::string* s = field("space")) {
            const std::string v = lower(trim(*s));
            static const std::vector<std::string> k3 = {
                "right-anterior-superior", "ras", "left-anterior-superior", "las",
                "left-posterior-superior", "lps", "scanner-xyz", "3d-right-handed",
                "3d-left-handed"};
            if (std::find(k3.begin(), k3.end(), v) != k3.end()) m_spaceDim = 3;
            else
                bad("has 'space: ", *s,
                    "'; vmls reads volumes in a 3-D space (RAS, LAS, LPS, scanner-xyz, "
                    "3D-right-handed, 3D-left-handed), not with time");
        }
        if (const std::string* s = field("space dimension")) {
            const std::optional<int64_t> v = parseInt(*s);
            if (!v || *v != 3 || (m_spaceDim != 0 && m_spaceDim != 3))
                bad("has 'space dimension: ", *s, "'; vmls reads volumes in a 3-D space");
            m_spaceDim = 3;
        }
        if (m_spaceDim == 0 && (field("space directions") || field("space origin")))
            bad("has space directions or a space origin but neither 'space' nor "
                "'space dimension'");
    }

    /// The data files, in order; none for attached data.
    std::vector<fs::path> dataFiles(uint64_t& subdim) const {
        subdim = m_dimension;
        const std::string* desc = field("data file");
        if (!desc) return {};
        const fs::path folder = m_file.parent_path();
        const auto near = [&](std::string_view name) {
            const fs::path p{std::string(name)};
            return p.is_absolute() ? p : folder / p;
        };
        const std::vector<std::string_view> w = words(*desc);
        if (w.empty()) bad("has an empty 'data file' field");
        const auto readSubdim = [&](std::string_view text) {
            const std::optional<int64_t> v = parseInt(text);
            if (!v || *v < 1 || uint64_t(*v) > m_dimension)
                bad("has the sub-dimension ", quoted(text), " in 'data file: ", *desc,
                    "', expected 1 to ", m_dimension);
            return uint64_t(*v);
        };
        std::vector<fs::path> files;
        if (w[0] == "LIST") {
            subdim = w.size() > 1 ? readSubdim(w[1]) : m_dimension - 1;
            for (const std::string& name : m_header.listedFiles) files.push_back(near(name));
        } else if (w[0].find('%') != std::string_view::npos && (w.size() == 4 || w.size() == 5)) {
            const std::optional<int64_t> lo = parseInt(w[1]), hi = parseInt(w[2]),
                                         step = parseInt(w[3]);
            constexpr int64_t kBound = 1'000'000'000;  // keeps hi - lo far from overflow
            const auto inRange = [&](const std::optional<int64_t>& v) {
                return v && *v >= -kBound && *v <= kBound;
            };
            if (!inRange(lo) || !inRange(hi) || !inRange(step) || *step == 0 ||
                (*hi - *lo) / *step < 0)
                bad("has 'data file: ", *desc,
                    "', expected a format, then min, max and a non-zero step that reaches max");
            subdim = w.size() == 5 ? readSubdim(w[4]) : m_dimension - 1;
            const uint64_t n = uint64_t((*hi - *lo) / *step) + 1;
            if (n != partsFor(subdim))
                bad("names ", n, " data files in 'data file: ", *desc, "', but the sizes need ",
                    partsFor(subdim), " (one per slab of dimension ", subdim, ")");
            for (uint64_t i = 0; i < n; ++i)
                files.push_back(near(formatName(w[0], *lo + int64_t(i) * *step)));
        } else {
            files.push_back(near(trim(*desc)));
        }
        return files;
    }

    uint64_t partsFor(uint64_t subdim) const {
        uint64_t parts = 1;
        for (size_t a = size_t(subdim); a < m_dimension; ++a) parts *= m_sizes[a];
        return parts;
    }

    /// The file name of `format` for number n: one %d, %i or %u conversion with an optional 0
    /// flag and width ("%%" is a literal %), formatted here rather than by printf.
    std::string formatName(std::string_view format, int64_t n) const {
        std::string out;
        bool converted = false;
        for (size_t i = 0; i < format.size(); ++i) {
            if (format[i] != '%') {
                out += format[i];
                continue;
            }
            if (i + 1 < format.size() && format[i + 1] == '%') {
                out += '%';
                ++i;
                continue;
            }
            size_t j = i + 1;
            const bool zero = j < format.size() && format[j] == '0';
            size_t width = 0;
            while (j < format.size() && std::isdigit(static_cast<unsigned char>(format[j])))
                width = std::min<size_t>(width * 10 + size_t(format[j++] - '0'), 64);
            if (converted || j >= format.size() ||
                (format[j] != 'd' && format[j] != 'i' && format[j] != 'u'))
                bad("has the data file format ", quoted(format),
                    ", expected one %d (optionally like %03d) for the file number");
            std::string digits = std::to_string(n < 0 ? -n : n);
            const std::string sign = n < 0 ? "-" : "";
            const size_t len = sign.size() + digits.size();
            if (len < width) {
                if (zero) digits.insert(0, width - len, '0');
                else out.append(width - len, ' ');
            }
            out += sign + digits;
            converted = true;
            i = j;
        }
        if (!converted)
            bad("has the data file format ", quoted(format), " without a %d for the file number");
        return out;
    }

    std::vector<float> readData() const {
        uint64_t subdim = m_dimension;
        const std::vector<fs::path> files = dataFiles(subdim);
        const bool attached = !field("data file");
        if (!attached && files.empty()) bad("has 'data file: LIST' but lists no files");
        const uint64_t parts = attached ? 1 : uint64_t(files.size());
        if (!attached && parts != partsFor(subdim))
            bad("lists ", parts, " data file(s), but the sizes need ", partsFor(subdim),
                " (one per slab of dimension ", subdim, ")");
        const uint64_t perPart = m_count / parts;
        std::vector<float> out;
        if (attached) {
            if (!m_header.hasBlankLine)
                bad("has no data: its header does not end with a blank line before attached "
                    "data, and it names no 'data file'");
            decodePart(Bytes(m_bytes).subspan(m_header.dataOffset), perPart, m_file, true, out);
        } else {
            for (const fs::path& f : files) {
                const std::vector<unsigned char> bytes = readWhole(f, "data file");
                decodePart(bytes, perPart, f, false, out);
            }
        }
        return out;
    }

    /// Appends the `count` samples of one data file (or the attached data) to `out`.
    void decodePart(Bytes data, uint64_t count, const fs::path& from, bool attached,
                    std::vector<float>& out) const {
        const std::string where =
            attached ? std::string("the data after the header") : cat("data file '", from.string(), "'");
        for (uint64_t n = 0; n < m_lineSkip; ++n) {
            const auto nl = std::find(data.begin(), data.end(), '\n');
            if (nl == data.end())
                bad("has 'line skip: ", m_lineSkip, "', but ", where, " has fewer lines");
            data = data.subspan(size_t(nl - data.begin()) + 1);
        }
        const size_t size = scalarSize(m_type);
        const uint64_t need = count * size;
        const bool compressed = m_encoding == Encoding::Gzip || m_encoding == Encoding::Bzip2;
        if (!compressed && m_byteSkip > 0) {
            if (uint64_t(m_byteSkip) > data.size())
                bad("has 'byte skip: ", m_byteSkip, "', but ", where, " has only ", data.size(),
                    " bytes");
            data = data.subspan(size_t(m_byteSkip));
        }
        if (m_encoding == Encoding::Text) {
            decodeText(data, count, where, out);
            return;
        }
        std::vector<unsigned char> decoded;
        Bytes samples;
        if (m_encoding == Encoding::Raw) {
            if (m_byteSkip == -1 && data.size() >= need) data = data.subspan(data.size() - need);
            samples = data;
        } else if (m_encoding == Encoding::Hex) {
            decoded = decodeHex(data, need, where);
            samples = decoded;
        } else {
            const uint64_t skip = uint64_t(std::max<int64_t>(m_byteSkip, 0));
            decoded = m_encoding == Encoding::Gzip ? inflateGzip(data, skip + need, where)
                                                   : inflateBzip2(data, skip + need, where);
            if (decoded.size() < skip)
                bad("has 'byte skip: ", m_byteSkip, "', but ", where, " decompresses to only ",
                    decoded.size(), " bytes");
            samples = Bytes(decoded).subspan(size_t(skip));
        }
        const std::string what = compressed ? " decompressed bytes" : " bytes";
        if (samples.size() < need)
            bad("is truncated: ", where, " holds ", samples.size(), what, ", but sizes ",
                sizesText(), " of ", scalarSize(m_type), "-byte samples need ", need);
        if (samples.size() > need)
            bad("has ", samples.size() - need, what, " more in ", where,
                " than sizes ", sizesText(), " of ", scalarSize(m_type),
                "-byte samples need (for data at the end of a file, use 'byte skip: -1')");
        out.reserve(out.size() + size_t(count));
        for (uint64_t n = 0; n < count; ++n) out.push_back(decode(samples.data() + n * size));
    }

    std::string sizesText() const {
        std::string s;
        for (size_t a = 0; a < m_sizes.size(); ++a) s += (a ? " x " : "") + std::to_string(m_sizes[a]);
        return s;
    }

    float decode(const unsigned char* p) const {
        const size_t n = scalarSize(m_type);
        uint64_t u = 0;
        for (size_t b = 0; b < n; ++b) {
            const size_t shift = 8 * (m_bigEndian ? n - 1 - b : b);
            u |= uint64_t(p[b]) << shift;
        }
        switch (m_type) {
            case Scalar::I8: return float(int8_t(uint8_t(u)));
            case Scalar::U8: return float(uint8_t(u));
            case Scalar::I16: return float(std::bit_cast<int16_t>(uint16_t(u)));
            case Scalar::U16: return float(uint16_t(u));
            case Scalar::I32: return float(std::bit_cast<int32_t>(uint32_t(u)));
            case Scalar::U32: return float(uint32_t(u));
            case Scalar::I64: return float(std::bit_cast<int64_t>(u));
            case Scalar::U64: return float(u);
            case Scalar::F32: return std::bit_cast<float>(uint32_t(u));
            case Scalar::F64: return float(std::bit_cast<double>(u));
        }
        return 0.0f;
    }

    void decodeText(Bytes data, uint64_t count, const std::string& where,
                    std::vector<float>& out) const {
        const char* p = reinterpret_cast<const char*>(data.data());
        const char* end = p + data.size();
        const auto separator = [](char c) {
            return std::isspace(static_cast<unsigned char>(c)) || c == ',';
        };
        uint64_t n = 0;
        while (true) {
            while (p < end && separator(*p)) ++p;
            if (p == end) break;
            const char* start = p;
            while (p < end && !separator(*p)) ++p;
            const std::string_view token(start, size_t(p - start));
            if (n == count)
                bad("has more values in ", where, " than sizes ", sizesText(), " hold (", count,
                    "); the first extra one is ", quoted(token));
            const std::optional<double> v = parseDouble(token);
            if (!v) bad("has ", quoted(token), " in ", where, ", which is not a number");
            out.push_back(float(*v));
            ++n;
        }
        if (n < count)
            bad("is truncated: ", where, " holds ", n, " values, but sizes ", sizesText(),
                " need ", count);
    }

    std::vector<unsigned char> decodeHex(Bytes data, uint64_t need,
                                         const std::string& where) const {
        std::vector<unsigned char> out;
        int high = -1;
        for (unsigned char c : data) {
            if (std::isspace(c)) continue;
            int v = -1;
            if (c >= '0' && c <= '9') v = c - '0';
            else if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
            else if (c >= 'A' && c <= 'F') v = c - 'A' + 10;
            else bad("has the character ", quoted(std::string(1, char(c))), " in the hex data of ",
                     where);
            if (high < 0) {
                high = v;
            } else {
                if (out.size() > need) break;  // more than needed: reported by the caller
                out.push_back(static_cast<unsigned char>(high * 16 + v));
                high = -1;
            }
        }
        return out;
    }

    /// At most `limit` + 1 bytes of the gzip (or zlib) stream(s) in `data`; throws on corrupt or
    /// truncated streams. The +1 tells the caller the data is longer than the header says.
    std::vector<unsigned char> inflateGzip(Bytes data, uint64_t limit,
                                           const std::string& where) const {
        z_stream z{};
        if (inflateInit2(&z, 15 + 32) != Z_OK) bad("cannot start zlib to read ", where);
        struct End {
            z_stream* z;
            ~End() { inflateEnd(z); }
        } end{&z};
        std::vector<unsigned char> out;
        size_t produced = 0;
        size_t consumed = 0;
        constexpr size_t kChunk = size_t(1) << 30;  // zlib counts in 32-bit uInt
        while (true) {
            if (produced == out.size()) {
                if (produced > limit) break;
                const uint64_t grow = std::max<uint64_t>(uint64_t(out.size()) * 2, 1 << 16);
                out.resize(size_t(std::min<uint64_t>(grow, limit + 1)));
            }
            z.next_in = const_cast<Bytef*>(data.data() + consumed);
            z.avail_in = uInt(std::min(data.size() - consumed, kChunk));
            z.next_out = out.data() + produced;
            z.avail_out = uInt(std::min(out.size() - produced, kChunk));
            const uInt inBefore = z.avail_in, outBefore = z.avail_out;
            const int ret = inflate(&z, Z_NO_FLUSH);
            consumed += inBefore - z.avail_in;
            produced += outBefore - z.avail_out;
            if (ret == Z_STREAM_END) {
                if (consumed == data.size()) break;
                inflateReset(&z);  // gzip allows several members one after another
                continue;
            }
            if (ret == Z_BUF_ERROR && consumed == data.size())
                bad("is truncated: the gzip stream in ", where, " ends early");
            if (ret != Z_OK && ret != Z_BUF_ERROR)
                bad("has corrupt gzip data in ", where, " (zlib: ", z.msg ? z.msg : "error ",
                    z.msg ? "" : std::to_string(ret), ")");
        }
        out.resize(produced);
        return out;
    }

    std::vector<unsigned char> inflateBzip2(Bytes data, uint64_t limit,
                                            const std::string& where) const {
        bz_stream z{};
        if (BZ2_bzDecompressInit(&z, 0, 0) != BZ_OK) bad("cannot start bzip2 to read ", where);
        struct End {
            bz_stream* z;
            ~End() { BZ2_bzDecompressEnd(z); }
        } end{&z};
        std::vector<unsigned char> out;
        size_t produced = 0;
        size_t consumed = 0;
        constexpr size_t kChunk = size_t(1) << 30;
        while (true) {
            if (produced == out.size()) {
                if (produced > limit) break;
                const uint64_t grow = std::max<uint64_t>(uint64_t(out.size()) * 2, 1 << 16);
                out.resize(size_t(std::min<uint64_t>(grow, limit + 1)));
            }
            z.next_in = const_cast<char*>(reinterpret_cast<const char*>(data.data() + consumed));
            z.avail_in = unsigned(std::min(data.size() - consumed, kChunk));
            z.next_out = reinterpret_cast<char*>(out.data() + produced);
            z.avail_out = unsigned(std::min(out.size() - produced, kChunk));
            const unsigned inBefore = z.avail_in, outBefore = z.avail_out;
            const int ret = BZ2_bzDecompress(&z);
            consumed += inBefore - z.avail_in;
            produced += outBefore - z.avail_out;
            if (ret == BZ_STREAM_END) {
                if (consumed == data.size()) break;
                BZ2_bzDecompressEnd(&z);  // bzip2 files may hold several streams
                z = bz_stream{};
                if (BZ2_bzDecompressInit(&z, 0, 0) != BZ_OK)
                    bad("cannot start bzip2 to read ", where);
                continue;
            }
            if (ret != BZ_OK) bad("has corrupt bzip2 data in ", where, " (bzip2 error ", ret, ")");
            // All input taken and room left for output: the stream needs bytes that are missing.
            if (consumed == data.size() && z.avail_out > 0)
                bad("is truncated: the bzip2 stream in ", where, " ends early");
        }
        out.resize(produced);
        return out;
    }

    RegularGrid buildGrid(const std::vector<float>& components, dvec3 step, dvec3 origin) const {
        const uint64_t comps = m_dimension == 4 ? m_sizes[0] : 1;
        RegularGrid grid;
        grid.dims = uvec3(uint32_t(m_sizes[m_first]), uint32_t(m_sizes[m_first + 1]),
                          uint32_t(m_sizes[m_first + 2]));
        const size_t count = size_t(m_count / comps);
        grid.values.resize(count);
        for (size_t n = 0; n < count; ++n) {
            if (comps == 1) {
                grid.values[n] = components[n];
                continue;
            }
            double sum = 0.0;
            for (size_t c = 0; c < comps; ++c) {
                const double v = double(components[n * comps + c]);
                sum += v * v;
            }
            grid.values[n] = float(std::sqrt(sum));
        }
        grid.checkFinite(cat("NRRD file '", m_file.string(), "'"));

        for (int a = 0; a < 3; ++a)
            if (step[a] < 0.0) {
                origin[a] += step[a] * double(grid.dims[a] - 1);
                step[a] = -step[a];
                flip(grid, a);
            }
        grid.spacing = step;
        grid.origin = origin;
        grid.updateValueRange();
        return grid;
    }

    /// The signed step and the origin of the three spatial axes, from the header's fields.
    void placeAxes(dvec3& step, dvec3& origin) const {
        std::vector<Center> centers(m_dimension, Center::Unknown);
        if (field("centers"))
            for (size_t a = 0; a < m_dimension; ++a) {
                const std::string c = lower(perAxis("centers")[a]);
                centers[a] = c == "cell" ? Center::Cell : c == "node" ? Center::Node : Center::Unknown;
            }
        std::vector<double> mins, maxs;
        if (field("axis mins")) mins = perAxisNumbers("axis mins");
        if (field("axis maxs")) maxs = perAxisNumbers("axis maxs");
        if (field("space directions")) {
            const auto dirs = parseDirections();
            if (m_first == 1 && dirs[0])
                bad("has a space direction for its vector axis 0; it must be 'none'");
            double m[3][3];
            for (int a = 0; a < 3; ++a) {
                const auto& d = dirs[size_t(a) + m_first];
                if (!d) bad("has 'none' as the space direction of spatial axis ", a + int(m_first));
                for (int b = 0; b < 3; ++b) m[a][b] = (*d)[size_t(b)];
            }
            for (int a = 0; a < 3; ++a) {
                const double len = std::sqrt(m[a][0] * m[a][0] + m[a][1] * m[a][1] +
                                             m[a][2] * m[a][2]);
                if (!std::isfinite(len) || len == 0.0)
                    bad("has a zero or non-finite space direction for axis ", a + int(m_first),
                        " in 'space directions: ", *field("space directions"), "'");
                // Off-diagonal entries below 1e-6 of the axis length are rounding (a frame
                // turned by under a microradian), not a rotation.
                for (int b = 0; b < 3; ++b)
                    if (b != a && std::abs(m[a][b]) > 1e-6 * len)
                        bad("has 'space directions: ", *field("space directions"),
                            "', a frame that is not axis-aligned (the 3x3 matrix is not "
                            "diagonal); vmls reads grids along x, y and z only, so resample the "
                            "volume onto an axis-aligned grid first");
                step[a] = m[a][a];
            }
        } else if (field("spacings")) {
            const std::vector<double> s = perAxisNumbers("spacings");
            for (int a = 0; a < 3; ++a) {
                const double v = s[size_t(a) + m_first];
                if (std::isnan(v)) continue;  // unknown spacing: unit steps
                if (!std::isfinite(v) || v == 0.0)
                    bad("has the spacing ", v, " on axis ", a + int(m_first),
                        "; a spacing must be finite and non-zero");
                step[a] = v;
            }
        } else if (!mins.empty() && !maxs.empty()) {
            for (int a = 0; a < 3; ++a) {
                const size_t f = size_t(a) + m_first;
                if (!std::isfinite(mins[f]) || !std::isfinite(maxs[f])) continue;
                const double n = double(m_sizes[f]);
                const double cells = centers[f] == Center::Cell ? n : n - 1.0;
                if (cells > 0.0 && maxs[f] != mins[f]) step[a] = (maxs[f] - mins[f]) / cells;
            }
        }
        if (const std::string* o = field("space origin")) {
            const std::vector<double> v = parseVector(*o, "space origin");
            for (int a = 0; a < 3; ++a) origin[a] = v[size_t(a)];
        } else if (!mins.empty() && !field("space directions")) {
            for (int a = 0; a < 3; ++a) {
                const size_t f = size_t(a) + m_first;
                if (!std::isfinite(mins[f])) continue;
                // Cell-centred samples sit half a step inside the axis' lower edge.
                origin[a] = mins[f] + (centers[f] == Center::Cell ? 0.5 * step[a] : 0.0);
            }
        }
        for (int a = 0; a < 3; ++a)
            if (!std::isfinite(origin[a]))
                bad("has a non-finite origin on axis ", a + int(m_first));
    }

    /// Reverses the order of samples along `axis`.
    static void flip(RegularGrid& grid, int axis) {
        const uvec3 d = grid.dims;
        for (uint32_t k = 0; k < d.z; ++k)
            for (uint32_t j = 0; j < d.y; ++j)
                for (uint32_t i = 0; i < d.x; ++i) {
                    uvec3 p(i, j, k);
                    uvec3 q = p;
                    q[axis] = d[axis] - 1 - p[axis];
                    if (q[axis] <= p[axis]) continue;
                    std::swap(grid.values[grid.index(p.x, p.y, p.z)],
                              grid.values[grid.index(q.x, q.y, q.z)]);
                }
    }

    fs::path m_file;
    std::vector<unsigned char> m_bytes;
    Header m_header;
    size_t m_dimension = 0;
    size_t m_first = 0;  // the first spatial axis: 1 when axis 0 holds vector components
    Scalar m_type = Scalar::U8;
    Encoding m_encoding = Encoding::Raw;
    std::vector<uint64_t> m_sizes;
    uint64_t m_count = 0;  // samples in the file, vector components included
    bool m_bigEndian = false;
    uint64_t m_lineSkip = 0;
    int64_t m_byteSkip = 0;
    size_t m_spaceDim = 0;
};

}  // namespace

RegularGrid readNrrd(const std::filesystem::path& file) { return Reader(file).read(); }

}  // namespace vmls
