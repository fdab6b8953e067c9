# The stability studies (docs/stability.md): tools that measure the product, run by
# `vmls bench bench/stability/NAME.toml` and by their tests in studies/tests.
add_library(vmls_studies STATIC study.cpp study_support.cpp study_degenerate.cpp
            study_far_from_origin.cpp study_lmax.cpp study_tables.cpp study_poor_cells.cpp
            study_anisotropy.cpp study_termination.cpp sweep.cpp)
target_link_libraries(vmls_studies PUBLIC vmls_scene vmls_io PRIVATE vmls_test_support vmls_warnings)
