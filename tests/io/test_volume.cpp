// Regular grids: Marschner-Lobb values and gradient, raw files of every dtype and byte order,
// and the errors for wrong sizes, missing files and non-finite samples.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "scene/camera_resolution.h"
#include "scene/grid_loading.h"
#include "volume/regular_grid.h"

namespace vmls {
namespace {

/// A fresh folder under the system temp folder for one test, removed afterwards.
class RawFiles : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = std::filesystem::temp_directory_path() /
                cat("vmls_test_volume_", ::getpid(), "_", info->name());
        std::filesystem::create_directories(m_dir);
    }
    void TearDown() override { std::filesystem::remove_all(m_dir); }

    std::filesystem::path write(const std::string& name, const std::vector<unsigned char>& bytes) {
        const auto path = m_dir / name;
        std::ofstream out(path, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        return path;
    }

    static VolumeParams rawDesc(const std::filesystem::path& file, uvec3 dims, DType dtype,
                              bool bigEndian, uint64_t header = 0) {
        VolumeParams d;
        d.source = VolumeSource::Raw;
        d.file = file;
        d.dims = dims;
        d.origin = dvec3(0.0);
        d.spacing = dvec3(1.0, 2.0, 0.5);
        d.dtype = dtype;
        d.bigEndian = bigEndian;
        d.headerBytes = header;
        return d;
    }

    std::string errorOf(const VolumeParams& desc) {
        try {
            loadRegularGrid(desc, "scene.toml");
        } catch (const Error& e) {
            return e.what();
        }
        return "";
    }

    std::filesystem::path m_dir;
};

/// Appends the bytes of `v` in the given byte order.
template <class T>
void append(std::vector<unsigned char>& bytes, T v, bool bigEndian) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (bigEndian == (std::endian::native == std::endian::little))
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    bytes.insert(bytes.end(), b, b + sizeof(T));
}

/// The test values: sample n of a 3 x 2 x 2 grid.
const std::vector<double> kValues = {0, 1, 7, 200, 255, 3, 128, 64, 9, 10, 11, 12};
const std::vector<double> kSigned = {0, -1, 7, -32768, 32767, 3, -128, 64, 9, 1000, -11, 12};
const std::vector<double> kFloats = {0, -1.5, 7.25, 1e-30, 3e30, 3, -128, 0.1, 9, 10, -11, 12};

TEST(MarschnerLobb, KnownValues) {
    EXPECT_NEAR(marschnerLobb(dvec3(0, 0, 0)), 0.6, 1e-15);
    EXPECT_NEAR(marschnerLobb(dvec3(0, 0, 1)), 0.2, 1e-15);
    EXPECT_NEAR(marschnerLobb(dvec3(0, 0, -1)), 1.0, 1e-15);
    EXPECT_NEAR(marschnerLobb(dvec3(1, 0, 0)), 0.6, 1e-14);
    EXPECT_NEAR(marschnerLobb(dvec3(0, -1, 0)), 0.6, 1e-14);
    // cos(pi r / 2) = 1/12 makes the radial term cos(pi) = -1.
    const double r = 2.0 / std::numbers::pi * std::acos(1.0 / 12.0);
    EXPECT_NEAR(marschnerLobb(dvec3(r * 0.6, r * 0.8, 0)), 0.4, 1e-14);
}

TEST(MarschnerLobb, RangeIsZeroToOne) {
    for (double x = -1; x <= 1; x += 0.05)
        for (double y = -1; y <= 1; y += 0.05)
            for (double z = -1; z <= 1; z += 0.1) {
                const double v = marschnerLobb(dvec3(x, y, z));
                EXPECT_GE(v, 0.0);
                EXPECT_LE(v, 1.0);
            }
}

TEST(MarschnerLobb, GradientMatchesFiniteDifferences) {
    const double h = 1e-6;
    const dvec3 points[] = {{0, 0, 0},        {0.3, -0.2, 0.7}, {-0.9, 0.1, -0.4},
                            {0.01, 0.02, 0.5}, {0.5, 0.5, 0.5},  {-0.7, -0.6, 0.95},
                            {1e-9, 0, 0.3}};
    for (const dvec3& p : points) {
        const dvec3 g = marschnerLobbGradient(p);
        for (int a = 0; a < 3; ++a) {
            dvec3 e(0.0);
            e[a] = h;
            const double fd = (marschnerLobb(p + e) - marschnerLobb(p - e)) / (2 * h);
            EXPECT_NEAR(g[a], fd, 1e-6 * (1 + std::abs(fd)))
                << "axis " << a << " at (" << p.x << ", " << p.y << ", " << p.z << ")";
        }
    }
}

