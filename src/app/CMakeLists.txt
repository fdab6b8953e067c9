# The vmls command: one CLI11 parser (main.cpp, command_line.cpp) and one file per subcommand,
# each parsing its arguments and calling into the libraries.
add_executable(vmls main.cpp command_line.cpp render_command.cpp view_command.cpp
               compare_command.cpp info_command.cpp devices_command.cpp bench_command.cpp
               bench.cpp study_command.cpp mesh_command.cpp)
target_compile_definitions(vmls PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           VMLS_VERSION="${PROJECT_VERSION}")
target_link_libraries(vmls PRIVATE vmls_scene vmls_distributed vmls_view vmls_studies CLI11::CLI11 vmls_warnings)
