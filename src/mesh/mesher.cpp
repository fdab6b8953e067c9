#include "mesh/mesher.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <tuple>

#define TETLIBRARY  // libtet is built with it: TetGen errors are thrown as int, never exit()
#include <tetgen.h>

#include "core/error.h"
#include "core/file_bytes.h"
#include "core/progress.h"

namespace fs = std::filesystem;

namespace vmls {

namespace {

/// Ratio of the 'a' bound to the mean tet volume TetGen produces on a box with q1.414, measured
/// on the bucky box: 2.4 at 4K tets, 2.1 at 34K, 1.9 at 0.9M. The quality refinement splits below
/// the bound, so a = V / N would give about half the tets asked for.
constexpr double kVolumeBoundPerMeanTet = 2.0;

const char* tetgenFailure(int code) {
    switch (code) {
    case 1: return "out of memory";
    case 2: return "an internal error of TetGen";
    case 3: return "the surface intersects itself";
    case 4: return "a very small input feature (points or faces too close for the size bound)";
    case 5: return "two very close input facets";
    case 10: return "invalid input";
    default: return "an unknown failure";
    }
}

/// Copies TetGen's output into a mesh (0-based indices, the 'z' switch).
TetMesh fromTetgen(const tetgenio& out, const std::string& name) {
    TetMesh mesh;
    mesh.file = name;
    mesh.format = "generated";
    size_t n = size_t(out.numberofpoints);
    mesh.points.resize(n);
    for (size_t i = 0; i < n; ++i)
        mesh.points[i] = dvec3(out.pointlist[3 * i], out.pointlist[3 * i + 1],
                               out.pointlist[3 * i + 2]);
    mesh.values.assign(n, 0.0);
    size_t corners = size_t(out.numberofcorners);
    mesh.tets.resize(size_t(out.numberoftetrahedra));
    for (size_t t = 0; t < mesh.tets.size(); ++t)
        for (size_t c = 0; c < 4; ++c)
            mesh.tets[t][c] = uint32_t(out.tetrahedronlist[t * corners + c]);
    return mesh;
}

TetMesh runTetgen(tetgenio& in, tetgenio* addin, const std::string& switches,
                  const std::string& name, bool verbose) {
    std::vector<char> sw(switches.begin(), switches.end());
    sw.push_back('\0');
    tetgenio out;
    double t0 = nowMs();
    if (verbose) std::cout << "tetgen -" << switches << " ..." << std::flush;
    try {
        tetrahedralize(sw.data(), &in, &out, addin, nullptr);
    } catch (int code) {
        fail(name, ": TetGen failed with code ", code, ": ", tetgenFailure(code));
    }
    if (verbose) std::cout << " " << (nowMs() - t0) / 1000.0 << " s\n";
    if (out.numberoftetrahedra <= 0) fail(name, ": TetGen made no tetrahedra");
    return fromTetgen(out, name);
}

void setTriangleFacet(tetgenio::facet& f, const int* v, int n) {
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    f.numberofholes = 0;
    f.holelist = nullptr;
    f.polygonlist[0].numberofvertices = n;
    f.polygonlist[0].vertexlist = new int[size_t(n)];
    std::copy(v, v + n, f.polygonlist[0].vertexlist);
}

void setPoints(tetgenio& io, const std::vector<dvec3>& points) {
    io.numberofpoints = int(points.size());
    io.pointlist = new REAL[points.size() * 3];
    for (size_t i = 0; i < points.size(); ++i)
        for (int a = 0; a < 3; ++a) io.pointlist[3 * i + size_t(a)] = points[i][a];
}

double boxVolume(const Box& b) {
    dvec3 e = b.hi - b.lo;
    return e.x * e.y * e.z;
}

}  // namespace

double maxVolumeForTets(double domainVolume, size_t tets) {
    return kVolumeBoundPerMeanTet * domainVolume / double(std::max<size_t>(tets, 1));
}

std::string tetgenSwitches(const MeshingOptions& o, double domainVolume) {
    // p: the input is a PLC; z: 0-based output; Q: quiet (we print our own summary).
    std::string s = "pzQ";
    if (o.quality > 0.0) {
        if (o.quality < 1.0)
            fail("--quality ", o.quality, " is below 1; TetGen's radius-edge bound must be >= 1 ",
                 "(1.414 is a good choice, 2 is TetGen's default)");
        s += cat("q", o.quality);
    }
    double a = o.maxVolume;
    if (a < 0.0) fail("--max-volume ", a, " must be > 0");
    if (a == 0.0 && o.targetTets > 0) a = maxVolumeForTets(domainVolume, o.targetTets);
    if (a > 0.0) s += cat("a", a);
    return s;
}

TetMesh meshBox(const Box& b, const MeshingOptions& options, const fs::path& name,
                const std::function<double(const dvec3&)>& value, const std::string& valueName) {
    tetgenio in;
    std::vector<dvec3> corners;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i)
                corners.emplace_back(i ? b.hi.x : b.lo.x, j ? b.hi.y : b.lo.y, k ? b.hi.z : b.lo.z);
    setPoints(in, corners);
    // Corner c = i + 2j + 4k; the six faces as quads.
    const int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                             {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
    in.numberoffacets = 6;
    in.facetlist = new tetgenio::facet[6];
    for (int f = 0; f < 6; ++f) setTriangleFacet(in.facetlist[f], faces[f], 4);

    tetgenio addin;
    std::string switches = tetgenSwitches(options, boxVolume(b));
    if (options.seedPoints > 0) {
        // Random interior points, inserted before refinement ('i'): an irregular start, so the
        // mesh does not inherit the box's symmetry.
        std::mt19937_64 rng(options.seed);
        std::vector<dvec3> seeds(options.seedPoints);
        for (dvec3& p : seeds)
            for (int a = 0; a < 3; ++a) {
                std::uniform_real_distribution<double> u(0.0, 1.0);
                double t = 0.001 + 0.998 * u(rng);  // off the faces, where they would be coplanar
                p[a] = b.lo[a] + t * (b.hi[a] - b.lo[a]);
            }
        setPoints(addin, seeds);
        switches += "i";
    }
    TetMesh mesh = runTetgen(in, options.seedPoints > 0 ? &addin : nullptr, switches, name.string(),
                             options.verbose);
    for (size_t i = 0; i < mesh.points.size(); ++i)
        mesh.values[i] = value(glm::clamp(mesh.points[i], b.lo, b.hi));
    mesh.valueName = valueName;
    validate(mesh, true);
    return mesh;
}

TetMesh delaunayMesh(const std::vector<dvec3>& points, const fs::path& name) {
    tetgenio in;
    setPoints(in, points);
    // z: 0-based output; Q: quiet. No 'p' (a point set, not a PLC) and no 'q'/'a' (no Steiner
    // points): the output vertices are the input ones, in order.
    TetMesh mesh = runTetgen(in, nullptr, "zQ", name.string(), false);
    if (mesh.points.size() != points.size())
        fail(name.string(), ": TetGen returned ", mesh.points.size(), " of ", points.size(),
             " points");
    for (size_t i = 0; i < points.size(); ++i)
        if (mesh.points[i] != points[i])
            fail(name.string(), ": TetGen reordered the points (point ", i, ")");
    validate(mesh, true);
    return mesh;
}

namespace {

std::vector<std::pair<std::string, size_t>> tokens(const std::string& text, char comment) {
    std::vector<std::pair<std::string, size_t>> t;
    std::istringstream lines(text);
    std::string line;
    size_t no = 0;
    while (std::getline(lines, line)) {
        ++no;
        if (comment) {
            size_t c = line.find(comment);
            if (c != std::string::npos) line.resize(c);
        }
        std::istringstream w(line);
        std::string s;
        while (w >> s) t.emplace_back(s, no);
    }
    return t;
}

double number(const std::string& s, const fs::path& file, size_t line) {
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v))
        fail(file.string(), ":", line, ": malformed number '", s, "'");
    return v;
}

