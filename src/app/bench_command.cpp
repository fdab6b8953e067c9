// vmls bench: the arguments of a benchmark run (bench.cpp) or, for a stability sweep file, of its
// study (study_command.cpp).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/bench.h"
#include "app/commands.h"
#include "core/error.h"
#include "io/study_file.h"

namespace fs = std::filesystem;

namespace vmls {
namespace {

constexpr const char* kHelp =
    "Renders every configuration of BENCH.toml (default bench/table1.toml) on the GPU: median\n"
    "GPU time, evaluations, RMSE against each reconstruction's ground truth and the analytic\n"
    "truth; writes DIR/bench.csv, table1.md, quality.csv/.md and charts (default DIR out/bench).\n"
    "--quick runs the file's [quick] sweep. A stability sweep file (bench/stability/*.toml, with\n"
    "a [study] table) runs that study instead: DIR/STUDY.csv, STUDY.md (its findings) and\n"
    "charts (default DIR out/stability).";

struct BenchArgs {
    std::vector<std::string> inputs;
    std::optional<fs::path> output;
    bool noCharts = false;
    BenchOptions options;
};

int runBenchCommand(const CLI::App& app, BenchArgs args) {
    rejectUnknown(app);
    if (args.inputs.size() > 1)
        fail(withUsage("vmls bench takes at most one benchmark file", app));
    BenchOptions& options = args.options;
    options.charts = !args.noCharts;
    options.file = args.inputs.empty() ? fs::path("bench/table1.toml") : fs::path(args.inputs[0]);
    if (isStudyFile(options.file)) {
        options.out = args.output ? *args.output : fs::path("out/stability");
        return runStudy(options);
    }
    options.out = args.output ? *args.output : fs::path("out/bench");
    return runBench(options);
}

}  // namespace

Command addBenchCommand(CLI::App& vmls) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* app = vmls.add_subcommand("bench", "charts speed against accuracy, or runs a study");
    setUsage(*app,
             "vmls bench [BENCH.toml] [--quick] [-o DIR] [--no-charts] [--device N] [--validate]");
    app->footer(kHelp);
    addInputs(*app, "BENCH.toml", "the benchmark or sweep file (default bench/table1.toml)",
              args->inputs);
    app->add_flag("--quick", args->options.quick, "runs the file's [quick] sweep");
    addValue(*app, "-o,--output", "an output path", "DIR",
             "the results folder (default out/bench, or out/stability for a study)",
             [args](const std::string& v) { args->output = v; });
    app->add_flag("--no-charts", args->noCharts, "does not draw the charts");
    addGpuOptions(*app, args->options.gpu);
    return {app, [app, args] { return runBenchCommand(*app, *args); }};
}

}  // namespace vmls
