// The counters of one ray-casting pass (shared/raycast_layout.h PassCounters): the rays still
// live, for the host's pass loop, and the MLS walks' visits (lib/mls_grid.glsl), for the stats.
#ifndef VMLS_COUNTERS_GLSL
#define VMLS_COUNTERS_GLSL

layout(std430, set = 0, binding = VMLS_BINDING_COUNTERS) buffer Counters { PassCounters counters; };

// Adds n to the 64-bit counter (low word, high word) at visits.xy (high = false) or .zw.
void countAdd64(bool second, uint n) {
    if (n == 0u) return;
    uint old = second ? atomicAdd(counters.visits.z, n) : atomicAdd(counters.visits.x, n);
    if (old + n < old) {  // the low word wrapped
        if (second) atomicAdd(counters.visits.w, 1u);
        else atomicAdd(counters.visits.y, 1u);
    }
}

// At the end of an invocation's pass: whether its ray is still live, and its walks' visits.
void countPass(bool done) {
    if (!done) atomicAdd(counters.rays.x, 1u);
    countAdd64(false, gCandidates);
    countAdd64(true, gNeighbours);
}

#endif
