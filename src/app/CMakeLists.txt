# The vmls command: argument parsing and calls into the libraries, one file per subcommand.
add_executable(vmls main.cpp bench.cpp mesh_command.cpp study_command.cpp view_command.cpp)
target_compile_definitions(vmls PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(vmls PRIVATE vmls_scene vmls_view vmls_imgui_backends vmls_studies
                      vmls_warnings)
