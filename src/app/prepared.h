// A scene resolved into what a render needs (grid, camera, reconstruction, integration, lighting)
// and its preintegration tables: shared by vmls render, info and bench.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <memory>
#include <optional>

#include "hull/hull.h"
#include "io/scene.h"
#include "mesh/tet_linear.h"
#include "mesh/tet_mesh.h"
#include "points/octree.h"
#include "points/point_set.h"
#include "reference/field.h"
#include "render/hull_gpu.h"
#include "render/renderer.h"
#include "preint/preint_table.h"
#include "reference/integrator.h"
#include "reference/reconstruction.h"
#include "volume/regular_grid.h"

namespace vmls {

/// Smallest MLS supports with no fallback (constant, linear, quadratic basis) on a regular grid
/// (spacings) and on a tet mesh's vertices (c x the k-th neighbour distance, k = 12): study 1 of
/// docs/stability.md (bench/stability/support.toml).
constexpr double kSafeGridSupport[3] = {0.85, 1.4, 1.8};
constexpr double kSafeMeshSupport[3] = {1.0, 1.4, 2.0};
/// Distance of the volume's centre from the origin, in length units, up to which the GPU image
/// stays within 1e-3 RMSE of the untranslated one: study 3.
constexpr double kFarFromOriginUnits = 1e12;

/// A tetrahedral mesh or scattered points, ready to render: the samples with their supports, the
/// redundant octree over them and, for a mesh, the hull of its boundary faces.
struct IrregularVolume {
    TetMesh mesh;
    PointSet points;
    SupportStats supports;
    RedundantOctree octree;
    std::unique_ptr<Hull> hull;  // tet meshes; scattered points integrate over their box
    std::unique_ptr<TetLinear> tetLinear;  // method = "tet_linear": point location and normals
    TetTexels tetTexels;                   // and their GPU form
    Box box;
    bool fromGrid = false;  // a regular grid's samples (neighbour_search = "octree")
    // source = "plot3d": the curvilinear grid's size and what its tetrahedralization did.
    struct Curvilinear {
        uvec3 dims{0};
        size_t cells = 0, weldedPoints = 0, blankedPoints = 0, droppedTets = 0;
        double mach = 0.0, reynolds = 0.0;
    };
    std::optional<Curvilinear> curvilinear;
    double hullMs = 0.0;  // boundary extraction, validation and BVH build
    size_t boundaryFaces = 0;

    /// The spans of a ray inside the domain (CPU, double precision).
    std::vector<dvec2> spans(const dvec3& eye, const dvec3& dir) const;
};

struct Prepared {
    Scene scene;
    RegularGrid grid;  // source = "mesh": a placeholder holding the value range
    std::shared_ptr<IrregularVolume> irregular;
    dvec2 range;
    ReconstructionParams mls;
    IntegratorSettings settings;

    /// The length unit along rays, world units.
    double unit() const { return irregular ? irregular->points.unit : grid.unit(); }
    /// What the CPU reference integrates.
    Field field() const;
};

/// The GPU renderer of a prepared scene: a regular grid, or scattered samples whose rays integrate
/// over the spans the hull kernel finds inside the mesh (or over the points' box).
class SceneRenderer {
public:
    SceneRenderer(const GpuContext& ctx, const Prepared& prepared, const PreintTables& tables);
    ~SceneRenderer();
    /// renderMs includes the hull pass; hullMs is that part.
    Rendering render(const CameraBasis& camera);
    double hullMs() const { return m_hullMs; }
    Renderer& renderer() { return *m_renderer; }
    /// See Renderer::reloadTables.
    void reloadTables() { m_renderer->reloadTables(); }
    /// Compiles the pipelines the first render would (the window builds an edited scene's
    /// renderer on a worker thread, so that the frame loop does not wait for the compile).
    void prepareKernels();

private:
    const Prepared& m_prepared;
    std::unique_ptr<Renderer> m_renderer;
    std::unique_ptr<HullGpu> m_hull;
    double m_hullMs = 0.0;
};

/// What docs/stability.md found for this scene's parameters: a support below the smallest safe
/// one of its basis, a volume farther from the origin than the GPU's float holds; one sentence
/// each (empty when none applies). vmls info and render print them.
std::vector<std::string> stabilityWarnings(const Prepared& p);

/// Loads the scene with its overrides; `truth` switches to the truth scheme.
Prepared prepare(const std::filesystem::path& scene, const std::vector<std::string>& overrides,
                 bool truth);

/// Recomputes what follows from the scene's [reconstruction], [integration] and [lighting]
/// without loading the volume again (p.mls, p.settings); for edits that keep the samples.
void refreshSettings(Prepared& p);

/// The same for a scene already loaded (an edited one: vmls view).
Prepared prepareScene(Scene scene, bool truth = false);

/// The tables' largest quadrature step (Sec. 5), units: the scene's table_step, else the longest
/// table length. The sub-steps are bounded by optical depth 0.25 as well and the colour of each
/// transfer-function piece is exact, so the step never limits accuracy: from 1/16 to 256 times the
/// shortest length the texels agree to 6e-8 (docs/stability.md, table accuracy). It was a quarter
/// of the shortest length, which made the standard scheme's 7 clip levels 2x slower to build.
double tableQuadratureStep(const IntegrationDesc& integration, const std::vector<double>& lengths);

/// The preintegration tables of the scene's transfer function for the scheme's lengths; ms is set
/// to the build time. Progress shows on a terminal.
PreintTables buildTables(const Prepared& p, double& ms);

/// The same for a scene whose transfer function, integration or lighting was edited, over the
/// scalar range `range`; with `quiet`, no progress (a background build).
PreintTables buildTables(const Scene& scene, dvec2 range, double& ms, bool quiet);

}  // namespace vmls
