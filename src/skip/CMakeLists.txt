# Empty-space skipping: conservative value ranges per macrocell and, per transfer function, which
# macrocells are transparent.
add_library(vmls_skip STATIC value_ranges.cpp)
target_link_libraries(vmls_skip PUBLIC vmls_preint vmls_base vmls_layout PRIVATE vmls_warnings)
