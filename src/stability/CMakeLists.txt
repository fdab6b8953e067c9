# The stability studies (docs/stability.md), shared by vmls bench and tests/stability.
add_library(vmls_stability STATIC study.cpp study_support.cpp study_degenerate.cpp
            study_far_from_origin.cpp study_lmax.cpp study_tables.cpp study_poor_cells.cpp
            study_anisotropy.cpp study_termination.cpp sweep.cpp)
target_link_libraries(vmls_stability PUBLIC vmls_prepared vmls_scene vmls_io PRIVATE vmls_warnings)
