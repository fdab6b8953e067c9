// Benchmark description read from a TOML file (vmls bench): the scenes, the reconstructions and
// the integration sweeps to measure, and the reconstruction-quality study. bench/README.md
// documents every key.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/scene_file.h"

namespace vmls {

/// [[reconstruction]]: a named set of scene overrides ("reconstruction.basis=linear", ...).
struct BenchReconstruction {
    std::string name;
    std::vector<std::string> sets;
};

/// One adaptive configuration: l_min, l_max, epsilon (units of the scene).
struct BenchAdaptive {
    double lMin = 0.16, lMax = 2.6, epsilon = 0.03;
};

/// [[scene]]: a scene file with its sweeps.
struct BenchScene {
    std::string name;
    std::filesystem::path file;          // resolved relative to the benchmark file
    std::vector<std::string> sets;       // overrides applied to every configuration
    bool analytic = false;               // also compare against method = "analytic"
    double truthStep = 0.02;             // step of the ground truth (units)
    std::vector<std::string> reconstructions;  // names of [[reconstruction]] entries
    std::vector<double> standardSteps;   // standard-scheme steps (units)
    std::vector<BenchAdaptive> adaptive; // adaptive configurations; the first is the paper's
    std::vector<Subdivision> subdivisions{Subdivision::Bisection};  // each adaptive one with each
    std::vector<double> autoTargets;     // scheme = "auto" at each of these target_rmse
};

/// [quality]: value and gradient error of reconstructions against the analytic Marschner-Lobb
/// function at random points.
struct BenchQuality {
    bool enabled = false;
    uint32_t points = 100000;
    uint32_t seed = 1;
    std::vector<double> supports{1.5, 2.0, 2.4, 3.0, 4.0};
    std::vector<Basis> bases{Basis::Constant, Basis::Linear, Basis::Quadratic};
    std::vector<Weight> weights{Weight::Wendland};
};

struct BenchFile {
    std::filesystem::path file;
    uint32_t size = 256;    // image width and height
    uint32_t repeats = 3;   // timed renders per configuration (the median is reported)
    uint32_t warmup = 1;    // untimed renders before them
    std::vector<BenchReconstruction> reconstructions;
    std::vector<BenchScene> scenes;
    BenchQuality quality;
};

/// Reads a benchmark file; `quick` applies its [quick] table (smaller images, fewer repeats,
/// shorter sweeps). Throws Error naming the file, line and key on any problem.
BenchFile loadBenchFile(const std::filesystem::path& path, bool quick);

}  // namespace vmls
