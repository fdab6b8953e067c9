// Scene parsing: defaults, every key, and every error naming the file, the line and the key;
// scene writing: every scene reads back equal.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <unistd.h>
#include <vector>

#include "core/error.h"
#include "io/scene_file.h"

namespace vmls {
namespace {

const std::filesystem::path kPath = "scenes/x.toml";

/// The message of the Error that parsing `text` throws ("" when none is thrown).
std::string errorOf(const std::string& text) {
    try {
        parseScene(text, kPath);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

#define EXPECT_ERROR(text, ...)                                                      \
    do {                                                                             \
        const std::string message = errorOf(text);                                   \
        ASSERT_FALSE(message.empty()) << "no error for:\n" << (text);                \
        for (const char* part : {__VA_ARGS__})                                       \
            EXPECT_NE(message.find(part), std::string::npos)                         \
                << "message '" << message << "' lacks '" << part << "'";             \
    } while (0)

TEST(Scene, EmptyFileGivesDefaults) {
    const Scene s = parseScene("", kPath);
    EXPECT_EQ(s.file, kPath);
    EXPECT_FALSE(s.camera.eye);
    EXPECT_FALSE(s.camera.target);
    EXPECT_EQ(s.camera.up, dvec3(0, 0, 1));
    EXPECT_EQ(s.camera.fov, 30.0);
    EXPECT_EQ(s.camera.width, 512u);
    EXPECT_EQ(s.camera.height, 512u);
    EXPECT_EQ(s.volume.source, VolumeSource::MarschnerLobb);
    EXPECT_EQ(s.volume.dims, uvec3(41));
    EXPECT_EQ(s.volume.origin, dvec3(-1.0));
    EXPECT_EQ(s.volume.spacing, dvec3(0.05));
    EXPECT_FALSE(s.volume.range);
    EXPECT_TRUE(s.volume.file.empty());
    EXPECT_EQ(s.volume.dtype, DType::U8);
    EXPECT_FALSE(s.volume.bigEndian);
    EXPECT_EQ(s.volume.headerBytes, 0u);
    EXPECT_EQ(s.reconstruction.method, Method::Mls);
    EXPECT_EQ(s.reconstruction.basis, Basis::Linear);
    EXPECT_EQ(s.reconstruction.support, 2.4);
    EXPECT_TRUE(s.transfer.points.empty());
    EXPECT_EQ(s.integration.scheme, Scheme::Standard);
    EXPECT_EQ(s.integration.step, 0.5);
    EXPECT_EQ(s.integration.opacityCutoff, 0.99);
    EXPECT_EQ(s.integration.tableSize, 512u);
    EXPECT_FALSE(s.integration.tableStep);
}

TEST(Scene, EmptyTablesGiveDefaults) {
    const Scene s = parseScene("[camera]\n[volume]\n[reconstruction]\n[transfer]\n[integration]\n",
                               kPath);
    EXPECT_EQ(s.camera.fov, 30.0);
    EXPECT_EQ(s.volume.dims, uvec3(41));
    EXPECT_TRUE(s.transfer.points.empty());
}

TEST(Scene, EveryKeyParsed) {
    const std::string text = R"(
[camera]
eye = [3, -4.5, 2]
target = [0.5, 0, 0]
up = [0, 1, 0]
fov = 45
width = 64
height = 48

[volume]
source = "raw"
dims = [10, 20, 30]
origin = [1, 2, 3]
spacing = [0.5, 1, 2.0]
range = [0, 255]
file = "../data/vol.raw"
dtype = "i16"
byte_order = "big"
header_bytes = 12

[reconstruction]
method = "mls"
basis = "constant"
support = 3

[transfer]
points = [[0, 0, 0, 0, 0], [0.5, 1, 0.5, 0.25, 2], [1, 1, 1, 1, 10.5]]

[integration]
scheme = "standard"
step = 0.25
opacity_cutoff = 1
table_size = 256
table_step = 0.02
)";
    const Scene s = parseScene(text, "/scenes/sub/x.toml");
    EXPECT_EQ(*s.camera.eye, dvec3(3, -4.5, 2));
    EXPECT_EQ(*s.camera.target, dvec3(0.5, 0, 0));
    EXPECT_EQ(s.camera.up, dvec3(0, 1, 0));
    EXPECT_EQ(s.camera.fov, 45.0);
    EXPECT_EQ(s.camera.width, 64u);
    EXPECT_EQ(s.camera.height, 48u);
    EXPECT_EQ(s.volume.source, VolumeSource::Raw);
    EXPECT_EQ(s.volume.dims, uvec3(10, 20, 30));
    EXPECT_EQ(s.volume.origin, dvec3(1, 2, 3));
    EXPECT_EQ(s.volume.spacing, dvec3(0.5, 1, 2));
    ASSERT_TRUE(s.volume.range);
    EXPECT_EQ(*s.volume.range, dvec2(0, 255));
    EXPECT_EQ(s.volume.file, std::filesystem::path("/scenes/data/vol.raw"));
    EXPECT_EQ(s.volume.dtype, DType::I16);
    EXPECT_TRUE(s.volume.bigEndian);
    EXPECT_EQ(s.volume.headerBytes, 12u);
    EXPECT_EQ(s.reconstruction.basis, Basis::Constant);
    EXPECT_EQ(s.reconstruction.support, 3.0);
    ASSERT_EQ(s.transfer.points.size(), 3u);
    EXPECT_EQ(s.transfer.points[1].s, 0.5);
    EXPECT_EQ(s.transfer.points[1].color, dvec3(1, 0.5, 0.25));
    EXPECT_EQ(s.transfer.points[1].tau, 2.0);
    EXPECT_EQ(s.transfer.points[2].tau, 10.5);
    EXPECT_EQ(s.integration.scheme, Scheme::Standard);
    EXPECT_EQ(s.integration.step, 0.25);
    EXPECT_EQ(s.integration.opacityCutoff, 1.0);
    EXPECT_EQ(s.integration.tableSize, 256u);
    ASSERT_TRUE(s.integration.tableStep);
    EXPECT_EQ(*s.integration.tableStep, 0.02);
}

TEST(Scene, EnumsAndByteOrder) {
    for (auto [name, dtype] : {std::pair{"u8", DType::U8}, std::pair{"u16", DType::U16},
                               std::pair{"i16", DType::I16}, std::pair{"f32", DType::F32}}) {
        const Scene s = parseScene(
            cat("[volume]\nsource = \"raw\"\nfile = \"v.raw\"\ndtype = \"", name, "\"\n"), kPath);
        EXPECT_EQ(s.volume.dtype, dtype);
        EXPECT_EQ(toString(dtype), name);
    }
    const Scene s = parseScene(
        "[volume]\nsource = \"raw\"\nfile = \"v.raw\"\nbyte_order = \"little\"\n"
        "[reconstruction]\nbasis = \"linear\"\n",
        kPath);
    EXPECT_FALSE(s.volume.bigEndian);
    EXPECT_EQ(s.reconstruction.basis, Basis::Linear);
    EXPECT_TRUE(s.volume.file.is_absolute());
    EXPECT_EQ(s.volume.file.filename(), "v.raw");
    EXPECT_EQ(s.volume.file.parent_path().filename(), "scenes");
}

TEST(Scene, InlineTablesAndDottedKeys) {
    const Scene s = parseScene("camera = { fov = 20 }\nintegration.step = 2\n", kPath);
    EXPECT_EQ(s.camera.fov, 20.0);
    EXPECT_EQ(s.integration.step, 2.0);
}

TEST(SceneErrors, Syntax) { EXPECT_ERROR("[camera]\nfov = = 3\n", "scenes/x.toml:2:", "syntax"); }

TEST(SceneErrors, DuplicateKey) {
    EXPECT_ERROR("[camera]\nfov = 3\nfov = 4\n", "scenes/x.toml:3:", "syntax");
}

TEST(SceneErrors, UnknownKey) {
    EXPECT_ERROR("# c\n\n\n\n[camera]\nfov = 3\nfvo = 30\n",
                 "scenes/x.toml:7: unknown key 'fvo' in [camera]");
    EXPECT_ERROR("[integration]\nstep = 1\nstpe = 1\n", "x.toml:3:", "'stpe'", "[integration]");
    EXPECT_ERROR("[volume]\ndim = [2, 2, 2]\n", "x.toml:2:", "'dim'", "[volume]");
    EXPECT_ERROR("[reconstruction]\nsuport = 2\n", "x.toml:2:", "'suport'");
    EXPECT_ERROR("[transfer]\npoint = []\n", "x.toml:2:", "'point'");
    EXPECT_ERROR("fov = 3\n", "x.toml:1:", "unknown key 'fov' at top level");
}

TEST(SceneErrors, UnknownTable) {
    EXPECT_ERROR("[camera]\n[cmaera]\nfov = 3\n", "x.toml:2:", "unknown table [cmaera]");
}

TEST(SceneErrors, TableNotATable) {
    EXPECT_ERROR("camera = 3\n", "x.toml:1:", "[camera] must be a table, got integer");
}

TEST(SceneErrors, WrongType) {
    EXPECT_ERROR("\n\n[camera]\nfov = \"30\"\n",
                 "scenes/x.toml:4: [camera] fov must be a number, got string");
    EXPECT_ERROR("[camera]\nwidth = 64.0\n", "x.toml:2:", "[camera] width must be an integer",
                 "got float");
    EXPECT_ERROR("[camera]\neye = [1, \"a\", 2]\n", "x.toml:2:", "[camera] eye[1] must be a number",
                 "got string");
    EXPECT_ERROR("[volume]\nsource = 1\n", "x.toml:2:", "[volume] source must be a string");
    EXPECT_ERROR("[volume]\ndims = [2, 2.5, 2]\n", "x.toml:2:", "[volume] dims[1] must be an integer");
    EXPECT_ERROR("[transfer]\npoints = 3\n", "x.toml:2:", "[transfer] points must be an array");
    EXPECT_ERROR("[integration]\nstep = true\n", "x.toml:2:", "got boolean");
}

TEST(SceneErrors, WrongArrayLength) {
    EXPECT_ERROR("[camera]\nup = [0, 1]\n", "x.toml:2:", "[camera] up must be an array of 3",
                 "got 2 elements");
    EXPECT_ERROR("[volume]\nrange = [0, 1, 2]\n", "x.toml:2:", "[volume] range", "array of 2");
    EXPECT_ERROR("[transfer]\npoints = [[0, 1, 1, 1, 0],\n  [1, 1, 1, 1]]\n", "x.toml:3:",
                 "[transfer] points[1] must be an array of 5", "got 4 elements");
}

TEST(SceneErrors, UnknownEnum) {
    EXPECT_ERROR("[volume]\nsource = \"nrrd\"\n", "x.toml:2:", "[volume] source = \"nrrd\"",
                 "\"marschner_lobb\", \"raw\"");
    EXPECT_ERROR("[volume]\nsource = \"raw\"\nfile = \"a\"\ndtype = \"u32\"\n", "x.toml:4:",
                 "[volume] dtype");
    EXPECT_ERROR("[volume]\nsource = \"raw\"\nfile = \"a\"\nbyte_order = \"middle\"\n",
                 "x.toml:4:", "[volume] byte_order");
    EXPECT_ERROR("[reconstruction]\nmethod = \"rbf\"\n", "x.toml:2:", "[reconstruction] method");
    EXPECT_ERROR("[reconstruction]\nbasis = \"cubic\"\n", "x.toml:2:",
                 "[reconstruction] basis", "\"quadratic\"");
    EXPECT_ERROR("[reconstruction]\nweight = \"gaussian\"\n", "x.toml:2:",
                 "[reconstruction] weight", "\"interpolating\"");
    EXPECT_ERROR("[integration]\nscheme = \"preintegrated\"\n", "x.toml:2:",
                 "[integration] scheme");
}

TEST(SceneErrors, Fov) {
    EXPECT_ERROR("[camera]\n\n\nfov = -5\n", "scenes/x.toml:4: [camera] fov = -5 must be in (0, 180)");
    EXPECT_ERROR("[camera]\nfov = 0\n", "x.toml:2:", "[camera] fov = 0 must be in (0, 180)");
    EXPECT_ERROR("[camera]\nfov = 180\n", "x.toml:2:", "[camera] fov = 180");
}

TEST(SceneErrors, ImageSize) {
    EXPECT_ERROR("[camera]\nwidth = 0\n", "x.toml:2:", "[camera] width = 0", "[1, 16384]");
    EXPECT_ERROR("[camera]\nheight = 16385\n", "x.toml:2:", "[camera] height = 16385");
    EXPECT_NO_THROW(parseScene("[camera]\nwidth = 16384\nheight = 1\n", kPath));
}

TEST(SceneErrors, ZeroDims) {
    EXPECT_ERROR("[volume]\ndims = [41, 0, 41]\n", "x.toml:2:", "[volume] dims[1] = 0",
                 "at least two samples per axis");
    EXPECT_ERROR("[volume]\ndims = [1, 2, 2]\n", "x.toml:2:", "[volume] dims[0] = 1");
    EXPECT_ERROR("[volume]\ndims = [2, 2, -3]\n", "x.toml:2:", "[volume] dims[2] = -3");
}

TEST(SceneErrors, Spacing) {
    EXPECT_ERROR("[volume]\nspacing = [1, 0, 1]\n", "x.toml:2:", "[volume] spacing[1] = 0",
                 "> 0");
    EXPECT_ERROR("[volume]\nspacing = [1, 1, -1]\n", "x.toml:2:", "[volume] spacing[2] = -1");
}

TEST(SceneErrors, RangeReversed) {
    EXPECT_ERROR("[volume]\nrange = [1, 0]\n", "x.toml:2:", "[volume] range = [1, 0]",
                 "lo < hi");
    EXPECT_ERROR("[volume]\nrange = [1, 1]\n", "x.toml:2:", "[volume] range");
}

TEST(SceneErrors, Support) {
    EXPECT_ERROR("[reconstruction]\nsupport = 0\n", "x.toml:2:",
                 "[reconstruction] support = 0 must be in (0, 1000]");
    EXPECT_ERROR("[reconstruction]\nsupport = -1\n", "x.toml:2:", "support = -1");
    // Small supports parse (they fall back, counted; vmls warns below the basis' safe minimum).
    EXPECT_NO_THROW(parseScene("[reconstruction]\nsupport = 0.5\n", kPath));
}

TEST(SceneErrors, Integration) {
    EXPECT_ERROR("[integration]\nstep = 0\n", "x.toml:2:", "[integration] step = 0 must be > 0");
    EXPECT_ERROR("[integration]\nopacity_cutoff = 0\n", "x.toml:2:",
                 "[integration] opacity_cutoff = 0 must be in (0, 1]");
    EXPECT_ERROR("[integration]\nopacity_cutoff = 1.5\n", "x.toml:2:", "opacity_cutoff = 1.5");
    EXPECT_ERROR("[integration]\ntable_size = 1\n", "x.toml:2:", "[integration] table_size = 1",
                 "[2, 4096]");
    EXPECT_ERROR("[integration]\ntable_size = 4097\n", "x.toml:2:", "table_size = 4097");
    EXPECT_ERROR("[integration]\ntable_step = 0\n", "x.toml:2:", "[integration] table_step = 0",
                 "must be in [1e-05, 100]", "quadrature step");
    EXPECT_ERROR("[integration]\ntable_step = 101\n", "x.toml:2:", "table_step = 101");
}

TEST(SceneErrors, TransferPoints) {
    EXPECT_ERROR("[transfer]\npoints = [[0, 1, 1, 1, -1]]\n", "x.toml:2:",
                 "[transfer] points[0] tau = -1 must be >= 0");
    EXPECT_ERROR("[transfer]\npoints = [\n[0.5, 1, 1, 1, 1],\n[0.2, 1, 1, 1, 1]]\n", "x.toml:4:",
                 "[transfer] points[1] s = 0.2", "ascending");
    EXPECT_ERROR("[transfer]\npoints = [[0, 1, 1, 1, 1], [0, 1, 1, 1, 1]]\n", "x.toml:2:",
                 "points[1] s = 0");
    EXPECT_ERROR("[transfer]\npoints = []\n", "x.toml:2:", "[transfer] points must not be empty");
    EXPECT_ERROR("[transfer]\npoints = [[0, 1, -1, 1, 1]]\n", "x.toml:2:", "colour g = -1");
}

TEST(SceneErrors, NonFinite) {
    EXPECT_ERROR("[camera]\nfov = nan\n", "x.toml:2:", "[camera] fov = nan must be finite");
    EXPECT_ERROR("[camera]\neye = [inf, 0, 0]\n", "x.toml:2:", "[camera] eye[0]", "finite");
    EXPECT_ERROR("[volume]\norigin = [0, -inf, 0]\n", "x.toml:2:", "[volume] origin[1]", "finite");
    EXPECT_ERROR("[volume]\nrange = [0, nan]\n", "x.toml:2:", "[volume] range[1]", "finite");
    EXPECT_ERROR("[reconstruction]\nsupport = inf\n", "x.toml:2:", "support", "finite");
    EXPECT_ERROR("[transfer]\npoints = [[0, 1, 1, 1, nan]]\n", "x.toml:2:", "points[0][4]",
                 "finite");
    EXPECT_ERROR("[integration]\nstep = inf\n", "x.toml:2:", "[integration] step", "finite");
}

TEST(SceneErrors, CameraGeometry) {
    EXPECT_ERROR("[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]\n", "x.toml:3:",
                 "[camera] eye and target must differ");
    EXPECT_ERROR("[camera]\nup = [0, 0, 2]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\n", "x.toml:2:",
                 "[camera] up = [0, 0, 2] is parallel to the view direction");
    EXPECT_ERROR("[camera]\nup = [0, 0, 0]\n", "x.toml:2:", "[camera] up = [0, 0, 0] must not be zero");
}

// Without a source, the file decides: its extension, a PLOT3D solution, or raw keys; an
// explicit source overrides.
TEST(SceneParse, SourceFollowsFromTheFile) {
    auto sourceOf = [](const std::string& volume) {
        return parseScene("[volume]\n" + volume, kPath).volume.source;
    };
    EXPECT_EQ(sourceOf("file = \"a.vti\"\n"), VolumeSource::Mesh);
    EXPECT_EQ(sourceOf("file = \"a.VTU\"\n"), VolumeSource::Mesh);
    EXPECT_EQ(sourceOf("file = \"a.nhdr\"\n"), VolumeSource::Mesh);
    EXPECT_EQ(sourceOf("file = \"a.vtk\"\narray = \"rho\"\n"), VolumeSource::Mesh);
    EXPECT_EQ(sourceOf("file = \"a.raw\"\ndims = [2, 2, 2]\n"), VolumeSource::Raw);
    EXPECT_EQ(sourceOf("file = \"a.dat\"\ndtype = \"u16\"\n"), VolumeSource::Raw);
    EXPECT_EQ(sourceOf("file = \"g.bin\"\nsolution = \"q.bin\"\n"), VolumeSource::Plot3d);
    EXPECT_EQ(sourceOf("source = \"raw\"\nfile = \"a.vtk\"\n"), VolumeSource::Raw);
    EXPECT_EQ(sourceOf(""), VolumeSource::MarschnerLobb);
    EXPECT_EQ(parseScene("", kPath, {"volume.file=x.vti"}).volume.source, VolumeSource::Mesh);
}

TEST(SceneErrors, RawKeys) {
    EXPECT_ERROR("\n[volume]\nsource = \"raw\"\n", "x.toml:2:", "needs file");
    EXPECT_ERROR("[volume]\nsource = \"marschner_lobb\"\nfile = \"a.raw\"\n", "x.toml:3:",
                 "[volume] file is only used with source = \"raw\"");
    EXPECT_ERROR("[volume]\nsource = \"raw\"\nfile = \"a\"\nheader_bytes = -1\n", "x.toml:4:",
                 "[volume] header_bytes = -1");
    EXPECT_ERROR("[volume]\nsource = \"raw\"\nfile = \"\"\n", "x.toml:3:",
                 "[volume] file must not be empty");
}

TEST(Scene, Plot3dAndSupportShape) {
    const Scene s = parseScene("[volume]\nsource = \"plot3d\"\nfile = \"g.xyz\"\nsolution = "
                               "\"g.q\"\narray = \"pressure\"\n[reconstruction]\nsupport_shape = "
                               "\"ellipsoid\"\nanisotropy_limit = 40\n",
                               kPath);
    EXPECT_EQ(s.volume.source, VolumeSource::Plot3d);
    EXPECT_EQ(s.volume.solution.filename(), "g.q");
    EXPECT_EQ(s.volume.array, "pressure");
    EXPECT_EQ(s.reconstruction.supportShape, SupportShape::Ellipsoid);
    EXPECT_EQ(s.reconstruction.anisotropyLimit, 40.0);
    EXPECT_EQ(parseScene("", kPath).reconstruction.supportShape, SupportShape::Ball);
}

TEST(SceneErrors, Plot3dAndSupportShape) {
    EXPECT_ERROR("[volume]\nsource = \"plot3d\"\nfile = \"g.xyz\"\n", "x.toml:1:",
                 "needs file", "solution");
    EXPECT_ERROR("[volume]\nsource = \"raw\"\nfile = \"a\"\nsolution = \"q\"\n", "x.toml:4:",
                 "solution (a PLOT3D q file) is only used with source = \"plot3d\"");
    EXPECT_ERROR("[reconstruction]\nsupport_shape = \"ellipsoid\"\n", "x.toml",
                 "support_shape = \"ellipsoid\"", "needs [volume] source = \"mesh\" or \"plot3d\"");
    EXPECT_ERROR("[reconstruction]\nsupport_shape = \"box\"\n", "x.toml:2:", "ball", "ellipsoid");
    EXPECT_ERROR("[reconstruction]\nanisotropy_limit = 0.5\n", "x.toml:2:",
                 "anisotropy_limit = 0.5 must be in [1, 1e4]");
}

TEST(SceneFile, MissingFile) {
    try {
        loadScene("/nonexistent/scene.toml");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(),
                     "cannot open scene file '/nonexistent/scene.toml': No such file or directory");
    }
}

TEST(SceneFile, LoadsAndResolvesRelativeToFile) {
    const auto dir = std::filesystem::temp_directory_path() /
                     cat("vmls_test_scene_", ::getpid()) / "sub";
    std::filesystem::create_directories(dir);
    const auto file = dir / "s.toml";
    std::ofstream(file) << "[volume]\nsource = \"raw\"\nfile = \"../v.raw\"\n[camera]\nfov = 12\n";
    const Scene s = loadScene(file);
    EXPECT_EQ(s.file, file);
    EXPECT_EQ(s.camera.fov, 12.0);
    EXPECT_EQ(s.volume.file, dir.parent_path() / "v.raw");
    std::ofstream(file) << "[camera]\n\nfov = \"x\"\n";
    try {
        loadScene(file);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).find(cat(file.string(), ":3: [camera] fov")), 0u)
            << e.what();
    }
    std::filesystem::remove_all(dir.parent_path());
}