Surface readOff(const fs::path& file) {
    auto t = tokens(readFileBytes(file, "surface file"), '#');
    size_t i = 0;
    auto next = [&](const char* what) -> const std::pair<std::string, size_t>& {
        if (i >= t.size()) fail(file.string(), ": unexpected end of file reading ", what,
                                " (truncated?)");
        return t[i++];
    };
    auto integer = [&](const char* what) {
        const auto& [s, line] = next(what);
        double v = number(s, file, line);
        if (v < 0 || v != std::floor(v) || v > 1e9)
            fail(file.string(), ":", line, ": ", what, " must be a non-negative integer, not '", s,
                 "'");
        return size_t(v);
    };
    if (t.empty() || t[0].first != "OFF") fail(file.string(),
                                               ": not an OFF file (no 'OFF' header)");
    i = 1;
    Surface s;
    s.file = file;
    size_t nv = integer("the vertex count"), nf = integer("the face count");
    integer("the edge count");
    for (size_t v = 0; v < nv; ++v) {
        dvec3 p;
        for (int a = 0; a < 3; ++a) {
            const auto& [w, line] = next("a vertex");
            p[a] = number(w, file, line);
        }
        s.points.push_back(p);
    }
    for (size_t f = 0; f < nf; ++f) {
        size_t k = integer("a face size");
        if (k < 3) fail(file.string(), ": face ", f, " has ", k, " vertices (>= 3 needed)");
        std::vector<uint32_t> idx;
        for (size_t j = 0; j < k; ++j) {
            size_t v = integer("a face index");
            if (v >= nv)
                fail(file.string(), ": face ", f, " uses vertex ", v, ", but there are only ", nv);
            idx.push_back(uint32_t(v));
        }
        // Any colour after the indices would be read as the next face; OFF files with per-face
        // colours are rare for closed surfaces and then fail with a clear count error.
        for (size_t j = 1; j + 1 < k; ++j) s.triangles.push_back({idx[0], idx[j], idx[j + 1]});
    }
    if (i != t.size()) fail(file.string(), ": ", t.size() - i, " extra words after the last face");
    return s;
}

