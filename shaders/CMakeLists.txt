# GLSL compute shaders compiled to SPIR-V at build time (includes tracked by --depfile) and
# embedded in the binary as uint32_t arrays; nothing compiled is committed.
set(VMLS_SHADER_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${VMLS_SHADER_GEN}/shaders)

set(VMLS_SHADERS raycast_standard raycast_adaptive raycast_predicted mls_probe octree_probe hull_intervals)
set(VMLS_SHADER_HEADERS)
foreach(name IN LISTS VMLS_SHADERS)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${name}.comp)
  set(out ${VMLS_SHADER_GEN}/shaders/${name}_spv.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND Vulkan::glslangValidator -V --target-env vulkan1.2 -I${CMAKE_CURRENT_SOURCE_DIR}
            --depfile ${out}.d --vn ${name}_spv -o ${out} ${src}
    DEPENDS ${src}
    DEPFILE ${out}.d
    COMMENT "glslangValidator ${name}.comp"
    VERBATIM)
  list(APPEND VMLS_SHADER_HEADERS ${out})
endforeach()

add_library(vmls_shaders STATIC shader_registry.cpp ${VMLS_SHADER_HEADERS})
target_include_directories(vmls_shaders PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${VMLS_SHADER_GEN})
target_link_libraries(vmls_shaders PUBLIC glm::glm PRIVATE vmls_warnings)

# The layout headers alone (shaders/shared/*.h), for C++ code that mirrors the GPU.
add_library(vmls_layout INTERFACE)
target_include_directories(vmls_layout INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vmls_layout INTERFACE glm::glm)
