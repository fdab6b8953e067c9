# Preintegration: transfer function and the per-length (s_front, s_back) tables (Sec. 4.1, 5).
add_library(vmls_preint STATIC transfer_function.cpp preint_table.cpp)
target_link_libraries(vmls_preint PUBLIC vmls_base PRIVATE vmls_warnings)