TEST(Scene, Gradient) {
    EXPECT_EQ(parseScene("", kPath).reconstruction.gradient, Gradient::Approximate);
    EXPECT_EQ(parseScene("[reconstruction]\ngradient = \"approximate\"\n", kPath)
                  .reconstruction.gradient,
              Gradient::Approximate);
    EXPECT_EQ(parseScene("[reconstruction]\ngradient = \"analytic\"\n", kPath)
                  .reconstruction.gradient,
              Gradient::Analytic);
    EXPECT_ERROR("[reconstruction]\ngradient = \"exact\"\n", "scenes/x.toml:2:",
                 "[reconstruction] gradient = \"exact\" must be one of", "\"approximate\"",
                 "\"analytic\"");
    EXPECT_ERROR("[reconstruction]\ngradient = 1\n", "scenes/x.toml:2:",
                 "[reconstruction] gradient must be a string");
}

TEST(Scene, TransferIsos) {
    const Scene s = parseScene(R"([transfer]
points = [[0, 0, 0, 0, 0], [1, 1, 1, 1, 1]]

[[transfer.iso]]
value = 0.25
color = [1, 0.5, 0]
tau = 8
width = 0.02

[[transfer.iso]]
value = 1
)",
                               kPath);
    EXPECT_EQ(s.transfer.points.size(), 2u);
    ASSERT_EQ(s.transfer.isos.size(), 2u);
    EXPECT_EQ(s.transfer.isos[0].value, 0.25);
    EXPECT_EQ(s.transfer.isos[0].color, dvec3(1, 0.5, 0));
    EXPECT_EQ(s.transfer.isos[0].tau, 8.0);
    EXPECT_EQ(s.transfer.isos[0].width, 0.02);
    EXPECT_EQ(s.transfer.isos[1].value, 1.0);
    EXPECT_EQ(s.transfer.isos[1].color, dvec3(1.0));
    EXPECT_EQ(s.transfer.isos[1].tau, 1.0);
    EXPECT_EQ(s.transfer.isos[1].width, 0.0);  // 1% of the range, resolved by mergeIsoPeaks
    EXPECT_TRUE(parseScene("", kPath).transfer.isos.empty());
    // Inline tables are the same array of tables.
    EXPECT_EQ(parseScene("[transfer]\niso = [{ value = 3 }, { value = 4, tau = 0 }]\n", kPath)
                  .transfer.isos.size(),
              2u);
}

