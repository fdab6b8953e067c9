add_library(vmls_reference STATIC reconstruction.cpp field.cpp mls_reference.cpp standard_integrator.cpp adaptive_integrator.cpp
            integrator.cpp lighting.cpp
            reference_renderer.cpp)
target_link_libraries(vmls_reference PUBLIC vmls_core vmls_points vmls_volume vmls_preint vmls_io vmls_layout
                      PRIVATE vmls_warnings)
