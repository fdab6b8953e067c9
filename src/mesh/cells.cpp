// Splitting VTK's linear solids into tets by pulling from the lowest-numbered point.
#include "mesh/cells.h"

#include <algorithm>
#include <array>
#include <cstdio>

#include "core/error.h"

namespace vmls {

namespace {

constexpr uint32_t kVertex = 1, kPolyVertex = 2, kTetra = 10, kVoxel = 11, kHexahedron = 12,
                   kWedge = 13, kPyramid = 14;

/// A solid's faces as local point indices in cyclic order (3 or 4 of them; -1 ends a triangle).
using Face = std::array<int, 4>;

struct SolidShape {
    int points;
    std::vector<Face> faces;
};

const SolidShape* shapeOf(uint32_t type) {
    // VTK's point order; a voxel is reordered into a hexahedron before it gets here.
    static const SolidShape tetra{4, {{0, 1, 2, -1}, {0, 1, 3, -1}, {1, 2, 3, -1}, {0, 2, 3, -1}}};
    static const SolidShape hexahedron{
        8,
        {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
    static const SolidShape wedge{
        6, {{0, 1, 2, -1}, {3, 5, 4, -1}, {0, 3, 4, 1}, {1, 4, 5, 2}, {2, 5, 3, 0}}};
    static const SolidShape pyramid{
        5, {{0, 3, 2, 1}, {0, 1, 4, -1}, {1, 2, 4, -1}, {2, 3, 4, -1}, {3, 0, 4, -1}}};
    switch (type) {
        case kTetra: return &tetra;
        case kVoxel:
        case kHexahedron: return &hexahedron;
        case kWedge: return &wedge;
        case kPyramid: return &pyramid;
        default: return nullptr;
    }
}

/// Points a cell of this type must have; 0 = any number (poly vertex, polygon, polyhedron...).
size_t pointCount(uint32_t type) {
    switch (type) {
        case 1: return 1;   // vertex
        case 3: return 2;   // line
        case 5: return 3;   // triangle
        case 8:             // pixel
        case 9: return 4;   // quad
        case 10: return 4;  // tetra
        case 11:            // voxel
        case 12: return 8;  // hexahedron
        case 13: return 6;  // wedge
        case 14: return 5;  // pyramid
        case 15: return 10; // pentagonal prism
        case 16: return 12; // hexagonal prism
        case 21: return 3;  // quadratic edge
        case 22: return 6;  // quadratic triangle
        case 23: return 8;  // quadratic quad
        case 24: return 10; // quadratic tetra
        case 25: return 20; // quadratic hexahedron
        case 26: return 15; // quadratic wedge
        case 27: return 13; // quadratic pyramid
        case 28: return 9;  // biquadratic quad
        case 29: return 27; // triquadratic hexahedron
        default: return 0;
    }
}

/// A tet of a split solid, oriented here (its corner order is the split's, not the file's); a
/// tetra cell keeps the file's order, for validate() to find and count inverted ones.
void addTet(TetMesh& mesh, Tet t, bool orient = true) {
    for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
            if (t[size_t(a)] == t[size_t(b)]) return;  // a collapsed cell's empty piece
    if (orient && tetVolume(mesh, t) < 0.0) std::swap(t[2], t[3]);
    mesh.tets.push_back(t);
}

}  // namespace

std::string vtkCellTypeName(uint32_t type) {
    static const std::map<uint32_t, const char*> names = {
        {0, "empty_cell"}, {1, "vertex"}, {2, "poly_vertex"}, {3, "line"}, {4, "poly_line"},
        {5, "triangle"}, {6, "triangle_strip"}, {7, "polygon"}, {8, "pixel"}, {9, "quad"},
        {10, "tetra"}, {11, "voxel"}, {12, "hexahedron"}, {13, "wedge"}, {14, "pyramid"},
        {15, "pentagonal_prism"}, {16, "hexagonal_prism"}, {21, "quadratic_edge"},
        {22, "quadratic_triangle"}, {23, "quadratic_quad"}, {24, "quadratic_tetra"},
        {25, "quadratic_hexahedron"}, {26, "quadratic_wedge"}, {27, "quadratic_pyramid"},
        {28, "biquadratic_quad"}, {29, "triquadratic_hexahedron"}, {30, "quadratic_linear_quad"},
        {31, "quadratic_linear_wedge"}, {32, "biquadratic_quadratic_wedge"},
        {33, "biquadratic_quadratic_hexahedron"}, {34, "biquadratic_triangle"},
        {35, "cubic_line"}, {36, "quadratic_polygon"}, {37, "triquadratic_pyramid"},
        {41, "convex_point_set"}, {42, "polyhedron"}, {68, "lagrange_curve"},
        {69, "lagrange_triangle"}, {70, "lagrange_quadrilateral"}, {71, "lagrange_tetrahedron"},
        {72, "lagrange_hexahedron"}, {73, "lagrange_wedge"}, {74, "lagrange_pyramid"},
        {75, "bezier_curve"}, {76, "bezier_triangle"}, {77, "bezier_quadrilateral"},
        {78, "bezier_tetrahedron"}, {79, "bezier_hexahedron"}, {80, "bezier_wedge"},
        {81, "bezier_pyramid"}};
    auto it = names.find(type);
    return it != names.end() ? it->second : cat("type ", type);
}

bool isLinearSolid(uint32_t type) { return type >= kTetra && type <= kPyramid; }

bool hasLinearSolids(const std::map<uint32_t, size_t>& cellCounts) {
    for (const auto& [type, count] : cellCounts)
        if (isLinearSolid(type) && count > 0) return true;
    return false;
}

std::string describeCells(const std::map<uint32_t, size_t>& cellCounts) {
    std::string solids, others;
    for (const auto& [type, count] : cellCounts) {
        std::string& list = isLinearSolid(type) ? solids : others;
        list += cat(list.empty() ? "" : ", ", count, " ", vtkCellTypeName(type));
    }
    if (others.empty()) return solids;
    return solids.empty() ? "skipped: " + others : solids + "; skipped: " + others;
}

void addVtkCells(TetMesh& mesh, const VtkCells& cells, const std::string& where) {
    const size_t n = cells.size();
    if (cells.offsets.size() != n + 1)
        fail(where, ": ", cells.offsets.size(), " cell offsets for ", n, " cells (need ", n + 1,
             ")");
    const size_t points = mesh.points.size();
    std::map<uint32_t, size_t> counts;
    size_t skipped = 0;
    mesh.tets.reserve(mesh.tets.size() + n);
    for (size_t c = 0; c < n; ++c) {
        const uint32_t type = cells.types[c];
        ++counts[type];
        const uint64_t b = cells.offsets[c], e = cells.offsets[c + 1];
        if (b > e || e > cells.connectivity.size())
            fail(where, ": the offsets of cell ", c, " (", b, " .. ", e,
                 ") are out of order or past the ", cells.connectivity.size(),
                 " connectivity entries");
        const size_t k = size_t(e - b);
        const size_t need = pointCount(type);
        if (need != 0 && k != need)
            fail(where, ": cell ", c, " (", vtkCellTypeName(type), ") has ", k, " points; a ",
                 vtkCellTypeName(type), " has ", need);
        const uint64_t* ids = cells.connectivity.data() + b;
        // A polyhedron's connectivity is a face stream in legacy files; it is skipped unread.
        if (type != 42)
            for (size_t j = 0; j < k; ++j)
                if (ids[j] >= points)
                    fail(where, ": cell ", c, " (", vtkCellTypeName(type), ") point ", j,
                         " has index ", ids[j], ", but there are only ", points,
                         " points (indices 0 .. ", points == 0 ? 0 : points - 1, ")");
        const SolidShape* shape = shapeOf(type);
        if (!shape) {
            ++skipped;
            continue;
        }
        std::array<uint32_t, 8> v{};
        for (size_t j = 0; j < k; ++j) v[j] = uint32_t(ids[j]);
        if (type == kVoxel) v = {v[0], v[1], v[3], v[2], v[4], v[5], v[7], v[6]};
        if (type == kTetra) {
            addTet(mesh, {v[0], v[1], v[2], v[3]}, false);
            continue;
        }
        // Pull from the lowest-numbered point: cone it over the faces without it.
        int apex = 0;
        for (int j = 1; j < shape->points; ++j)
            if (v[size_t(j)] < v[size_t(apex)]) apex = j;
        for (const Face& f : shape->faces) {
            const int corners = f[3] < 0 ? 3 : 4;
            if (std::find(f.begin(), f.begin() + corners, apex) != f.begin() + corners) continue;
            const uint32_t a = v[size_t(apex)];
            if (corners == 3) {
                addTet(mesh, {a, v[size_t(f[0])], v[size_t(f[1])], v[size_t(f[2])]});
                continue;
            }
            int low = 0;  // the face's own lowest point starts its diagonal
            for (int j = 1; j < 4; ++j)
                if (v[size_t(f[size_t(j)])] < v[size_t(f[size_t(low)])]) low = j;
            auto at = [&](int j) { return v[size_t(f[size_t((low + j) % 4)])]; };
            addTet(mesh, {a, at(0), at(1), at(2)});
            addTet(mesh, {a, at(0), at(2), at(3)});
        }
    }
    for (const auto& [type, count] : counts) mesh.cellCounts[type] += count;
    mesh.skippedCells += skipped;
    if (skipped == 0) return;
    std::string kinds;
    bool onlyVertices = true;
    for (const auto& [type, count] : counts) {
        if (shapeOf(type)) continue;
        if (type != kVertex && type != kPolyVertex) onlyVertices = false;
        kinds += cat(kinds.empty() ? "" : ", ", count, " ", vtkCellTypeName(type));
    }
    if (!hasLinearSolids(counts)) {
        if (onlyVertices) return;  // scattered points
        fail(where, ": no cell is a linear solid (", kinds,
             "); vmls renders tetra, hexahedron, voxel, wedge and pyramid cells, or the points "
             "of a file of vertices only");
    }
    std::fprintf(stderr, "note: %s: %s cell(s) skipped: not linear solids\n", where.c_str(),
                 kinds.c_str());
}

}  // namespace vmls
