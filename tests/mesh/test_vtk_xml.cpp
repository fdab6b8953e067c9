// Tests of the VTK XML reader on files VTK 9 wrote (tests/mesh/make_vtk_xml_fixtures.py): every
// data set type, encoding, compressor, header type, byte order and numeric type gives the same
// exact values, and bad input (truncated, short arrays, corrupt blocks, bad XML, missing arrays,
// NaN, bad cell ids, absurd extents and sizes) is refused with a sentence naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/mesh_io.h"
#include "mesh/tet_mesh.h"
#include "mesh/vtk_xml.h"

namespace fs = std::filesystem;
using namespace vmls;

namespace {

const fs::path kData = fs::path(VMLS_SOURCE_DIR) / "tests" / "mesh" / "data" / "vtk_xml";

const char* const kTypes[] = {"Int8",   "UInt8",  "Int16",  "UInt16",  "Int32",
                              "UInt32", "Int64",  "UInt64", "Float32", "Float64"};

fs::path scratch() {
    fs::path d = fs::path(VMLS_TEST_OUT) / "vtk_xml";
    fs::create_directories(d);
    return d;
}

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

fs::path writeFile(const std::string& name, const std::string& bytes) {
    fs::path p = scratch() / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
}

/// `text` with the first `from` replaced by `to` (the test fails when there is none).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

template <class F>
std::string errorOf(F f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

VtkDataset read(const std::string& name, const std::string& array = "") {
    MeshReadOptions o;
    o.arrayName = array;
    return readVtkXml(kData / name, o);
}

/// The error of reading `bytes` as a file named `name` (which the message must name).
std::string errorOfBytes(const std::string& name, const std::string& bytes,
                         const std::string& array = "") {
    const fs::path p = writeFile(name, bytes);
    std::string e = errorOf([&] {
        MeshReadOptions o;
        o.arrayName = array;
        readVtkXml(p, o);
    });
    EXPECT_NE(e.find(p.string()), std::string::npos) << e;
    return e;
}

// The image: extent (2..6, 0..3, 1..3), origin (-1, 0.5, 2), spacing (0.5, 1, 0.25).
constexpr double kOrigin[3] = {-1.0 + 2 * 0.5, 0.5, 2.0 + 1 * 0.25};
constexpr double kSpacing[3] = {0.5, 1.0, 0.25};

double imageF(size_t i, size_t j, size_t k) {
    return (kOrigin[0] + double(i) * kSpacing[0]) + 2 * (kOrigin[1] + double(j) * kSpacing[1]) +
           3 * (kOrigin[2] + double(k) * kSpacing[2]);
}

void expectImage(const VtkDataset& d) {
    EXPECT_EQ(d.type, "structured_points");
    EXPECT_EQ(d.dims, glm::uvec3(5, 4, 3));
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(d.origin[a], kOrigin[a]) << a;
        EXPECT_EQ(d.spacing[a], kSpacing[a]) << a;
    }
    EXPECT_TRUE(d.mesh.points.empty());
    ASSERT_EQ(d.mesh.values.size(), 60u);
    EXPECT_EQ(d.mesh.valueName, "f");
    for (size_t k = 0, n = 0; k < 3; ++k)
        for (size_t j = 0; j < 4; ++j)
            for (size_t i = 0; i < 5; ++i, ++n) EXPECT_EQ(d.mesh.values[n], imageF(i, j, k)) << n;
}

std::vector<std::string> matrixFiles() {
    std::vector<std::string> files;
    for (const char* mode : {"binary", "raw", "b64"})
        for (const char* comp : {"none", "zlib", "lz4", "lzma"})
            for (const char* header : {"32", "64"})
                for (const char* order : {"le", "be"})
                    files.push_back(std::string("img_") + mode + "_" + comp + "_" + header + "_" +
                                    order + ".vti");
    return files;
}

void expectSameData(const VtkDataset& a, const VtkDataset& b, const std::string& what) {
    EXPECT_EQ(a.type, b.type) << what;
    EXPECT_EQ(a.dims, b.dims) << what;
    EXPECT_EQ(a.origin, b.origin) << what;
    EXPECT_EQ(a.spacing, b.spacing) << what;
    EXPECT_EQ(a.mesh.valueName, b.mesh.valueName) << what;
    EXPECT_EQ(a.mesh.values, b.mesh.values) << what;
    EXPECT_EQ(a.mesh.points, b.mesh.points) << what;
    EXPECT_EQ(a.mesh.tets, b.mesh.tets) << what;
    EXPECT_EQ(a.mesh.cellCounts, b.mesh.cellCounts) << what;
}

TEST(VtkXml, ImageAscii) {
    const VtkDataset d = read("img_ascii.vti");
    expectImage(d);
    EXPECT_EQ(d.mesh.format, "vtk xml ImageData ascii");
}

TEST(VtkXml, EveryEncodingCompressorHeaderAndByteOrderGivesTheSameImage) {
    std::vector<std::string> arrays = {"", "v"};
    arrays.insert(arrays.end(), std::begin(kTypes), std::end(kTypes));
    for (const std::string& array : arrays) {
        const VtkDataset ref = read("img_ascii.vti", array);
        for (const std::string& file : matrixFiles()) {
            const VtkDataset d = read(file, array);
            expectSameData(d, ref, file + " " + array);
        }
    }
    for (const std::string& file : matrixFiles()) expectImage(read(file));
}

TEST(VtkXml, FormatNamesEncodingCompressorAndByteOrder) {
    EXPECT_EQ(read("img_binary_zlib_32_le.vti").mesh.format, "vtk xml ImageData binary zlib");
    EXPECT_EQ(read("img_raw_lz4_64_be.vti").mesh.format,
              "vtk xml ImageData appended raw lz4 big-endian");
    EXPECT_EQ(read("img_b64_lzma_32_le.vti").mesh.format, "vtk xml ImageData appended base64 lzma");
    EXPECT_EQ(read("img_b64_none_64_le.vti").mesh.format, "vtk xml ImageData appended base64");
}

TEST(VtkXml, EveryNumericTypeGivesItsExactValues) {
    for (const std::string& file : {std::string("img_ascii.vti"), std::string("img_raw_none_64_be.vti"),
                                    std::string("img_binary_lzma_32_le.vti")}) {
        for (const char* type : kTypes) {
            const bool isSigned = type[0] == 'I' || type[0] == 'F';
            const bool isFloat = type[0] == 'F';
            const VtkDataset d = read(file, type);
            EXPECT_EQ(d.mesh.valueName, type);
            ASSERT_EQ(d.mesh.values.size(), 60u);
            for (size_t k = 0, n = 0; k < 3; ++k)
                for (size_t j = 0; j < 4; ++j)
                    for (size_t i = 0; i < 5; ++i, ++n) {
                        const double g = double(i + 2 * j + 3 * k);
                        EXPECT_EQ(d.mesh.values[n], isSigned && !isFloat ? g - 8 : g)
                            << file << " " << type << " " << n;
                    }
        }
    }
}

TEST(VtkXml, AVectorArrayGivesItsMagnitude) {
    const VtkDataset d = read("img_b64_zlib_64_be.vti", "v");
    EXPECT_EQ(d.mesh.valueName, "|v|");
    for (size_t k = 0, n = 0; k < 3; ++k)
        for (size_t j = 0; j < 4; ++j)
            for (size_t i = 0; i < 5; ++i, ++n) {
                const float x = float(kOrigin[0] + double(i) * kSpacing[0]);
                const float y = float(kOrigin[1] + double(j) * kSpacing[1]);
                const float z = float(kOrigin[2] + double(k) * kSpacing[2]);
                EXPECT_DOUBLE_EQ(d.mesh.values[n], std::sqrt(double(x) * x + double(y) * y +
                                                             double(z) * z));
            }
}

TEST(VtkXml, ValuesThatAreNotFloatsWarnOnce) {
    testing::internal::CaptureStderr();
    const VtkDataset d = read("img_raw_zlib_32_le.vti", "inexact");
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("warning: "), std::string::npos) << err;
    EXPECT_NE(err.find("img_raw_zlib_32_le.vti"), std::string::npos) << err;
    EXPECT_NE(err.find("'inexact' (Float64)"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_EQ(d.mesh.values[1], 0.1);  // the reader keeps the double; the warning is the point
    testing::internal::CaptureStderr();
    read("img_raw_zlib_32_le.vti", "Float64");
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(VtkXml, ImagePiecesAreAssembledIntoTheWholeExtent) {
    const VtkDataset d = read("img_pieces.vti");
    expectImage(d);
    expectSameData(read("img_pieces.vti", "Int16"), read("img_ascii.vti", "Int16"), "pieces");
}

TEST(VtkXml, ImageDirectionMustBeTheIdentity) {
    const std::string e = errorOf([] { read("img_rotated.vti"); });
    EXPECT_NE(e.find("img_rotated.vti: the ImageData's Direction '0 -1 0 1 0 0 0 0 1' is not the "
                     "identity"),
              std::string::npos)
        << e;
}

TEST(VtkXml, ImageNanValueIsRefused) {
    const std::string e = errorOf([] { read("img_nan.vti"); });
    EXPECT_NE(e.find("img_nan.vti: the value of point 5 (i, j, k = 1, 0, 1) is nan"),
              std::string::npos)
        << e;
}

void expectStructuredGrid(const VtkDataset& d, const std::string& what) {
    EXPECT_EQ(d.type, "structured_grid") << what;
    EXPECT_EQ(d.dims, glm::uvec3(4, 3, 2)) << what;
    ASSERT_EQ(d.mesh.points.size(), 24u) << what;
    ASSERT_EQ(d.mesh.values.size(), 24u) << what;
    EXPECT_TRUE(d.mesh.tets.empty());
    for (size_t k = 0, n = 0; k < 2; ++k)
        for (size_t j = 0; j < 3; ++j)
            for (size_t i = 0; i < 4; ++i, ++n) {
                const dvec3 p(double(i) + 0.5 * double(j), double(j), double(k) + 0.25 * double(i));
                EXPECT_EQ(d.mesh.points[n], p) << what << " " << n;
                EXPECT_EQ(d.mesh.values[n], p.x + 2 * p.y + 3 * p.z) << what << " " << n;
            }
}

TEST(VtkXml, StructuredGrid) {
    for (const char* f : {"sgrid_ascii.vts", "sgrid_binary_zlib.vts", "sgrid_pieces_lz4.vts"})
        expectStructuredGrid(read(f), f);
    EXPECT_EQ(read("sgrid_binary_zlib.vts").mesh.format, "vtk xml StructuredGrid binary zlib");
}

TEST(VtkXml, RectilinearGridPointsAreMadeXFastest) {
    const double xs[] = {0, 1, 3, 6}, ys[] = {0, 2, 3}, zs[] = {-1, 1};
    for (const char* f : {"rgrid_ascii.vtr", "rgrid_b64_lzma_64_be.vtr"}) {
        const VtkDataset d = read(f);
        EXPECT_EQ(d.type, "rectilinear_grid");
        EXPECT_EQ(d.dims, glm::uvec3(4, 3, 2));
        ASSERT_EQ(d.mesh.points.size(), 24u);
        for (size_t k = 0, n = 0; k < 2; ++k)
            for (size_t j = 0; j < 3; ++j)
                for (size_t i = 0; i < 4; ++i, ++n) {
                    EXPECT_EQ(d.mesh.points[n], dvec3(xs[i], ys[j], zs[k])) << f << " " << n;
                    EXPECT_EQ(d.mesh.values[n], xs[i] + 2 * ys[j] + 3 * zs[k]) << f << " " << n;
                }
    }
}

TEST(VtkXml, MixedCellsBecomeAConformingTetMesh) {
    const VtkDataset ref = read("mixed_ascii.vtu");
    for (const char* f : {"mixed_ascii.vtu", "mixed_binary_zlib.vtu", "mixed_raw_lzma_64_be.vtu"}) {
        const VtkDataset d = read(f);
        EXPECT_EQ(d.type, "unstructured_grid");
        const TetMesh& m = d.mesh;
        ASSERT_EQ(m.points.size(), 16u) << f;
        EXPECT_EQ(m.valueName, "f");
        for (size_t i = 0; i < m.points.size(); ++i)
            EXPECT_EQ(m.values[i], m.points[i].x + 2 * m.points[i].y + 3 * m.points[i].z) << f;
        const std::map<uint32_t, size_t> counts{{1, 1}, {10, 1}, {11, 1}, {12, 1}, {13, 1}, {14, 1}};
        EXPECT_EQ(m.cellCounts, counts) << f;
        EXPECT_EQ(m.skippedCells, 1u) << f;  // the vertex
        double volume = 0;
        for (const Tet& t : m.tets) volume += tetVolume(m, t);
        // hexahedron 1, wedge 1/4, pyramid 1/6, tet 1/12, voxel 1
        EXPECT_NEAR(volume, 2.5, 1e-12) << f;
        expectSameData(d, ref, f);
    }
    EXPECT_EQ(read("mixed_raw_lzma_64_be.vtu").mesh.format,
              "vtk xml UnstructuredGrid appended raw lzma big-endian");
}

TEST(VtkXml, VertexCellsNoCellsAndPolyDataAreScatteredPoints) {
    const VtkDataset v = read("cloud_vertices.vtu");
    EXPECT_TRUE(v.mesh.scattered());
    EXPECT_EQ(v.mesh.points.size(), 12u);
    EXPECT_EQ(v.mesh.valueName, "|v|");  // the only array has three components
    EXPECT_EQ(v.mesh.cellCounts, (std::map<uint32_t, size_t>{{1, 12}}));
    for (size_t i = 0; i < 12; ++i) {
        const glm::vec3 p(v.mesh.points[i]);
        EXPECT_DOUBLE_EQ(v.mesh.values[i], std::sqrt(double(p.x) * p.x + double(p.y) * p.y +
                                                     double(p.z) * p.z));
    }
    const VtkDataset n = read("cloud_nocells.vtu");
    EXPECT_TRUE(n.mesh.scattered());
    EXPECT_EQ(n.mesh.points, v.mesh.points);
    const VtkDataset p = read("cloud.vtp");
    EXPECT_EQ(p.type, "polydata");
    EXPECT_TRUE(p.mesh.scattered());
    EXPECT_EQ(p.skippedCells, 12u);
    EXPECT_EQ(p.mesh.valueName, "w");  // no Scalars: the first one-component array
    EXPECT_EQ(p.mesh.points, v.mesh.points);
    const VtkDataset pieces = read("cloud_pieces.vtu");
    EXPECT_EQ(pieces.mesh.points, v.mesh.points);
    for (const VtkDataset* d : {&n, &p, &pieces}) {
        ASSERT_EQ(d->mesh.values.size(), 12u);
        for (size_t i = 0; i < 12; ++i) {
            const dvec3 q = d->mesh.points[i];
            EXPECT_EQ(d->mesh.values[i], q.x + 2 * q.y + 3 * q.z) << d->mesh.file << " " << i;
        }
    }
}

// Bad input: each refusal is one sentence that names the file and the problem.

TEST(VtkXmlBad, TruncatedFiles) {
    for (const char* f : {"img_ascii.vti", "img_raw_zlib_32_le.vti", "img_binary_lz4_64_be.vti",
                          "mixed_raw_lzma_64_be.vtu"}) {
        const std::string text = readText(kData / f);
        for (double cut : {0.1, 0.5, 0.9, 0.99}) {
            const std::string e =
                errorOfBytes(std::string("cut_") + f, text.substr(0, size_t(cut * double(text.size()))));
            EXPECT_FALSE(e.empty()) << f << " " << cut;
        }
    }
    const std::string raw = readText(kData / "img_raw_zlib_32_le.vti");
    EXPECT_NE(errorOfBytes("cut.vti", raw.substr(0, raw.size() * 9 / 10)).find("is truncated"),
              std::string::npos);
}

TEST(VtkXmlBad, ArraysShorterOrLongerThanThePointsNeed) {
    const std::string img = readText(kData / "img_ascii.vti");
    // The f array's first value (7.75 at the data's first point) removed.
    const size_t at = img.find(">", img.find("Name=\"f\"")) + 1;
    std::string shortF = img;
    shortF.replace(shortF.find("7.75", at), 4, "");
    EXPECT_NE(errorOfBytes("short.vti", shortF).find("point DataArray 'f' (byte "),
              std::string::npos);
    EXPECT_NE(errorOfBytes("short.vti", shortF).find(": has 59 values, 60 tuples of 1 need 60"),
              std::string::npos);
    const std::string vtu = readText(kData / "mixed_ascii.vtu");
    EXPECT_NE(errorOfBytes("more_points.vtu",
                           replaced(vtu, "NumberOfPoints=\"16\"", "NumberOfPoints=\"17\""))
                  .find("has 48 values, 17 tuples of 3 need 51"),
              std::string::npos);
    EXPECT_NE(errorOfBytes("more_cells.vtu",
                           replaced(vtu, "NumberOfCells=\"6\"", "NumberOfCells=\"7\""))
                  .find("has 6 values, 7 tuples of 1 need 7"),
              std::string::npos);
    // Binary: the byte count in the header differs from what the extent needs.
    std::string raw = readText(kData / "img_raw_none_32_le.vti");
    const size_t data = raw.find('_', raw.find("<AppendedData")) + 1;
    raw[data] = char(236);  // 240 bytes -> 236
    EXPECT_NE(errorOfBytes("bytes.vti", raw).find("the header gives 236 bytes, the array needs 240"),
              std::string::npos);
}

std::string appendedWithFirstBlock(const std::string& file, size_t headerBytes, size_t from,
                                   size_t count, char byte) {
    std::string raw = readText(kData / file);
    const size_t data = raw.find('_', raw.find("<AppendedData")) + 1 + headerBytes;
    for (size_t i = from; i < from + count; ++i) raw[data + i] = byte;
    return raw;
}

TEST(VtkXmlBad, CorruptCompressedBlocks) {
    // The f array comes first: a 16-byte header (one block), then its compressed bytes. LZ4 has
    // no checksum: a block is found corrupt only where its tokens run past the data.
    for (const char* f : {"img_raw_zlib_32_le.vti", "img_raw_lzma_32_le.vti", "img_raw_lz4_32_le.vti"}) {
        const std::string e = errorOfBytes("corrupt.vti", appendedWithFirstBlock(f, 16, 0, 8, '\xff'));
        EXPECT_NE(e.find("point DataArray 'f' (byte "), std::string::npos) << f << ": " << e;
        EXPECT_NE(e.find(": a compressed block is corrupt ("), std::string::npos) << f << ": " << e;
    }
}

TEST(VtkXmlBad, BlockHeadersThatClaimMoreThanTheFileHolds) {
    std::string blocks = readText(kData / "img_raw_zlib_32_le.vti");
    const size_t data = blocks.find('_', blocks.find("<AppendedData")) + 1;
    std::string many = blocks;
    std::memcpy(&many[data], "\x00\x00\x00\x10", 4);  // 2^28 blocks
    EXPECT_NE(errorOfBytes("blocks.vti", many)
                  .find("the compression header gives 268435456 blocks, more than the "),
              std::string::npos);
    std::string big = blocks;
    std::memcpy(&big[data + 12], "\x00\x00\x00\x7f", 4);  // block 0 compressed: 2 GiB
    EXPECT_NE(errorOfBytes("block_size.vti", big).find("block 0 is 2130706432 bytes compressed, but only "),
              std::string::npos);
    // Uncompressed: an extent of 60,000 points along x, and the header claiming the bytes it
    // needs; the file holds far fewer.
    std::string raw = readText(kData / "img_raw_none_32_le.vti");
    while (raw.find("2 6 0 3 1 3") != std::string::npos)
        raw = replaced(raw, "2 6 0 3 1 3", "2 60000 0 3 1 3");
    const size_t at = raw.find('_', raw.find("<AppendedData")) + 1;
    const uint32_t need = 59999 * 4 * 3 * 4;
    std::memcpy(&raw[at], &need, 4);
    EXPECT_NE(errorOfBytes("wide.vti", raw).find("the header gives 2879952 bytes, but only "),
              std::string::npos);
}

TEST(VtkXmlBad, BadXml) {
    const std::string img = readText(kData / "img_ascii.vti");
    const std::string e = errorOfBytes("bad.vti", replaced(img, "</PointData>", ""));
    EXPECT_NE(e.find(": bad XML at byte "), std::string::npos) << e;
    EXPECT_NE(e.find("Start-end tags mismatch"), std::string::npos) << e;
    EXPECT_NE(errorOfBytes("not_vtk.vti", "<a/>").find(": not a VTK XML file (no <VTKFile>"),
              std::string::npos);
    EXPECT_NE(errorOfBytes("empty.vti", "").find(": bad XML at byte 0: "), std::string::npos);
    EXPECT_NE(errorOfBytes("words.vti", replaced(img, "7.75 8.25", "7.75x 8.25"))
                  .find("value 0 '7.75x' is not a number"),
              std::string::npos);
    EXPECT_NE(errorOfBytes("base64.vti",
                           replaced(readText(kData / "img_binary_none_32_le.vti"), "8AAAAAAA+E",
                                    "8AAA*AAA+E"))
                  .find("the base64 data has the invalid character code 42"),
              std::string::npos);
    EXPECT_NE(errorOfBytes("type.vti", replaced(img, "type=\"Float32\" Name=\"f\"",
                                                "type=\"Bit\" Name=\"f\""))
                  .find("type 'Bit' is not one vmls reads"),
              std::string::npos);
}

TEST(VtkXmlBad, ArraysThatDoNotExist) {
    const std::string e = errorOf([] { read("img_ascii.vti", "nope"); });
    EXPECT_NE(e.find("img_ascii.vti: no point array named 'nope' (it has: f, Int8, UInt8, Int16, "
                     "UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64, v, inexact)"),
              std::string::npos)
        << e;
    const std::string img = readText(kData / "img_ascii.vti");
    std::string none = img;
    const size_t a = none.find("<PointData"), b = none.find("</PointData>");
    none.replace(a, b - a, "<PointData>");
    EXPECT_NE(errorOfBytes("none.vti", none).find(": has no point data arrays; vmls needs one value "
                                                  "per point"),
              std::string::npos);
}

TEST(VtkXmlBad, NanValuesInAMesh) {
    const std::string e = errorOf([] { read("tet_nan.vtu"); });
    EXPECT_NE(e.find("tet_nan.vtu: the value of point 2 is nan"), std::string::npos) << e;
}

TEST(VtkXmlBad, CellIndicesOutOfRange) {
    const std::string vtu = readText(kData / "mixed_ascii.vtu");
    const size_t at = vtu.find(">", vtu.find("Name=\"connectivity\"")) + 1;
    std::string bad = vtu;
    bad.replace(bad.find("0 1 2 3", at), 1, "99");
    const std::string e = errorOfBytes("bad_id.vtu", bad);
    EXPECT_NE(e.find("99"), std::string::npos) << e;
    const std::string pieces = readText(kData / "cloud_pieces.vtu");
    EXPECT_NE(errorOfBytes("piece_id.vtu", replaced(pieces, "0 1 2 3 4\n", "5 1 2 3 4\n"))
                  .find("has a cell with point id 5, but the piece has only 5 points"),
              std::string::npos);
    std::string negative = vtu;
    negative.replace(negative.find("0 1 2 3", at), 1, "-1");
    EXPECT_NE(errorOfBytes("negative_id.vtu", negative)
                  .find("entry 0 is -1, not an index (a whole number >= 0)"),
              std::string::npos);
}

TEST(VtkXmlBad, AbsurdOrNegativeExtents) {
    const std::string img = readText(kData / "img_ascii.vti");
    EXPECT_NE(errorOfBytes("negative.vti", replaced(img, "WholeExtent=\"2 6 0 3 1 3\"",
                                                    "WholeExtent=\"2 6 0 3 3 1\""))
                  .find("WholeExtent '2 6 0 3 3 1' is not an extent of 1 .. 65536 points per axis"),
              std::string::npos);
    EXPECT_NE(errorOfBytes("absurd.vti", replaced(img, "WholeExtent=\"2 6 0 3 1 3\"",
                                                  "WholeExtent=\"0 99999999999 0 3 1 3\""))
                  .find("is not an extent of"),
              std::string::npos);
    EXPECT_NE(errorOfBytes("outside.vti", replaced(img, "<Piece Extent=\"2 6 0 3 1 3\"",
                                                   "<Piece Extent=\"2 7 0 3 1 3\""))
                  .find("is outside the WholeExtent"),
              std::string::npos);
    EXPECT_NE(errorOfBytes("words.vti", replaced(img, "WholeExtent=\"2 6 0 3 1 3\"",
                                                 "WholeExtent=\"2 6 0 3 1\""))
                  .find("WholeExtent='2 6 0 3 1' must be 6 numbers"),
              std::string::npos);
}

TEST(VtkXmlBad, PiecesThatDoNotCoverTheWholeAndBadCounts) {
    const std::string img = readText(kData / "img_pieces.vti");
    const size_t second = img.find("<Piece", img.find("<Piece") + 1);
    std::string one = img;
    one.erase(second, one.find("</Piece>", second) + 8 - second);
    EXPECT_NE(errorOfBytes("one_piece.vti", one)
                  .find("the pieces hold 36 points, fewer than the WholeExtent's 60"),
              std::string::npos);
    const std::string vtu = readText(kData / "mixed_ascii.vtu");
    EXPECT_NE(errorOfBytes("count.vtu", replaced(vtu, "NumberOfPoints=\"16\"", "NumberOfPoints=\"-1\""))
                  .find("<Piece> NumberOfPoints='-1' is not a count (a whole number >= 0)"),
              std::string::npos);
}

TEST(VtkXmlBad, MissingFile) {
    EXPECT_NE(errorOf([] { readVtkXml(kData / "no_such.vti"); }).find("cannot open VTK XML file"),
              std::string::npos);
}

}  // namespace