TEST(SceneErrors, TransferIsos) {
    EXPECT_ERROR("[transfer]\n[[transfer.iso]]\nvalue = 1\n[[transfer.iso]]\ntau = 2\n",
                 "scenes/x.toml:4:", "[[transfer.iso]] needs value");
    EXPECT_ERROR("[[transfer.iso]]\nvalue = 1\nwidht = 0.1\n", "scenes/x.toml:3:",
                 "unknown key 'widht' in [[transfer.iso]]", "value, color, tau, width");
    EXPECT_ERROR("[[transfer.iso]]\nvalue = 1\ntau = -2\n", "scenes/x.toml:3:",
                 "[[transfer.iso]] tau = -2 must be >= 0");
    EXPECT_ERROR("[[transfer.iso]]\nvalue = 1\ncolor = [1, -1, 0]\n", "scenes/x.toml:3:",
                 "[[transfer.iso]] color[1] = -1 must be >= 0");
    EXPECT_ERROR("[[transfer.iso]]\nvalue = 1\ncolor = [1, 1]\n", "scenes/x.toml:3:",
                 "[[transfer.iso]] color must be an array of 3");
    EXPECT_ERROR("[[transfer.iso]]\nvalue = 1\nwidth = 0\n", "scenes/x.toml:3:",
                 "[[transfer.iso]] width = 0 must be > 0");
    EXPECT_ERROR("[[transfer.iso]]\nvalue = \"high\"\n", "scenes/x.toml:2:",
                 "[[transfer.iso]] value must be a number, got string");
    EXPECT_ERROR("[transfer]\niso = 3\n", "scenes/x.toml:2:",
                 "[transfer] iso must be an array of tables", "[[transfer.iso]]");
    EXPECT_ERROR("[transfer]\niso = [1]\n", "scenes/x.toml:2:", "[transfer] iso[0] must be a table");
    EXPECT_ERROR("[transfer]\npoint = 1\n", "unknown key 'point' in [transfer]", "points, iso");
}

