// vmls bench on a stability sweep file (bench/stability/*.toml): runs the study, writes its CSV,
// findings and charts.
#include <cstdlib>
#include <iostream>
#include <memory>

#include "app/bench.h"
#include "core/error.h"
#include "core/progress.h"
#include "gpu/vulkan_context.h"
#include "studies/study.h"

namespace fs = std::filesystem;

namespace vmls {

int runStudy(const BenchOptions& options) {
    const StudyParams params = loadStudyFile(options.file, options.quick);
    const StudyInfo* found = nullptr;
    try {
        found = &findStudy(params.study);
    } catch (const Error& e) {
        fail(options.file.string(), ": [study] name: ", e.what());
    }
    const StudyInfo& study = *found;
    std::unique_ptr<GpuContext> gpu;
    if (study.needsGpu) gpu = std::make_unique<GpuContext>(options.gpu);
    std::cout << "study " << study.name << " (" << study.title << ")"
              << (options.quick ? ", quick sweep" : "") << "\n";
    const double start = nowMs();
    const StudyResult result = study.run({params, gpu.get(), options.out});
    for (const fs::path& p : writeStudy(study, result, params, options.out))
        std::cout << "wrote " << p.string() << "\n";
    for (const std::string& f : result.findings) std::cout << "- " << f << "\n";
    std::cout << "study " << study.name << ": " << result.table.rows().size() << " rows in "
              << (nowMs() - start) / 1000.0 << " s\n";
    if (options.charts && !result.charts.empty()) {
        const fs::path script = fs::path(VMLS_SOURCE_DIR) / "bench" / "plot_stability.py";
        const std::string cmd = cat("\"", script.string(), "\" \"",
                                    (options.out / (study.name + "_charts.json")).string(), "\"");
        std::cout.flush();
        if (std::system(cmd.c_str()) != 0)
            std::cout << "study: charts not drawn (" << cmd << " failed; it needs python3 with "
                      << "matplotlib: apt-get install python3-matplotlib)\n";
    }
    return 0;
}

}  // namespace vmls
