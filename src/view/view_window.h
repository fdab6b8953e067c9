// vmls view: a GLFW window showing the GPU rendering of a scene, orbited, panned and zoomed with
// the mouse; reduced resolution while the view moves, full resolution once it rests.
#pragma once

#include "view/view_options.h"

namespace vmls {

/// Opens the window on options.scene and runs the interactive loop until it is closed, or the
/// scripted session or the measurement that `options` asks for. Returns the exit code; throws
/// Error on bad input, on a missing display, on a device that cannot present, and when the
/// Vulkan validation layer reported anything.
int runView(ViewOptions options);

}  // namespace vmls
