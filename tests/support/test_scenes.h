// The Marschner-Lobb test view shared by the GPU render tests: a transfer function with a narrow
// peak at 0.5 (an isosurface-like spike) in a faint ramp, and an oblique camera.
#pragma once

#include "preint/transfer_function.h"
#include "base/camera.h"

namespace vmls::testing {

inline TransferFunction marschnerLobbTf() {
    return TransferFunction({{0.0, dvec3(0.1, 0.2, 0.9), 0.0},
                             {0.45, dvec3(0.2, 0.5, 1.0), 0.05},
                             {0.5, dvec3(1.0, 0.8, 0.3), 2.0},
                             {0.55, dvec3(0.2, 0.5, 1.0), 0.05},
                             {1.0, dvec3(0.9, 0.2, 0.1), 0.3}},
                            {0.0, 1.0});
}

inline CameraBasis marschnerLobbCamera(uint32_t width, uint32_t height) {
    CameraParams cam;
    cam.eye = dvec3(2.6, -3.9, 2.2);
    cam.target = dvec3(0.0);
    cam.fov = 32.0;
    cam.width = width;
    cam.height = height;
    return makeCameraBasis(cam);
}

}  // namespace vmls::testing
