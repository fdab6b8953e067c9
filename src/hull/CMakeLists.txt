# The boundary of irregular data: triangles, their BVH and its flat GPU encoding.
add_library(vmls_hull STATIC hull.cpp hull_bins.cpp)
target_link_libraries(vmls_hull PUBLIC vmls_base vmls_layout PRIVATE vmls_warnings)
# The watertight test relies on E(Q, P) being exactly -E(P, Q): no fused multiply-adds may be
# contracted into the edge functions (an -march with FMA would otherwise allow it).
target_compile_options(vmls_hull PRIVATE -ffp-contract=off)
