// The subcommands of vmls, one file each: each registers its parser on the vmls App and returns
// what runs it.
#pragma once

#include "app/command_line.h"

namespace vmls {

/// vmls render SCENE: renders to OUT.exr, OUT.png and OUT.json (render_command.cpp).
Command addRenderCommand(CLI::App& vmls);
/// vmls view SCENE: the interactive window, and its scripted sessions (view_command.cpp).
Command addViewCommand(CLI::App& vmls);
/// vmls compare A.exr B.exr: image differences (compare_command.cpp).
Command addCompareCommand(CLI::App& vmls);
/// vmls info SCENE: what a scene resolves to (info_command.cpp).
Command addInfoCommand(CLI::App& vmls);
/// vmls devices: the Vulkan devices and why any is rejected (devices_command.cpp).
Command addDevicesCommand(CLI::App& vmls);
/// vmls bench [FILE]: a benchmark or a stability study (bench_command.cpp).
Command addBenchCommand(CLI::App& vmls);
/// vmls mesh box|surface|torus|info|convert: tet meshes with TetGen (mesh_command.cpp).
Command addMeshCommand(CLI::App& vmls);

}  // namespace vmls
