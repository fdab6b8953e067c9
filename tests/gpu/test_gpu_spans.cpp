// Rays that integrate over several spans (as through a nonconvex hull): GPU against the CPU
// reference with the same spans, both schemes, shaded and unshaded.
#include <cmath>

#include "support/test_scenes.h"
#include "gpu_fixture.h"
#include "support/test_settings.h"
#include "io/image_compare.h"
#include "reference/field.h"
#include "reference/lighting.h"
#include "reference/reference_renderer.h"
#include "render/renderer.h"

using namespace vmls;
using vmls::testing::GpuTest;

namespace {

// The box span cut into three with two gaps, by fractions of its length.
std::vector<dvec2> threeSpans(const Box& box, const dvec3& eye, const dvec3& dir) {
    std::vector<dvec2> one = boxSpans(box, eye, dir);
    if (one.empty()) return one;
    const double a = one[0].x, len = one[0].y - one[0].x;
    return {{a, a + 0.3 * len}, {a + 0.45 * len, a + 0.7 * len}, {a + 0.8 * len, a + len}};
}

}  // namespace

class GpuSpans : public GpuTest {};

TEST_F(GpuSpans, SeveralSpansPerRayMatchCpu) {
    RegularGrid grid = vmls::testing::marschnerLobbGrid();
    ReconstructionParams mls;
    TransferFunction tf = vmls::testing::marschnerLobbTf();
    CameraBasis camera = vmls::testing::marschnerLobbCamera(48, 40);
    const Box box = grid.box();
    Field field = gridField(grid, mls);
    field.spans = [box](const dvec3& e, const dvec3& d) { return threeSpans(box, e, d); };
    std::vector<shared::RaySpans> spans(size_t(camera.width) * camera.height);
    size_t multi = 0;
    for (uint32_t j = 0; j < camera.height; ++j)
        for (uint32_t i = 0; i < camera.width; ++i) {
            std::vector<dvec2> s = field.spans(camera.eye, camera.rayDirection(i, j));
            shared::RaySpans& r = spans[size_t(j) * camera.width + i];
            r = {};
            r.info.x = uint32_t(s.size());
            for (size_t k = 0; k < s.size(); ++k) {
                vec4& pair = r.spans[k / 2];
                if (k % 2 == 0) pair.x = float(s[k].x), pair.y = float(s[k].y);
                else pair.z = float(s[k].x), pair.w = float(s[k].y);
            }
            multi += s.size() > 1;
        }
    ASSERT_GT(multi, 500u);
    for (bool lit : {false, true}) {
        for (int variant = 0; variant < 3; ++variant) {
            const Scheme scheme = variant == 0 ? Scheme::Standard : Scheme::Adaptive;
            IntegratorSettings settings;
            settings.integration.scheme = scheme;
            settings.integration.subdivision =
                variant == 2 ? Subdivision::Predicted : Subdivision::Bisection;
            settings.integration.step = 0.5;
            LightingParams light;
            light.enabled = lit;
            settings = vmls::testing::lit(settings, light, dvec2(0.0, 1.0), grid.unit());
            std::vector<double> lengths = tableLengths(settings.integration);
            PreintTables tables = buildPreintTables(tf, 128, lengths, lengths.back() / 4, {}, lit);
            Renderer renderer(ctx(), grid, mls, tables, settings);
            renderer.setSpans(spans);
            Rendering gpu = renderer.render(camera);
            Rendering cpu = renderReference(field, tables, settings, camera);
            Rendering whole = renderReference(grid, mls, tables, settings, camera);
            double e = compareImages(gpu.image, cpu.image).rmse;
            double gaps = compareImages(cpu.image, whole.image).rmse;
            std::printf("%s, %s, 3 spans: GPU vs CPU RMSE %.3g, evaluations %llu vs %llu; the gaps "
                        "change the image by RMSE %.3g\n",
                        variant == 2 ? "predicted" : std::string(toString(scheme)).c_str(),
                        lit ? "shaded" : "unshaded", e,
                        (unsigned long long)gpu.stats.mlsEvaluations,
                        (unsigned long long)cpu.stats.mlsEvaluations, gaps);
            EXPECT_LE(e, scheme == Scheme::Adaptive ? 3e-4 : 1e-4);
            EXPECT_NEAR(double(gpu.stats.mlsEvaluations), double(cpu.stats.mlsEvaluations),
                        0.002 * double(cpu.stats.mlsEvaluations));
            EXPECT_GT(gaps, 1e-2);
            EXPECT_EQ(gpu.stats.unfinishedRays, 0u);
        }
    }
}
