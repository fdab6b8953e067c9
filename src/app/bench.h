// vmls bench: speed against accuracy for every configuration of a benchmark file (the paper's
// Table 1, as a chart), and the reconstruction-quality study on Marschner-Lobb.
#pragma once

#include <filesystem>

#include "gpu/vulkan_context.h"

namespace vmls {

struct BenchOptions {
    std::filesystem::path file;  // the benchmark description (TOML)
    std::filesystem::path out;   // directory of the CSV, markdown, EXR and PNG outputs
    bool quick = false;          // apply the file's [quick] table
    bool charts = true;          // run bench/plot_bench.py on the results
    GpuOptions gpu;
};

/// Runs the benchmark; prints progress and a summary; returns the process exit code.
int runBench(const BenchOptions& options);

/// Runs the stability study of a sweep file ([study], studies/study.h): its CSV, findings
/// (markdown) and charts go to options.out.
int runStudy(const BenchOptions& options);

}  // namespace vmls