Surface readStl(const fs::path& file) {
    std::string data = readFileBytes(file, "surface file");
    Surface s;
    s.file = file;
    std::map<std::tuple<double, double, double>, uint32_t> index;
    auto vertex = [&](const dvec3& p) {
        auto [it, inserted] = index.try_emplace({p.x, p.y, p.z}, uint32_t(s.points.size()));
        if (inserted) s.points.push_back(p);
        return it->second;
    };
    auto addTriangle = [&](const dvec3& a, const dvec3& b, const dvec3& c) {
        Tri t{vertex(a), vertex(b), vertex(c)};
        if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) s.triangles.push_back(t);
    };
    bool binary = false;
    if (data.size() >= 84) {
        uint32_t n = 0;
        std::memcpy(&n, data.data() + 80, 4);  // little-endian on every host vmls builds on
        binary = uint64_t(n) * 50 + 84 == data.size();
    }
    if (binary) {
        uint32_t n = 0;
        std::memcpy(&n, data.data() + 80, 4);
        for (uint32_t f = 0; f < n; ++f) {
            const char* p = data.data() + 84 + size_t(f) * 50 + 12;
            dvec3 v[3];
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a) {
                    float x;
                    std::memcpy(&x, p + 4 * (3 * k + a), 4);
                    if (!std::isfinite(x))
                        fail(file.string(), ": triangle ", f, " has a non-finite coordinate");
                    v[k][a] = x;
                }
            addTriangle(v[0], v[1], v[2]);
        }
    } else {
        auto t = tokens(data, 0);
        if (t.empty() || t[0].first != "solid")
            fail(file.string(), ": not an STL file (no 'solid' header, and not binary STL size)");
        std::vector<dvec3> corners;
        for (size_t i = 0; i < t.size(); ++i) {
            if (t[i].first != "vertex") continue;
            if (i + 3 >= t.size()) fail(file.string(), ":", t[i].second, ": truncated vertex");
            dvec3 p;
            for (int a = 0; a < 3; ++a) p[a] = number(t[i + 1 + size_t(a)].first, file,
                                                      t[i].second);
            corners.push_back(p);
            i += 3;
        }
        if (corners.size() % 3 != 0)
            fail(file.string(), ": ", corners.size(), " vertices, not a multiple of 3");
        for (size_t i = 0; i < corners.size(); i += 3)
            addTriangle(corners[i], corners[i + 1], corners[i + 2]);
    }
    return s;
}

}  // namespace

Surface readSurface(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    Surface s;
    if (ext == ".off")
        s = readOff(file);
    else if (ext == ".stl")
        s = readStl(file);
    else
        fail(file.string(), ": unknown surface format '", ext, "' (vmls reads .off, .stl, .poly)");
    if (s.triangles.empty()) fail(file.string(), ": the surface has no faces");
    return s;
}