TEST(Scene, Lighting) {
    const Scene d = parseScene("", kPath);
    EXPECT_FALSE(d.lighting.enabled);
    EXPECT_EQ(d.lighting.ambient, 0.2);
    EXPECT_EQ(d.lighting.diffuse, 0.7);
    EXPECT_EQ(d.lighting.specular, 0.3);
    EXPECT_EQ(d.lighting.shininess, 32.0);
    EXPECT_TRUE(d.lighting.headlight);
    EXPECT_TRUE(d.lighting.lights.empty());
    const Scene s = parseScene(R"([lighting]
enabled = true
ambient = 0.1
diffuse = 0.8
specular = 0
shininess = 12.5
headlight = false

[[lighting.lights]]
direction = [1, -1, -2]
intensity = 0.75

[[lighting.lights]]
)",
                               kPath);
    EXPECT_TRUE(s.lighting.enabled);
    EXPECT_EQ(s.lighting.ambient, 0.1);
    EXPECT_EQ(s.lighting.diffuse, 0.8);
    EXPECT_EQ(s.lighting.specular, 0.0);
    EXPECT_EQ(s.lighting.shininess, 12.5);
    EXPECT_FALSE(s.lighting.headlight);
    ASSERT_EQ(s.lighting.lights.size(), 2u);
    EXPECT_EQ(s.lighting.lights[0].direction, dvec3(1, -1, -2));
    EXPECT_EQ(s.lighting.lights[0].intensity, 0.75);
    EXPECT_EQ(s.lighting.lights[1].direction, dvec3(0, 0, -1));
    EXPECT_EQ(s.lighting.lights[1].intensity, 1.0);
}

