// What vmls view is asked to do: the scene and its overrides, the device, and a scripted session
// or a measurement instead of the interactive window.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gpu/vulkan_context.h"

namespace vmls {

/// The arguments of vmls view, as app/ fills them from the command line.
struct ViewOptions {
    std::filesystem::path scene;
    std::vector<std::string> overrides;  // TABLE.KEY=VALUE, applied in order
    GpuOptions gpu;
    std::optional<int> frames;  // a scripted session of this many full frames, then exit
    double orbitDeg = 0.0;      // the scripted session's orbit about the up axis, in total
    std::optional<std::filesystem::path> screenshot;  // the last frame's EXR (and PNG)
    std::optional<std::filesystem::path> windowShot;  // the window as shown, PNG
    std::optional<std::filesystem::path> saveScene;   // the scene with the last frame's camera
    bool panel = false;    // the scripted session shows the panel, every section open
    bool measure = false;  // prints frame rates and edit latency instead (frames: orbit frames)
};

}  // namespace vmls
