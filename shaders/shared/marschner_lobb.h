// The parameters of the Marschner-Lobb test function (Marschner and Lobb 1994, as the paper's
// Table 1 uses it): one definition for the CPU (src/volume/regular_grid.cpp) and the GPU's
// method = "analytic" (shaders/lib/reconstruct.glsl).
#ifndef VMLS_MARSCHNER_LOBB_H
#define VMLS_MARSCHNER_LOBB_H

#define VMLS_MARSCHNER_LOBB_FM 6.0      // f_M, the frequency of the radial term
#define VMLS_MARSCHNER_LOBB_ALPHA 0.25  // alpha, the weight of the radial term

#endif
