// The vmls command line on CLI11: what a subcommand registers, the options several subcommands
// share, and the checks that give today's error sentences ("unknown option '--bogus'", "option
// --set needs TABLE.KEY=VALUE", "vmls view needs exactly one scene file").
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/error.h"
#include "gpu/vulkan_context.h"

namespace vmls {

/// A subcommand: its parser, and what runs it once the whole command line is parsed (returns the
/// exit code; throws Error on bad input).
struct Command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};

/// Installs on the vmls App, before any subcommand is added (they inherit it), the help
/// formatter that prints the usage lines of setUsage.
void useUsageLines(CLI::App& vmls);
/// The usage line of `app`'s help, e.g. "vmls info SCENE [--set TABLE.KEY=VALUE ...]" (CLI11's
/// own lists only [OPTIONS] and the positionals).
void setUsage(CLI::App& app, const std::string& usage);

/// Adds an option that takes one value (given again, the last one counts) and hands it, as
/// typed, to `set` while the command line is parsed; `set` throws Error for a bad value.
/// `needs` completes "option NAME needs ..." when the value is missing; `metavar` names the
/// value in the help.
CLI::Option* addValue(CLI::App& app, const std::string& names, const std::string& needs,
                      const std::string& metavar, const std::string& help,
                      std::function<void(const std::string&)> set);
/// addValue for a value taken as it is.
CLI::Option* addText(CLI::App& app, const std::string& names, const std::string& needs,
                     const std::string& metavar, const std::string& help, std::string& value);

/// The positional arguments (scene, images, mesh files), any number: each command checks its
/// count with its own sentence.
void addInputs(CLI::App& app, const std::string& name, const std::string& help,
               std::vector<std::string>& inputs);
/// --set TABLE.KEY=VALUE, repeatable: scene keys overridden in the order given.
void addOverrides(CLI::App& app, std::vector<std::string>& overrides);
/// --device N and --validate.
void addGpuOptions(CLI::App& app, GpuOptions& gpu);

/// A number in `v` for `option`: finite, and > 0 (>= 0 with allowZero); else Error "OPTION needs
/// a positive number, got 'V'".
double positiveNumber(const std::string& option, const std::string& v, bool allowZero = false);

/// The message of a usage error: the sentence, then the usage line of `app` and where its
/// options are listed.
std::string withUsage(const std::string& sentence, const CLI::App& app);
/// Throws Error for the first argument `app` did not recognise: "unknown option 'X'" + suffix
/// for an option, "vmls COMMAND takes no argument 'X'" for a word; then the usage of `app`.
void rejectUnknown(const CLI::App& app, const std::string& suffix = "");
/// The one argument of `inputs`, else Error "vmls COMMAND needs exactly one WHAT" and the usage.
const std::string& oneInput(const CLI::App& app, const std::vector<std::string>& inputs,
                            const std::string& what);

/// The sentence for a CLI11 parse error of `top`, as vmls's own checks word it (a missing value:
/// "option --set needs TABLE.KEY=VALUE"). `lastArgument` is the command line's last argument.
std::string describeParseError(const CLI::App& top, const CLI::ParseError& e,
                               const std::string& lastArgument);

}  // namespace vmls
