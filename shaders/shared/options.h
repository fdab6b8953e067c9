// The numeric values of the scene's options as the GPU sees them (specialization constants): one
// definition for the C++ enums of src/base/options.h and the comparisons in the shaders, which
// name these constants instead of numbers.
#ifndef VMLS_OPTIONS_H
#define VMLS_OPTIONS_H

// [reconstruction] basis (VMLS_SC_BASIS): the polynomial basis of MLS (Sec. 3.1.1).
#define VMLS_BASIS_CONSTANT 0
#define VMLS_BASIS_LINEAR 1
#define VMLS_BASIS_QUADRATIC 2

// [reconstruction] weight (VMLS_SC_WEIGHT): (1-x^2)^4 (Eq. 6) or interpolating (Eq. 8).
#define VMLS_WEIGHT_WENDLAND 0
#define VMLS_WEIGHT_INTERPOLATING 1

// [reconstruction] method (VMLS_SC_METHOD).
#define VMLS_METHOD_MLS 0
#define VMLS_METHOD_TRILINEAR 1
#define VMLS_METHOD_BSPLINE 2
#define VMLS_METHOD_ANALYTIC 3    // the Marschner-Lobb function itself
#define VMLS_METHOD_TET_LINEAR 4  // points = vertices, octree over the tets

// [reconstruction] gradient (VMLS_SC_GRADIENT): of the local fit (Eq. 10) or of f (Eq. 9).
#define VMLS_GRADIENT_APPROXIMATE 0
#define VMLS_GRADIENT_ANALYTIC 1

// How MLS finds its neighbours (VMLS_SC_NEIGHBOURS): a regular grid's index window, or scattered
// samples through the redundant octree ([reconstruction] neighbour_search for a grid's samples).
#define VMLS_NEIGHBOURS_GRID 0
#define VMLS_NEIGHBOURS_OCTREE 1

// [reconstruction] support_shape (VMLS_SC_SUPPORT): balls (radii) or ellipsoids (metrics, Eq. 7).
#define VMLS_SUPPORT_BALL 0
#define VMLS_SUPPORT_ELLIPSOID 1

// Where rays integrate (VMLS_SC_DOMAIN): the box, or the spans of RaySpans (a hull's inside).
#define VMLS_DOMAIN_BOX 0
#define VMLS_DOMAIN_SPANS 1

// Shading (VMLS_SC_LIGHTING): unshaded, or preintegrated Blinn-Phong over weighted tables.
#define VMLS_LIGHTING_OFF 0
#define VMLS_LIGHTING_ON 1

#endif