TEST(SceneErrors, Lighting) {
    EXPECT_ERROR("[lighting]\nambient = -0.1\n", "scenes/x.toml:2:",
                 "[lighting] ambient = -0.1 must be >= 0");
    EXPECT_ERROR("[lighting]\ndiffuse = -1\n", "scenes/x.toml:2:",
                 "[lighting] diffuse = -1 must be >= 0");
    EXPECT_ERROR("[lighting]\nspecular = -1\n", "scenes/x.toml:2:",
                 "[lighting] specular = -1 must be >= 0");
    EXPECT_ERROR("[lighting]\nshininess = 0\n", "scenes/x.toml:2:",
                 "[lighting] shininess = 0 must be > 0");
    EXPECT_ERROR("[lighting]\nenabled = 1\n", "scenes/x.toml:2:",
                 "[lighting] enabled must be true or false, got integer");
    EXPECT_ERROR("[lighting]\nheadlight = \"yes\"\n", "scenes/x.toml:2:",
                 "[lighting] headlight must be true or false, got string");
    EXPECT_ERROR("[lighting]\nshine = 3\n", "scenes/x.toml:2:", "unknown key 'shine' in [lighting]",
                 "enabled, ambient, diffuse, specular, shininess, headlight, lights");
    EXPECT_ERROR("[[lighting.lights]]\ndirection = [0, 0, 0]\n", "scenes/x.toml:2:",
                 "[[lighting.lights]] direction = [0, 0, 0] must not be zero");
    EXPECT_ERROR("[[lighting.lights]]\nintensity = -1\n", "scenes/x.toml:2:",
                 "[[lighting.lights]] intensity = -1 must be >= 0");
    EXPECT_ERROR("[[lighting.lights]]\ncolor = [1, 1, 1]\n", "scenes/x.toml:2:",
                 "unknown key 'color' in [[lighting.lights]]", "direction, intensity");
    EXPECT_ERROR("[lighting.spot]\nintensity = 1\n", "unknown key 'spot' in [lighting]");
    EXPECT_ERROR("[lighting]\nlights = { direction = [1, 0, 0] }\n", "scenes/x.toml:2:",
                 "[lighting] lights must be an array of tables", "[[lighting.lights]]");
    EXPECT_ERROR("[lightning]\n", "scenes/x.toml:1:", "unknown table [lightning]", "[lighting]");
}