TEST(MarschnerLobb, GridSamplesTheFunction) {
    VolumeParams d;
    d.dims = uvec3(5, 7, 3);
    d.origin = dvec3(-1, -0.5, 0.2);
    d.spacing = dvec3(0.5, 0.25, 0.1);
    const RegularGrid g = loadRegularGrid(d, "scene.toml");
    EXPECT_EQ(g.dims, d.dims);
    ASSERT_EQ(g.values.size(), 5u * 7u * 3u);
    double lo = 1e9, hi = -1e9;
    for (uint32_t k = 0; k < 3; ++k)
        for (uint32_t j = 0; j < 7; ++j)
            for (uint32_t i = 0; i < 5; ++i) {
                const dvec3 p = d.origin + dvec3(i, j, k) * d.spacing;
                EXPECT_EQ(g.values[i + 5 * (j + 7 * k)], float(marschnerLobb(p)));
                lo = std::min(lo, double(float(marschnerLobb(p))));
                hi = std::max(hi, double(float(marschnerLobb(p))));
            }
    EXPECT_EQ(g.minValue, lo);
    EXPECT_EQ(g.maxValue, hi);
    EXPECT_EQ(g.box().hi, dvec3(1, 1, 0.4));
    EXPECT_EQ(g.unit(), 0.1);
}

TEST(MarschnerLobb, DefaultGrid) {
    const RegularGrid g = loadRegularGrid(VolumeParams{}, "scene.toml");
    EXPECT_EQ(g.values.size(), 41u * 41u * 41u);
    EXPECT_NEAR(g.values[g.index(20, 20, 20)], 0.6, 1e-6);
    EXPECT_GE(g.minValue, 0.0);
    EXPECT_LE(g.maxValue, 1.0);
    EXPECT_EQ(transferRange(VolumeParams{}, g.minValue, g.maxValue), dvec2(g.minValue, g.maxValue));
}

TEST_F(RawFiles, EveryDtypeAndByteOrder) {
    const uvec3 dims(3, 2, 2);
    for (bool big : {false, true}) {
        std::vector<unsigned char> u8, u16, i16, f32;
        for (size_t n = 0; n < 12; ++n) {
            u8.push_back(static_cast<unsigned char>(kValues[n]));
            append(u16, uint16_t(kValues[n] * 257), big);
            append(i16, int16_t(kSigned[n]), big);
            append(f32, float(kFloats[n]), big);
        }
        const std::string tag = big ? "_big" : "_little";
        struct Case {
            DType dtype;
            std::vector<unsigned char> bytes;
            std::vector<double> expect;
        };
        std::vector<double> u16Values;
        for (double v : kValues) u16Values.push_back(v * 257);
        std::vector<double> f32Values;
        for (double v : kFloats) f32Values.push_back(double(float(v)));
        const Case cases[] = {{DType::U8, u8, kValues},
                              {DType::U16, u16, u16Values},
                              {DType::I16, i16, kSigned},
                              {DType::F32, f32, f32Values}};
        for (const Case& c : cases) {
            const auto path = write(cat(toString(c.dtype), tag, ".raw"), c.bytes);
            const RegularGrid g = loadRegularGrid(rawDesc(path, dims, c.dtype, big), "scene.toml");
            SCOPED_TRACE(path.string());
            ASSERT_EQ(g.values.size(), 12u);
            for (size_t n = 0; n < 12; ++n) EXPECT_EQ(double(g.values[n]), c.expect[n]) << n;
            EXPECT_EQ(g.minValue, *std::min_element(c.expect.begin(), c.expect.end()));
            EXPECT_EQ(g.maxValue, *std::max_element(c.expect.begin(), c.expect.end()));
            EXPECT_EQ(g.spacing, dvec3(1.0, 2.0, 0.5));
            EXPECT_EQ(g.values[g.index(2, 1, 1)], float(c.expect[11]));
        }
    }
}

TEST_F(RawFiles, HeaderIsSkipped) {
    std::vector<unsigned char> bytes = {0xde, 0xad, 0xbe, 0xef, 0x01};
    for (int n = 0; n < 8; ++n) bytes.push_back(static_cast<unsigned char>(10 + n));
    const auto path = write("h.raw", bytes);
    const RegularGrid g =
        loadRegularGrid(rawDesc(path, uvec3(2), DType::U8, false, 5), "scene.toml");
    EXPECT_EQ(g.values.front(), 10.0f);
    EXPECT_EQ(g.values.back(), 17.0f);
}

