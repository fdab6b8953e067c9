// vmls compare: the differences of two EXR images (RMSE over premultiplied RGB, max abs error,
// alpha RMSE, the share of pixels over 1/255), and optionally |A - B| as a PNG.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/error.h"
#include "io/image_compare.h"
#include "io/image_io.h"

namespace fs = std::filesystem;

namespace vmls {
namespace {

struct CompareArgs {
    std::vector<std::string> inputs;
    std::optional<fs::path> diff;
    double gain = 10.0;
};

int runCompare(const CLI::App& app, const CompareArgs& args) {
    rejectUnknown(app);
    if (args.inputs.size() != 2) fail(withUsage("vmls compare needs two EXR images", app));
    Image a = readExr(args.inputs[0]);
    Image b = readExr(args.inputs[1]);
    ImageDiff d = compareImages(a, b);
    std::cout << "rmse " << d.rmse << "\nmax_abs " << d.maxAbs << "\nalpha_rmse " << d.alphaRmse
              << "\npixels_over_1/255 " << d.pixelsOver << " of " << d.pixels << " ("
              << 100.0 * d.fractionOver << "%)\n";
    if (args.diff) {
        writePng(*args.diff, differenceImage(a, b, args.gain));
        std::cout << "diff " << args.diff->string() << " (|A - B| x " << args.gain << ")\n";
    }
    return 0;
}

}  // namespace

Command addCompareCommand(CLI::App& vmls) {
    auto args = std::make_shared<CompareArgs>();
    CLI::App* app = vmls.add_subcommand("compare", "compares two EXR images");
    setUsage(*app, "vmls compare A.exr B.exr [--diff FILE.png] [--gain G]");
    app->footer(
        "RMSE over premultiplied RGB, max abs error and the share of pixels differing by more\n"
        "than 1/255; --diff writes |A - B| * G (default 10) as a PNG.");
    addInputs(*app, "A.exr B.exr", "the two images", args->inputs);
    addValue(*app, "--diff", "a PNG path", "FILE.png", "writes |A - B| * G as a PNG",
             [args](const std::string& v) { args->diff = v; });
    addValue(*app, "--gain", "a number", "G", "the gain of the difference image (default 10)",
             [args](const std::string& v) { args->gain = positiveNumber("--gain", v); });
    return {app, [app, args] { return runCompare(*app, *args); }};
}

}  // namespace vmls
