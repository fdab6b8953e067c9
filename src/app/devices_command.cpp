// vmls devices: the Vulkan devices, and why any is rejected.
#include <iostream>

#include "app/commands.h"
#include "gpu/vulkan_context.h"

namespace vmls {
namespace {

int runDevices(const CLI::App& app) {
    rejectUnknown(app);
    auto devices = GpuContext::enumerateDevices();
    if (devices.empty()) {
        std::cout << "no Vulkan devices (install mesa-vulkan-drivers for lavapipe)\n";
        return 1;
    }
    for (const auto& d : devices) {
        std::cout << d.index << ": " << d.name << " (" << d.type << ", Vulkan " << d.apiVersion
                  << ")";
        if (d.suitable)
            std::cout << " - usable\n";
        else
            std::cout << " - rejected: " << d.reason << "\n";
    }
    return 0;
}

}  // namespace

Command addDevicesCommand(CLI::App& vmls) {
    CLI::App* app = vmls.add_subcommand("devices", "lists the Vulkan devices");
    setUsage(*app, "vmls devices");
    app->footer("Lists the Vulkan devices and why any is rejected; --device N of the other "
                "commands picks one.");
    return {app, [app] { return runDevices(*app); }};
}

}  // namespace vmls