TEST_F(RawFiles, WrongSize) {
    const auto path = write("short.raw", std::vector<unsigned char>(15));
    const std::string message = errorOf(rawDesc(path, uvec3(2), DType::U16, false, 2));
    for (const std::string& part : {path.string(), std::string("has 15 bytes"),
                                   std::string("expected 18"), std::string("2 x 2 x 2"),
                                   std::string("u16"), std::string("header_bytes 2")})
        EXPECT_NE(message.find(part), std::string::npos) << message << " lacks " << part;
    const auto longer = write("long.raw", std::vector<unsigned char>(9));
    EXPECT_NE(errorOf(rawDesc(longer, uvec3(2), DType::U8, false)).find("has 9 bytes, expected 8"),
              std::string::npos);
}

TEST_F(RawFiles, MissingFile) {
    const auto path = m_dir / "nope.raw";
    const std::string message = errorOf(rawDesc(path, uvec3(2), DType::U8, false));
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
}

TEST_F(RawFiles, NanSampleNamesIjk) {
    std::vector<unsigned char> bytes;
    const uvec3 dims(3, 2, 2);
    for (size_t n = 0; n < 12; ++n) {
        float v = float(n);
        if (n == 1 + 3 * (1 + 2 * 0)) v = std::numeric_limits<float>::quiet_NaN();  // (1, 1, 0)
        if (n == 11) v = std::numeric_limits<float>::infinity();
        append(bytes, v, false);
    }
    const auto path = write("nan.raw", bytes);
    const std::string message = errorOf(rawDesc(path, dims, DType::F32, false));
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("(1, 1, 0)"), std::string::npos) << message;
    EXPECT_NE(message.find("nan"), std::string::npos) << message;

    std::vector<unsigned char> inf;
    for (size_t n = 0; n < 8; ++n) append(inf, n == 1 ? -HUGE_VALF : 0.0f, true);
    const std::string infMessage =
        errorOf(rawDesc(write("inf.raw", inf), uvec3(2), DType::F32, true));
    EXPECT_NE(infMessage.find("(1, 0, 0)"), std::string::npos) << infMessage;
}

TEST_F(RawFiles, ZeroDimsRejected) {
    VolumeParams d;
    d.dims = uvec3(4, 0, 4);
    EXPECT_NE(errorOf(d).find("at least 2 samples"), std::string::npos);
}

TEST(TransferRange, GivenDataAndConstant) {
    RegularGrid g;
    g.minValue = 2.0;
    g.maxValue = 5.0;
    VolumeParams d;
    EXPECT_EQ(transferRange(d, g.minValue, g.maxValue), dvec2(2, 5));
    d.range = dvec2(-1, 1);
    EXPECT_EQ(transferRange(d, g.minValue, g.maxValue), dvec2(-1, 1));
    g.maxValue = 2.0;
    EXPECT_EQ(transferRange(VolumeParams{}, g.minValue, g.maxValue), dvec2(1.5, 2.5));
}

TEST(ResolveCamera, DefaultsFromBox) {
    RegularGrid g;
    g.dims = uvec3(11, 21, 5);
    g.origin = dvec3(0, 0, 0);
    g.spacing = dvec3(0.1, 0.1, 0.5);  // box [0,1] x [0,2] x [0,2]
    CameraParams c;
    c.fov = 40.0;
    resolveCamera(c, g.box());
    ASSERT_TRUE(c.target && c.eye);
    EXPECT_EQ(*c.target, dvec3(0.5, 1, 1));
    const double d = 1.1 * 0.5 * std::sqrt(1.0 + 4.0 + 4.0) / std::sin(20.0 * std::numbers::pi / 180);
    const dvec3 expected = dvec3(0.5, 1, 1) + d * glm::normalize(dvec3(1, -1.6, 0.8));
    EXPECT_NEAR(glm::length(*c.eye - expected), 0.0, 1e-12);

    CameraParams given;
    given.eye = dvec3(9, 9, 9);
    given.target = dvec3(1, 1, 1);
    resolveCamera(given, g.box());
    EXPECT_EQ(*given.eye, dvec3(9, 9, 9));
    EXPECT_EQ(*given.target, dvec3(1, 1, 1));

    CameraParams parallel;
    parallel.up = glm::normalize(dvec3(1, -1.6, 0.8));
    EXPECT_THROW(resolveCamera(parallel, g.box()), Error);
    CameraParams same;
    same.eye = dvec3(0.5, 1, 1);
    EXPECT_THROW(resolveCamera(same, g.box()), Error);
}

}  // namespace
}  // namespace vmls