// ---- Scene writer: sceneToToml / saveScene read back into the same Scene. ----

void expectSame(const dvec3& a, const dvec3& b, const std::string& what) {
    for (int i = 0; i < 3; ++i) EXPECT_EQ(a[i], b[i]) << what << "[" << i << "]";
}
void expectSame(const dvec2& a, const dvec2& b, const std::string& what) {
    for (int i = 0; i < 2; ++i) EXPECT_EQ(a[i], b[i]) << what << "[" << i << "]";
}
template <class T>
void expectSame(const std::optional<T>& a, const std::optional<T>& b, const std::string& what) {
    ASSERT_EQ(a.has_value(), b.has_value()) << what;
    if (!a) return;
    if constexpr (std::is_same_v<T, double>)
        EXPECT_EQ(*a, *b) << what;
    else
        expectSame(*a, *b, what);
}

/// Every member of the two scenes, doubles exactly.
void expectSameScene(const Scene& a, const Scene& b) {
    EXPECT_EQ(a.file, b.file);

    const CameraParams &ca = a.camera, &cb = b.camera;
    expectSame(ca.eye, cb.eye, "camera.eye");
    expectSame(ca.target, cb.target, "camera.target");
    expectSame(ca.up, cb.up, "camera.up");
    EXPECT_EQ(ca.fov, cb.fov);
    EXPECT_EQ(ca.width, cb.width);
    EXPECT_EQ(ca.height, cb.height);

    const VolumeParams &va = a.volume, &vb = b.volume;
    EXPECT_EQ(va.source, vb.source);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(va.dims[i], vb.dims[i]) << "volume.dims[" << i << "]";
    expectSame(va.origin, vb.origin, "volume.origin");
    expectSame(va.spacing, vb.spacing, "volume.spacing");
    expectSame(va.range, vb.range, "volume.range");
    EXPECT_EQ(va.file, vb.file);
    EXPECT_EQ(va.array, vb.array);
    EXPECT_EQ(va.solution, vb.solution);
    expectSame(va.translate, vb.translate, "volume.translate");
    EXPECT_EQ(va.dtype, vb.dtype);
    EXPECT_EQ(va.bigEndian, vb.bigEndian);
    EXPECT_EQ(va.headerBytes, vb.headerBytes);

    const ReconstructionParams &ra = a.reconstruction, &rb = b.reconstruction;
    EXPECT_EQ(ra.method, rb.method);
    EXPECT_EQ(ra.basis, rb.basis);
    EXPECT_EQ(ra.weight, rb.weight);
    EXPECT_EQ(ra.support, rb.support);
    EXPECT_EQ(ra.supportGiven, rb.supportGiven);
    EXPECT_EQ(ra.neighbours, rb.neighbours);
    EXPECT_EQ(ra.neighbourSearch, rb.neighbourSearch);
    EXPECT_EQ(ra.gradient, rb.gradient);
    EXPECT_EQ(ra.supportShape, rb.supportShape);
    EXPECT_EQ(ra.anisotropyLimit, rb.anisotropyLimit);
    EXPECT_EQ(ra.pivot, rb.pivot);
    EXPECT_EQ(ra.gpuWorldFrame, rb.gpuWorldFrame);

    const TransferParams &ta = a.transfer, &tb = b.transfer;
    ASSERT_EQ(ta.points.size(), tb.points.size());
    for (size_t i = 0; i < ta.points.size(); ++i) {
        const std::string what = cat("transfer.points[", i, "]");
        EXPECT_EQ(ta.points[i].s, tb.points[i].s) << what;
        expectSame(ta.points[i].color, tb.points[i].color, what + ".color");
        EXPECT_EQ(ta.points[i].tau, tb.points[i].tau) << what;
    }
    ASSERT_EQ(ta.isos.size(), tb.isos.size());
    for (size_t i = 0; i < ta.isos.size(); ++i) {
        const std::string what = cat("transfer.isos[", i, "]");
        EXPECT_EQ(ta.isos[i].value, tb.isos[i].value) << what;
        expectSame(ta.isos[i].color, tb.isos[i].color, what + ".color");
        EXPECT_EQ(ta.isos[i].tau, tb.isos[i].tau) << what;
        EXPECT_EQ(ta.isos[i].width, tb.isos[i].width) << what;
    }

    const IntegrationParams &ia = a.integration, &ib = b.integration;
    EXPECT_EQ(ia.scheme, ib.scheme);
    EXPECT_EQ(ia.step, ib.step);
    EXPECT_EQ(ia.opacityCutoff, ib.opacityCutoff);
    EXPECT_EQ(ia.tableSize, ib.tableSize);
    expectSame(ia.tableStep, ib.tableStep, "integration.tableStep");
    EXPECT_EQ(ia.lMin, ib.lMin);
    EXPECT_EQ(ia.lMax, ib.lMax);
    EXPECT_EQ(ia.epsilon, ib.epsilon);
    EXPECT_EQ(ia.extrema, ib.extrema);
    EXPECT_EQ(ia.truthStep, ib.truthStep);

    const LightingParams &la = a.lighting, &lb = b.lighting;
    EXPECT_EQ(la.enabled, lb.enabled);
    EXPECT_EQ(la.ambient, lb.ambient);
    EXPECT_EQ(la.diffuse, lb.diffuse);
    EXPECT_EQ(la.specular, lb.specular);
    EXPECT_EQ(la.shininess, lb.shininess);
    EXPECT_EQ(la.headlight, lb.headlight);
    ASSERT_EQ(la.lights.size(), lb.lights.size());
    for (size_t i = 0; i < la.lights.size(); ++i) {
        const std::string what = cat("lighting.lights[", i, "]");
        expectSame(la.lights[i].direction, lb.lights[i].direction, what + ".direction");
        EXPECT_EQ(la.lights[i].intensity, lb.lights[i].intensity) << what;
    }
}

