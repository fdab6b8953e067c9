// NRRD volumes: exact values of a linear field in every type and byte order, spacing and origin
// from spacings and space directions, flipped axes, detached, listed and compressed data, and one
// clear error for each kind of bad file. Fixtures: tests/data/nrrd (make_nrrd_fixtures.py).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "volume/nrrd.h"
#include "volume/regular_grid.h"

namespace vmls {
namespace {

const std::filesystem::path kData = std::filesystem::path(VMLS_SOURCE_DIR) / "tests/data/nrrd";

/// The field the fixtures hold: f(i, j, k) = 1 + i + 10 j + 100 k on 4 x 3 x 2 samples.
float linear(uint32_t i, uint32_t j, uint32_t k) { return float(1 + i + 10 * j + 100 * k); }

void expectLinear(const RegularGrid& g, const std::string& name) {
    ASSERT_EQ(g.dims, uvec3(4, 3, 2)) << name;
    ASSERT_EQ(g.values.size(), 24u) << name;
    for (uint32_t k = 0; k < 2; ++k)
        for (uint32_t j = 0; j < 3; ++j)
            for (uint32_t i = 0; i < 4; ++i)
                EXPECT_EQ(g.values[g.index(i, j, k)], linear(i, j, k))
                    << name << " at (" << i << ", " << j << ", " << k << ")";
    EXPECT_EQ(g.minValue, 1.0) << name;
    EXPECT_EQ(g.maxValue, 124.0) << name;
}

std::string errorOf(const std::filesystem::path& file) {
    try {
        readNrrd(file);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

/// The message names the file and contains `part`.
void expectError(const std::string& name, const std::string& part) {
    const std::string message = errorOf(kData / name);
    EXPECT_NE(message.find(name), std::string::npos) << message;
    EXPECT_NE(message.find(part), std::string::npos) << message;
}

TEST(Nrrd, EveryTypeAndByteOrderHoldsTheExactLinearField) {
    for (const char* name :
         {"linear_i1", "linear_u1", "linear_le_i2", "linear_be_i2", "linear_le_u2", "linear_be_u2",
          "linear_le_i4", "linear_be_i4", "linear_le_u4", "linear_le_i8", "linear_be_u8",
          "linear_le_f4", "linear_be_f4", "linear_le_f8", "linear_be_f8"}) {
        const RegularGrid g = readNrrd(kData / (std::string(name) + ".nrrd"));
        expectLinear(g, name);
        EXPECT_EQ(g.spacing, dvec3(1.0)) << name;
        EXPECT_EQ(g.origin, dvec3(0.0)) << name;
    }
}

TEST(Nrrd, SpacingsAndAxisMinsGiveSpacingAndOrigin) {
    const RegularGrid g = readNrrd(kData / "spacings.nrrd");
    expectLinear(g, "spacings");
    EXPECT_EQ(g.spacing, dvec3(0.5, 2.0, 3.0));
    EXPECT_EQ(g.origin, dvec3(1.0, 2.0, 3.0));
}

TEST(Nrrd, SlicerHeaderWithSpaceDirectionsAndGzip) {
    const RegularGrid g = readNrrd(kData / "slicer.nrrd");
    expectLinear(g, "slicer");
    EXPECT_EQ(g.spacing, dvec3(0.5, 0.5, 1.2));
    EXPECT_EQ(g.origin, dvec3(-10.0, 20.5, 3.0));
}

TEST(Nrrd, NegativeDirectionsFlipTheAxisAndKeepWorldPositions) {
    const RegularGrid g = readNrrd(kData / "flipped.nrrd");
    ASSERT_EQ(g.dims, uvec3(4, 3, 2));
    EXPECT_EQ(g.spacing, dvec3(0.5, 1.0, 2.0));
    // The file's sample (i, j, k) sits at (10 - 0.5 i, 20 + j, 30 - 2 k).
    EXPECT_EQ(g.origin, dvec3(10.0 - 0.5 * 3, 20.0, 30.0 - 2.0 * 1));
    for (uint32_t k = 0; k < 2; ++k)
        for (uint32_t j = 0; j < 3; ++j)
            for (uint32_t i = 0; i < 4; ++i) {
                const uint32_t fi = 3 - i, fk = 1 - k;
                EXPECT_EQ(g.values[g.index(i, j, k)], linear(fi, j, fk));
                EXPECT_EQ(g.position(i, j, k),
                          dvec3(10.0 - 0.5 * fi, 20.0 + j, 30.0 - 2.0 * fk));
            }
}

TEST(Nrrd, DetachedRawAndGzipData) {
    const RegularGrid raw = readNrrd(kData / "detached_raw.nhdr");
    expectLinear(raw, "detached_raw");
    EXPECT_EQ(raw.spacing, dvec3(1.0, 1.0, 2.0));
    expectLinear(readNrrd(kData / "detached_gz.nhdr"), "detached_gz");
}

TEST(Nrrd, TextBzip2AndTheOldestMagic) {
    expectLinear(readNrrd(kData / "text.nrrd"), "text");
    expectLinear(readNrrd(kData / "bzip2.nrrd"), "bzip2");
    expectLinear(readNrrd(kData / "old_magic.nrrd"), "old_magic");
}

TEST(Nrrd, ListedAndNumberedDataFiles) {
    expectLinear(readNrrd(kData / "list.nhdr"), "list");
    expectLinear(readNrrd(kData / "printf.nhdr"), "printf");
}

TEST(Nrrd, LineSkipAndByteSkipIncludingDataAtTheEnd) {
    expectLinear(readNrrd(kData / "byte_skip_end.nhdr"), "byte_skip_end");
    expectLinear(readNrrd(kData / "line_skip.nhdr"), "line_skip");
}

TEST(Nrrd, VectorFieldBecomesItsMagnitude) {
    const RegularGrid g = readNrrd(kData / "vector.nrrd");
    ASSERT_EQ(g.dims, uvec3(4, 3, 2));
    for (uint32_t k = 0; k < 2; ++k)
        for (uint32_t j = 0; j < 3; ++j)
            for (uint32_t i = 0; i < 4; ++i)
                EXPECT_EQ(g.values[g.index(i, j, k)], 5.0f * linear(i, j, k));
}

TEST(NrrdErrors, TruncatedData) { expectError("bad_truncated.nrrd", "is truncated"); }
TEST(NrrdErrors, MissingDataFile) { expectError("bad_missing_data.nhdr", "nowhere.raw"); }
TEST(NrrdErrors, MissingFile) {
    const std::string message = errorOf(kData / "no_such.nrrd");
    EXPECT_NE(message.find("no_such.nrrd' does not exist"), std::string::npos) << message;
}
TEST(NrrdErrors, CorruptGzip) { expectError("bad_gzip.nrrd", "corrupt gzip data"); }
TEST(NrrdErrors, TruncatedBzip2) { expectError("bad_bzip2.nrrd", "bzip2"); }
TEST(NrrdErrors, HeaderWithoutSizesTypeOrEncoding) {
    expectError("bad_no_sizes.nrrd", "has no 'sizes' field");
    expectError("bad_no_type.nrrd", "has no 'type' field");
    expectError("bad_no_encoding.nrrd", "has no 'encoding' field");
}
TEST(NrrdErrors, SizesThatOverflowOrAreZero) {
    expectError("bad_sizes_overflow.nrrd", "more samples along one axis");
    expectError("bad_size_zero.nrrd", "every size must be a whole number of at least 1");
}
TEST(NrrdErrors, WrongDimension) { expectError("bad_dimension.nrrd", "'dimension: 2'"); }
TEST(NrrdErrors, NonDiagonalSpaceDirections) {
    expectError("bad_rotated.nrrd", "(0.5,0.5,0) (-0.5,0.5,0) (0,0,1)', a frame that is not "
                                    "axis-aligned");
}
TEST(NrrdErrors, NanValues) { expectError("bad_nan.nrrd", "sample (i, j, k) = (1, 2, 1) is nan"); }
TEST(NrrdErrors, UnknownEncoding) { expectError("bad_encoding.nrrd", "'encoding: lz77'"); }

/// Headers written here for the cases a fixture file would only repeat.
class NrrdHeaders : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = std::filesystem::temp_directory_path() /
                cat("vmls_test_nrrd_", ::getpid(), "_", info->name());
        std::filesystem::create_directories(m_dir);
    }
    void TearDown() override { std::filesystem::remove_all(m_dir); }

    std::string errorOfHeader(const std::string& header) {
        const auto path = m_dir / "h.nrrd";
        std::ofstream(path, std::ios::binary) << header;
        return errorOf(path);
    }

    std::filesystem::path m_dir;
};

TEST_F(NrrdHeaders, HexEncodingAndCellCentredAxisMinsAndMaxs) {
    const auto path = m_dir / "hex.nrrd";
    std::ofstream(path, std::ios::binary)
        << "NRRD0005\ntype: uint16\ndimension: 3\nsizes: 2 1 1\nendian: big\nencoding: hex\n"
           "centers: cell node node\naxis mins: 0 5 -1\naxis maxs: 4 5 -1\n\n01 02\n0A0b\n";
    const RegularGrid g = readNrrd(path);
    ASSERT_EQ(g.values.size(), 2u);
    EXPECT_EQ(g.values[0], 258.0f);
    EXPECT_EQ(g.values[1], 2571.0f);
    EXPECT_EQ(g.spacing, dvec3(2.0, 1.0, 1.0));  // 4 units over 2 cells
    EXPECT_EQ(g.origin, dvec3(1.0, 5.0, -1.0));  // the first cell's centre
}

TEST_F(NrrdHeaders, SpacesInsideDirectionVectorsAndAPermutationIsRefused) {
    const auto path = m_dir / "spaces.nrrd";
    std::ofstream(path, std::ios::binary)
        << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 2\nencoding: text\n"
           "space dimension: 3\nspace directions: (0.25, 0, 0) ( 0,2,0 ) (0,0,-1)\n"
           "space origin: (1, 2, 3)\n\n7 9\n";
    const RegularGrid g = readNrrd(path);
    EXPECT_EQ(g.spacing, dvec3(0.25, 2.0, 1.0));
    EXPECT_EQ(g.origin, dvec3(1.0, 2.0, 2.0));
    EXPECT_EQ(g.values[0], 9.0f);  // flipped along z
    const std::string m = errorOfHeader(
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nencoding: text\nspace: RAS\n"
        "space directions: (0,1,0) (1,0,0) (0,0,1)\n\n7\n");
    EXPECT_NE(m.find("not axis-aligned"), std::string::npos) << m;
}

TEST_F(NrrdHeaders, ProductOfSizesThatOverflows) {
    const std::string m = errorOfHeader(
        "NRRD0004\ntype: double\ndimension: 3\nsizes: 4000000000 4000000000 4000000000\n"
        "encoding: raw\nendian: little\n\n");
    EXPECT_NE(m.find("overflows 64 bits"), std::string::npos) << m;
}

TEST_F(NrrdHeaders, BlockTypeAndBadMagicAreRefused) {
    EXPECT_NE(errorOfHeader("NRRD0004\ntype: block\ndimension: 3\nsizes: 1 1 1\n"
                            "encoding: raw\n\n")
                  .find("'type: block'"),
              std::string::npos);
    EXPECT_NE(errorOfHeader("NRRD0009\n").find("is not a NRRD file"), std::string::npos);
    EXPECT_NE(errorOfHeader("P6\n").find("is not a NRRD file"), std::string::npos);
}

TEST_F(NrrdHeaders, FourDimensionsNeedAVectorFirstAxis) {
    const std::string m = errorOfHeader(
        "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 2 2 2\nencoding: raw\n\n");
    EXPECT_NE(m.find("is 4-D with no 'kinds' field"), std::string::npos) << m;
}

TEST_F(NrrdHeaders, LongerDataThanSizesIsRefused) {
    const std::string m = errorOfHeader(
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 2\nencoding: raw\n\nabc");
    EXPECT_NE(m.find("has 1 bytes more in the data after the header"), std::string::npos) << m;
}

}  // namespace
}  // namespace vmls
