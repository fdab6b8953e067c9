add_library(vmls_core STATIC file_bytes.cpp progress.cpp)
target_include_directories(vmls_core PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(vmls_core PUBLIC glm::glm Threads::Threads PRIVATE vmls_warnings)