/// Writes, reads back (as a file at scene.file would be read) and compares; writing the read-back
/// scene again must give the same bytes.
void expectRoundTrip(const Scene& scene) {
    const std::string text = sceneToToml(scene);
    SCOPED_TRACE(text);
    const Scene back = parseScene(text, scene.file);
    expectSameScene(scene, back);
    EXPECT_EQ(sceneToToml(back), text);
}

TEST(SceneWriter, ShippedScenesRoundTrip) {
    // loadScene resolves data paths but does not open them, so scenes whose data (../shared/data,
    // out/data) is absent here still load.
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(VMLS_SOURCE_DIR "/scenes"))
        if (entry.path().extension() == ".toml") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    std::set<std::string> names;
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        expectRoundTrip(loadScene(file));
        names.insert(file.filename().string());
    }
    for (const char* name : {"marschner_lobb.toml", "marschner_lobb_shaded.toml", "torso.toml",
                             "bluntfin.toml", "bucky_shaded.toml"})
        EXPECT_TRUE(names.count(name)) << name << " not found in " VMLS_SOURCE_DIR "/scenes";
}

/// A scene with a non-default value in every member the reader can set together (the raw keys
/// need source = "raw", the ellipsoids an irregular source: see RawKeysRoundTrip).
Scene everyValueScene() {
    Scene s;
    s.file = "/tmp/vmls edited/scene.toml";
    s.camera.eye = dvec3(0.1 + 0.2, -1.0 / 3.0, 1e21);
    s.camera.target = dvec3(-0.0, 5e-324, 2.0 / 3.0);
    s.camera.up = dvec3(0.0, 1.0, 1e-300);
    s.camera.fov = 179.99999999999997;
    s.camera.width = 16384;
    s.camera.height = 1;
    s.volume.source = VolumeSource::Plot3d;
    s.volume.dims = uvec3(2, 65536, 77);
    s.volume.origin = dvec3(-1e-7, 123456789.125, -3.0);
    s.volume.spacing = dvec3(0.1, 1e-9, 7.0);
    s.volume.range = dvec2(-0.30000000000000004, 2.5e15);
    s.volume.file = "/data/with \"quotes\" and \\back\\slashes/grid.xyz";
    s.volume.solution = "/data/ünïcödé\tq.bin";
    s.volume.array = "pressure";
    s.volume.translate = dvec3(1e-3, -2.0, 9007199254740993.0);
    s.reconstruction.method = Method::Mls;
    s.reconstruction.basis = Basis::Quadratic;
    s.reconstruction.weight = Weight::Interpolating;
    s.reconstruction.support = 1.7000000000000002;
    s.reconstruction.supportGiven = true;
    s.reconstruction.neighbours = 256;
    s.reconstruction.neighbourSearch = NeighbourSearch::Octree;
    s.reconstruction.gradient = Gradient::Analytic;
    s.reconstruction.supportShape = SupportShape::Ellipsoid;
    s.reconstruction.anisotropyLimit = 37.5;
    s.reconstruction.pivot = 1e-8;
    s.reconstruction.gpuWorldFrame = true;
    s.transfer.points = {TransferPoint{-0.1, dvec3(0.0, 0.25, 1.0 / 7.0), 0.0},
                         TransferPoint{0.5, dvec3(1.0, 0.5, 0.125), 3.0e-5},
                         TransferPoint{2.0, dvec3(2.0, 0.0, 1.0), 40.0}};
    s.transfer.isos = {IsoPeak{0.3, dvec3(0.2, 0.4, 0.6), 7.5, 0.01},
                       IsoPeak{1.25, dvec3(1.0), 0.0, 0.0}};  // width 0: 1% of the range
    s.integration.scheme = Scheme::Adaptive;
    s.integration.step = 0.125;
    s.integration.opacityCutoff = 1.0;
    s.integration.tableSize = 4096;
    s.integration.tableStep = 1e-5;
    s.integration.lMin = 0.125;
    s.integration.lMax = 512.0;  // the largest ratio, 4096
    s.integration.epsilon = 0.0123;
    s.integration.extrema = false;
    s.integration.truthStep = 0.003;
    s.lighting.enabled = true;
    s.lighting.ambient = 0.0;
    s.lighting.diffuse = 1.1;
    s.lighting.specular = 0.45;
    s.lighting.shininess = 12.5;
    s.lighting.headlight = false;
    s.lighting.lights = {DirectionalLight{dvec3(-1.0, 1.0, -1.0), 0.8},
                         DirectionalLight{dvec3(0.3, 0.5, -1.0), 0.0},
                         DirectionalLight{dvec3(1e-9, 0.0, 0.0), 2.0}};
    return s;
}

TEST(SceneWriter, EveryValueRoundTrips) {
    const Scene s = everyValueScene();
    expectRoundTrip(s);
    const std::string text = sceneToToml(s);
    EXPECT_EQ(text.rfind("# saved by vmls view", 0), 0u) << text;
    for (const char* table : {"\n[camera]\n", "\n[volume]\n", "\n[reconstruction]\n",
                              "\n[transfer]\n", "\n[[transfer.iso]]\n", "\n[integration]\n",
                              "\n[lighting]\n", "\n[[lighting.lights]]\n"})
        EXPECT_NE(text.find(table), std::string::npos) << table;
    // Integers stay integers; whole doubles stay floats (a bare digit string beyond int64 would
    // not be TOML); the width of the second iso is left to its default.
    EXPECT_NE(text.find("dims = [2, 65536, 77]\n"), std::string::npos);
    EXPECT_NE(text.find("width = 16384\n"), std::string::npos);
    EXPECT_NE(text.find("opacity_cutoff = 1.0\n"), std::string::npos);
    EXPECT_NE(text.find("eye = [0.30000000000000004, -0.3333333333333333, 1e+21]\n"),
              std::string::npos);
    EXPECT_EQ(parseScene(text, s.file).transfer.isos[1].width, 0.0);
}

TEST(SceneWriter, RawKeysRoundTrip) {
    Scene s;
    s.file = "/scenes/raw.toml";
    s.volume.source = VolumeSource::Raw;
    s.volume.file = "/data/v.raw";
    s.volume.dtype = DType::F32;
    s.volume.bigEndian = true;
    s.volume.headerBytes = uint64_t(1) << 40;
    s.reconstruction.method = Method::Bspline;
    s.reconstruction.support = 3.25;  // grids use support given or not: written, read as given
    s.integration.scheme = Scheme::Truth;
    expectRoundTrip([&] {
        Scene given = s;
        given.reconstruction.supportGiven = true;
        return given;
    }());
    EXPECT_TRUE(parseScene(sceneToToml(s), s.file).reconstruction.supportGiven);
    for (DType dtype : {DType::U8, DType::U16, DType::I16}) {
        s.volume.dtype = dtype;
        s.volume.bigEndian = false;
        s.reconstruction.supportGiven = true;
        expectRoundTrip(s);
    }
}

