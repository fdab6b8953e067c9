# The CPU reference in double precision: MLS, the reference reconstructions (tet_linear among
# them), the integrators and the renderer; the oracle of every GPU test.
add_library(vmls_reference STATIC reconstruction.cpp field.cpp mls_reference.cpp tet_linear.cpp
            standard_integrator.cpp adaptive_integrator.cpp predicted_integrator.cpp integrator.cpp lighting.cpp
            reference_renderer.cpp)
target_link_libraries(vmls_reference PUBLIC vmls_volume vmls_points vmls_mesh vmls_preint
                      vmls_skip vmls_layout PRIVATE vmls_warnings)
