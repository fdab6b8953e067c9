// The shared options and checks of the vmls subcommands, and the usage lines in CLI11's help.
#include "app/command_line.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <utility>

namespace vmls {
namespace {

// "vmls render", "vmls mesh info": the command as the user types it.
std::string commandName(const CLI::App& app) {
    std::string name = app.get_name();
    for (const CLI::App* p = app.get_parent(); p != nullptr; p = p->get_parent())
        name = p->get_name() + " " + name;
    return name;
}

// The option `name` of the deepest parsed subcommand that has one.
const CLI::Option* parsedOption(const CLI::App& app, const std::string& name) {
    for (const CLI::App* sub : app.get_subcommands())
        if (const CLI::Option* o = parsedOption(*sub, name)) return o;
    return app.get_option_no_throw(name);
}

// CLI11's help, with the usage line of each command as vmls words it (which also says how many
// positional arguments it takes: the list of positionals gives only their names).
class UsageFormatter : public CLI::Formatter {
public:
    std::map<const CLI::App*, std::string> usage;

    std::string make_option_opts(const CLI::Option* opt) const override {
        return opt->get_positional() ? std::string() : CLI::Formatter::make_option_opts(opt);
    }

    std::string make_usage(const CLI::App* app, std::string name) const override {
        auto it = usage.find(app);
        if (it == usage.end()) return CLI::Formatter::make_usage(app, std::move(name));
        std::string lines = it->second;  // continuation lines indented under the first's text
        for (size_t i = lines.find('\n'); i != std::string::npos; i = lines.find('\n', i + 1))
            lines.insert(i + 1, "       ");
        return "Usage: " + lines + "\n";
    }
};

}  // namespace

void useUsageLines(CLI::App& vmls) { vmls.formatter(std::make_shared<UsageFormatter>()); }

void setUsage(CLI::App& app, const std::string& usage) {
    auto formatter = std::dynamic_pointer_cast<UsageFormatter>(app.get_formatter());
    if (!formatter) throw std::logic_error("setUsage needs useUsageLines on the vmls App");
    formatter->usage[&app] = usage;
}

CLI::Option* addValue(CLI::App& app, const std::string& names, const std::string& needs,
                      const std::string& metavar, const std::string& help,
                      std::function<void(const std::string&)> set) {
    CLI::Option* o = app.add_option_function<std::string>(names, std::move(set), help);
    // CLI11 names the type in its message for a missing value; describeParseError words it.
    o->type_name(needs);
    o->option_text(metavar);
    o->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    return o;
}

CLI::Option* addText(CLI::App& app, const std::string& names, const std::string& needs,
                     const std::string& metavar, const std::string& help, std::string& value) {
    return addValue(app, names, needs, metavar, help,
                    [&value](const std::string& v) { value = v; });
}

void addInputs(CLI::App& app, const std::string& name, const std::string& help,
               std::vector<std::string>& inputs) {
    app.add_option(name, inputs, help)->type_name("");
}

void addOverrides(CLI::App& app, std::vector<std::string>& overrides) {
    app.add_option("--set", overrides,
                   "overrides a scene key, e.g. --set integration.scheme=standard (repeatable)")
        ->type_name("TABLE.KEY=VALUE")
        ->option_text("TABLE.KEY=VALUE ...")
        ->allow_extra_args(false);
}

void addGpuOptions(CLI::App& app, GpuOptions& gpu) {
    addValue(app, "--device", "a device index", "N", "the device of 'vmls devices' to use",
             [&gpu](const std::string& v) {
                 char* end = nullptr;
                 long n = std::strtol(v.c_str(), &end, 10);
                 if (v.empty() || *end != '\0' || n < 0)
                     fail("--device needs a device index, got '", v, "'");
                 gpu.device = int(n);
             });
    app.add_flag("--validate", gpu.validation,
                 "enables the Vulkan validation layer and fails on any message (also "
                 "VMLS_VALIDATION=1)");
}

double positiveNumber(const std::string& option, const std::string& v, bool allowZero) {
    char* end = nullptr;
    double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x) || x < 0.0 || (!allowZero && x == 0.0))
        fail(option, " needs a ", allowZero ? "non-negative" : "positive", " number, got '", v,
             "'");
    return x;
}

std::string withUsage(const std::string& sentence, const CLI::App& app) {
    const std::string name = commandName(app);
    auto formatter = std::dynamic_pointer_cast<CLI::Formatter>(app.get_formatter());
    return cat(sentence, "\n", formatter ? formatter->make_usage(&app, name) : std::string(),
               "see '", name, " --help'");
}

void rejectUnknown(const CLI::App& app, const std::string& suffix) {
    const std::vector<std::string> unknown = app.remaining();
    for (const std::string& x : unknown)
        if (x.size() > 1 && x[0] == '-')
            fail(withUsage(cat("unknown option '", x, "'", suffix), app));
    if (!unknown.empty())
        fail(withUsage(cat(commandName(app), " takes no argument '", unknown.front(), "'"), app));
}

const std::string& oneInput(const CLI::App& app, const std::vector<std::string>& inputs,
                            const std::string& what) {
    if (inputs.size() != 1)
        fail(withUsage(cat(commandName(app), " needs exactly one ", what), app));
    return inputs.front();
}

std::string describeParseError(const CLI::App& top, const CLI::ParseError& e,
                               const std::string& lastArgument) {
    // A value is missing only at the end of the command line (CLI11 takes whatever follows an
    // option as its value), so the option is the last argument.
    if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr)
        if (const CLI::Option* o = parsedOption(top, lastArgument))
            return cat("option ", lastArgument, " needs ", o->get_type_name());
    return e.what();
}

}  // namespace vmls
