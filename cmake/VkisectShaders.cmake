# vkisect_embed_shader(<target> SOURCE <file.comp> NAME <c identifier> [DEFINES <d>...])
#
# Compiles a compute shader with glslangValidator at build time and adds a
# generated header <NAME>.h (build tree only) holding the SPIR-V as
# `const uint32_t NAME[]` to <target>. Rebuilt when the source or any shared
# include in shaders/common changes.
set(VKISECT_SHADER_DIR ${CMAKE_CURRENT_LIST_DIR}/../shaders)
file(GLOB VKISECT_SHADER_COMMON CONFIGURE_DEPENDS ${VKISECT_SHADER_DIR}/common/*.glsl)

function(vkisect_embed_shader target)
  cmake_parse_arguments(ARG "" "SOURCE;NAME" "DEFINES" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/shaders)
  set(out ${out_dir}/${ARG_NAME}.h)
  set(defines)
  foreach(d IN LISTS ARG_DEFINES)
    list(APPEND defines -D${d})
  endforeach()
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND Vulkan::glslangValidator --quiet --target-env vulkan1.1 ${defines}
            --vn ${ARG_NAME} -o ${out} ${ARG_SOURCE}
    DEPENDS ${ARG_SOURCE} ${VKISECT_SHADER_COMMON}
    COMMENT "Compiling ${ARG_NAME} (${ARG_SOURCE})"
    VERBATIM)
  target_sources(${target} PRIVATE ${out})
  target_include_directories(${target} PRIVATE ${out_dir})
endfunction()
