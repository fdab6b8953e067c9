// The vmls command: one CLI11 parser with a subcommand per file of src/app. main parses, runs the
// chosen subcommand and reports; every error is caught here and printed as one sentence with a
// non-zero exit.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/error.h"
#include "distributed/mpi_session.h"

using namespace vmls;

namespace {

constexpr const char* kDescription =
    "vmls: Volume MLS ray casting (Ledergerber et al. 2008) with Vulkan compute shaders.";
constexpr const char* kFooter =
    "'vmls COMMAND --help' prints a command's usage. --device N picks a device from 'vmls "
    "devices'; --validate enables the Vulkan validation layer and fails on any message (also "
    "VMLS_VALIDATION=1).";

// The parsed command line run: the chosen subcommand, or why there is none.
int runParsed(const CLI::App& app, const std::vector<Command>& commands) {
    const std::vector<std::string> unknown = app.remaining();
    for (const Command& c : commands) {
        if (!c.app->parsed()) continue;
        // What CLI11 handed back to vmls itself (arguments after "--") is the command's too.
        if (!unknown.empty())
            fail(withUsage(cat("unexpected argument '", unknown.front(), "'"), *c.app));
        return c.run();
    }
    if (unknown.empty()) fail(withUsage("no command given", app));
    if (unknown.front() == "help") {
        std::cout << app.help();
        return 0;
    }
    const std::string& first = unknown.front();
    const bool option = first.size() > 1 && first[0] == '-';
    fail(withUsage(cat("unknown ", option ? "option" : "command", " '", first, "'"), app));
}

// One sentence on stderr; under mpirun with several ranks, this rank's number first, and every
// rank stops (a rank left waiting in a collective would hang the launch).
int report(const std::string& sentence) {
    const MpiSession& mpi = MpiSession::current();
    std::cerr << "vmls: error: " << mpi.prefix() << sentence << std::endl;
    mpi.abort(1);
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    std::unique_ptr<MpiSession> mpi;  // under mpirun: MPI from here to the end of main
    try {
        mpi = std::make_unique<MpiSession>(argc, argv);
    } catch (const Error& e) {
        return report(e.what());
    }
    CLI::App app(kDescription, "vmls");
    useUsageLines(app);
    app.set_version_flag("--version", "vmls " VMLS_VERSION, "prints the version and exits");
    // Unknown arguments are kept, for the commands to name them in their own sentences.
    app.allow_extras();
    app.require_subcommand(0, 1);
    const std::vector<Command> commands = {
        addRenderCommand(app), addViewCommand(app),    addCompareCommand(app), addInfoCommand(app),
        addDevicesCommand(app), addBenchCommand(app), addMeshCommand(app)};
    setUsage(app, "vmls COMMAND [OPTIONS] ... (render, view, compare, info, devices, bench, mesh)");
    app.footer(kFooter);
    try {
        try {
            app.parse(argc, argv);
        } catch (const CLI::Success& e) {
            return app.exit(e);  // --help, --version: printed on stdout, exit 0
        } catch (const CLI::ParseError& e) {
            throw Error(describeParseError(app, e, argc > 1 ? argv[argc - 1] : ""));
        }
        return runParsed(app, commands);
    } catch (const Error& e) {
        return report(e.what());
    } catch (const vk::SystemError& e) {
        return report(cat("Vulkan call failed: ", e.what()));
    } catch (const std::exception& e) {
        return report(e.what());
    }
}