void writeOff(const Surface& surface, const fs::path& file) {
    std::ofstream out(file);
    if (!out) fail("cannot write ", file.string());
    out.precision(17);
    out << "OFF\n" << surface.points.size() << ' ' << surface.triangles.size() << " 0\n";
    for (const dvec3& p : surface.points) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
    for (const Tri& t
         : surface.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    if (!out) fail("write error on ", file.string());
}

Surface makeTorus(double R, double r, uint32_t segments) {
    if (!(r > 0.0) || !(R > r))
        fail("torus: needs 0 < r < R (got R = ", R, ", r = ", r, "); otherwise it has no hole");
    if (segments < 3) fail("torus: --segments must be >= 3");
    uint32_t nu = segments, nv = std::max(3u, segments / 2);
    Surface s;
    s.file = "torus";
    for (uint32_t i = 0; i < nu; ++i)
        for (uint32_t j = 0; j < nv; ++j) {
            double u = 2.0 * std::numbers::pi * i / nu, v = 2.0 * std::numbers::pi * j / nv;
            s.points.emplace_back((R + r * std::cos(v)) * std::cos(u),
                                  (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
        }
    auto id = [&](uint32_t i, uint32_t j) { return (i % nu) * nv + j % nv; };
    // (i, j) -> (i+1, j) runs along u, -> (i, j+1) along v; d/du x d/dv points outward.
    for (uint32_t i = 0; i < nu; ++i)
        for (uint32_t j = 0; j < nv; ++j) {
            s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return s;
}

TetMesh meshSurface(const Surface& surface, const MeshingOptions& options) {
    const std::string name = surface.file.string();
    OddEdge odd = findOddBoundaryEdge(surface.triangles);
    if (odd.found)
        fail(name, ": the surface is not closed: edge (", odd.a, ", ", odd.b, ") is used by ",
             odd.faces, " face", odd.faces > 1 ? "s" : "", "; TetGen needs a closed surface");
    double volume = 0.0;  // by the divergence theorem, for the size bound of --tets
    for (const Tri& t : surface.triangles)
        volume += signedVolume(dvec3(0.0), surface.points[t[0]], surface.points[t[1]],
                               surface.points[t[2]]);
    tetgenio in;
    setPoints(in, surface.points);
    in.numberoffacets = int(surface.triangles.size());
    in.facetlist = new tetgenio::facet[surface.triangles.size()];
    for (size_t f = 0; f < surface.triangles.size(); ++f) {
        int v[3] = {int(surface.triangles[f][0]), int(surface.triangles[f][1]),
                    int(surface.triangles[f][2])};
        setTriangleFacet(in.facetlist[f], v, 3);
    }
    TetMesh mesh = runTetgen(in, nullptr, tetgenSwitches(options, std::abs(volume)), name,
                             options.verbose);
    validate(mesh, true);
    return mesh;
}

TetMesh meshSurfaceFile(const fs::path& file, const MeshingOptions& options) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext != ".poly") return meshSurface(readSurface(file), options);
    if (!fs::exists(file)) fail("cannot open surface file ", file.string());
    tetgenio in;
    std::string base = fs::path(file).replace_extension().string();
    std::vector<char> arg(base.begin(), base.end());
    arg.push_back('\0');
    try {
        if (!in.load_poly(arg.data()))
            fail(file.string(), ": TetGen could not read the .poly file (see its message above)");
    } catch (int code) {
        fail(file.string(), ": TetGen's loader rejected the file (code ", code, ")");
    }
    Box b = boundingBox([&] {
        std::vector<dvec3> p;
        for (int i = 0; i < in.numberofpoints; ++i)
            p.emplace_back(in.pointlist[3 * i], in.pointlist[3 * i + 1], in.pointlist[3 * i + 2]);
        return p;
    }());
    // The box volume over-estimates a nonconvex domain, so --tets gives fewer tets here.
    TetMesh mesh = runTetgen(in, nullptr, tetgenSwitches(options, boxVolume(b)), file.string(),
                             options.verbose);
    validate(mesh, true);
    return mesh;
}

std::function<double(const dvec3&)> namedField(const std::string& name, const Box& box, double R) {
    dvec3 c = 0.5 * (box.lo + box.hi);
    if (name == "x") return [](const dvec3& p) { return p.x; };
    if (name == "y") return [](const dvec3& p) { return p.y; };
    if (name == "z") return [](const dvec3& p) { return p.z; };
    if (name == "radius") return [c](const dvec3& p) { return glm::length(p - c); };
    if (name == "torus")
        return [c, R](const dvec3& p) {
            dvec3 d = p - c;
            double rho = std::sqrt(d.x * d.x + d.y * d.y) - R;
            return std::sqrt(rho * rho + d.z * d.z);
        };
    fail("--field '", name, "' is not one of x, y, z, radius, torus");
}

void applyField(TetMesh& mesh, const std::function<double(const dvec3&)>& field,
                const std::string& name) {
    for (size_t i = 0; i < mesh.points.size(); ++i) mesh.values[i] = field(mesh.points[i]);
    mesh.valueName = name;
}

}  // namespace vmls
