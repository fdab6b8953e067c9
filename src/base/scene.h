// A whole rendering description, one struct per scene-file section (scenes/README.md documents
// every key); the scene-file reader and writer are io/scene_file.h.
#pragma once

#include <filesystem>

#include "base/camera.h"
#include "base/integration_params.h"
#include "base/lighting_params.h"
#include "base/reconstruction_params.h"
#include "base/transfer_params.h"
#include "base/volume_params.h"

namespace vmls {

/// `file` is the scene file it was read from (for messages; relative paths were resolved from it).
struct Scene {
    std::filesystem::path file;
    CameraParams camera;
    VolumeParams volume;
    ReconstructionParams reconstruction;
    TransferParams transfer;
    IntegrationParams integration;
    LightingParams lighting;
};

}  // namespace vmls