TEST(SceneWriter, OptionalValuesOnlyWhenSet) {
    Scene s;
    s.file = kPath;
    const std::string text = sceneToToml(s);
    for (const char* key : {"eye =", "target =", "range =", "table_step =", "support =", "file =",
                            "solution =", "array =", "dtype =", "byte_order =", "header_bytes =",
                            "points =", "[[transfer.iso]]", "[[lighting.lights]]"})
        EXPECT_EQ(text.find(key), std::string::npos) << key << " in\n" << text;
    expectRoundTrip(s);
    // A mesh without support keeps kMeshSupport: its ignored grid default is not written.
    Scene mesh = parseScene("[volume]\nsource = \"mesh\"\nfile = \"m.vtk\"\n", kPath);
    EXPECT_EQ(sceneToToml(mesh).find("support ="), std::string::npos);
    expectRoundTrip(mesh);
    // Relative paths are written absolute (relative to the working directory, as the program
    // meant them), so the scene file may be saved anywhere.
    mesh.volume.file = "rel/m.vtk";
    EXPECT_EQ(parseScene(sceneToToml(mesh), "/elsewhere/s.toml").volume.file,
              std::filesystem::absolute("rel/m.vtk"));
}

TEST(SceneWriter, EveryEnumRoundTrips) {
    for (Method method : {Method::Mls, Method::Trilinear, Method::Bspline, Method::Analytic,
                          Method::TetLinear}) {
        Scene s;
        s.file = kPath;
        s.reconstruction.method = method;
        if (method == Method::TetLinear) {
            s.volume.source = VolumeSource::Mesh;
            s.volume.file = "/data/m.vtk";
        }
        expectRoundTrip(s);
    }
    for (Basis basis : {Basis::Constant, Basis::Linear, Basis::Quadratic})
        for (Weight weight : {Weight::Wendland, Weight::Interpolating})
            for (Scheme scheme : {Scheme::Standard, Scheme::Adaptive, Scheme::Truth}) {
                Scene s;
                s.file = kPath;
                s.reconstruction.basis = basis;
                s.reconstruction.weight = weight;
                s.integration.scheme = scheme;
                expectRoundTrip(s);
            }
}

TEST(SceneWriter, NonFiniteValueNamesTheKey) {
    Scene s;
    s.lighting.shininess = std::numeric_limits<double>::infinity();
    try {
        sceneToToml(s);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("[lighting] shininess = inf is not finite"),
                  std::string::npos)
            << e.what();
    }
}

TEST(SceneWriter, SaveWritesAndLoadReadsBack) {
    const auto dir = std::filesystem::temp_directory_path() / cat("vmls_test_save_", ::getpid());
    std::filesystem::create_directories(dir);
    const auto file = dir / "saved.toml";
    Scene s = everyValueScene();
    s.file = file;
    saveScene(file, s);
    const Scene back = loadScene(file);
    expectSameScene(s, back);
    std::ifstream in(file, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, sceneToToml(s));
    std::filesystem::remove_all(dir);
}

TEST(SceneWriter, SaveToUnwritablePathNamesIt) {
    try {
        saveScene("/nonexistent/dir/x.toml", Scene{});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(),
                     "cannot write scene file '/nonexistent/dir/x.toml': No such file or directory");
    }
    EXPECT_FALSE(std::filesystem::exists("/nonexistent/dir/x.toml"));
}

}  // namespace
}  // namespace vmls

TEST(SceneOverrides, Lighting) {
    vmls::Scene s = vmls::parseScene("[lighting]\nambient = 0.5\n", "o.toml",
                                     {"lighting.enabled=true", "lighting.shininess=8"});
    EXPECT_TRUE(s.lighting.enabled);
    EXPECT_EQ(s.lighting.shininess, 8.0);
    EXPECT_EQ(s.lighting.ambient, 0.5);
    EXPECT_TRUE(vmls::parseScene("", "o.toml", {"lighting.enabled=true"}).lighting.enabled);
    EXPECT_EQ(vmls::parseScene("", "o.toml", {"reconstruction.gradient=analytic"})
                  .reconstruction.gradient,
              vmls::Gradient::Analytic);
    try {
        vmls::parseScene("", "o.toml", {"lighting.shininess=0"});
        FAIL() << "no error";
    } catch (const vmls::Error& e) {
        EXPECT_NE(std::string(e.what()).find("--set lighting.shininess=0: [lighting] shininess"),
                  std::string::npos)
            << e.what();
    }
}

// Command-line overrides (vmls --set table.key=value) apply on top of the file and are checked
// like the file's keys, with messages that name the --set they came from.
TEST(SceneOverrides, ApplyOnTopOfTheFile) {
    vmls::Scene s = vmls::parseScene("[integration]\nstep = 0.5\n", "o.toml",
                                     {"integration.step=0.125", "integration.scheme=adaptive",
                                      "camera.width=64", "integration.extrema=false"});
    EXPECT_DOUBLE_EQ(s.integration.step, 0.125);
    EXPECT_EQ(s.integration.scheme, vmls::Scheme::Adaptive);
    EXPECT_EQ(s.camera.width, 64u);
    EXPECT_FALSE(s.integration.extrema);
}

TEST(SceneOverrides, BadOverridesNameTheSet) {
    auto message = [](const std::string& o) {
        try {
            vmls::parseScene("", "o.toml", {o});
        } catch (const vmls::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("integration.step=-1").find("--set integration.step=-1: [integration] step"),
              std::string::npos);
    EXPECT_NE(message("integration.stp=1").find("--set integration.stp=1: unknown key 'stp'"),
              std::string::npos);
    EXPECT_NE(message("foo.bar=1").find("unknown table [foo]"), std::string::npos);
    EXPECT_NE(message("nodot").find("expected TABLE.KEY=VALUE"), std::string::npos);
    EXPECT_NE(message("camera.width=wide").find("width must be an integer"), std::string::npos);
}
