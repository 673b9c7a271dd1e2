# vkisect_embed_shader(<target> SOURCE <file.comp> NAME <c identifier> [DEFINES <d>...] [NO_OPTIMIZE])
#
# Compiles a compute shader with glslangValidator at build time, optimizes
# its SPIR-V with spirv-opt (VKISECT_OPTIMIZE_SPIRV, below; NO_OPTIMIZE
# keeps glslang's output), and adds a generated header <NAME>.h (build tree
# only) holding the SPIR-V as `const uint32_t NAME[]` to <target>. Rebuilt
# when the source or any shared include in shaders/common changes.
set(VKISECT_SHADER_DIR ${CMAKE_CURRENT_LIST_DIR}/../shaders)
file(GLOB VKISECT_SHADER_COMMON CONFIGURE_DEPENDS ${VKISECT_SHADER_DIR}/common/*.glsl)

# Why optimize: glslang emits every local variable as memory and every
# function call uncalled-in, and Mesa 22.3's lavapipe inlines, promotes and
# simplifies all of it in vkCreateComputePipelines, in every process (its
# disk cache keeps only llvmpipe's compiled code). On the large 3D kernels
# that took 85 to 400 ms per pipeline; the same work done once here by
# spirv-opt leaves lavapipe 5 to 15 times less (BENCHMARKS.md, "Pipeline
# creation"). The passes are spirv-opt's -O (SPIRV-Tools 2023.1) without
# --loop-unroll: unrolling the [[unroll]] loops here multiplied the 2D
# kernels' code by up to 20 and made their pipelines slower; the drivers
# unroll them as before.
option(VKISECT_OPTIMIZE_SPIRV "Optimize the kernels' SPIR-V with spirv-opt at build time" ON)
set(VKISECT_SPIRV_OPT_PASSES
  --wrap-opkill --eliminate-dead-branches --merge-return --inline-entry-points-exhaustive
  --eliminate-dead-functions --eliminate-dead-code-aggressive --private-to-local
  --eliminate-local-single-block --eliminate-local-single-store --eliminate-dead-code-aggressive
  --scalar-replacement=100 --convert-local-access-chains --eliminate-local-single-block
  --eliminate-local-single-store --eliminate-dead-code-aggressive --ssa-rewrite
  --eliminate-dead-code-aggressive --ccp --eliminate-dead-code-aggressive --eliminate-dead-branches
  --redundancy-elimination --combine-access-chains --simplify-instructions --scalar-replacement=100
  --convert-local-access-chains --eliminate-local-single-block --eliminate-local-single-store
  --eliminate-dead-code-aggressive --ssa-rewrite --eliminate-dead-code-aggressive --vector-dce
  --eliminate-dead-inserts --eliminate-dead-branches --simplify-instructions --if-conversion
  --copy-propagate-arrays --reduce-load-size --eliminate-dead-code-aggressive --merge-blocks
  --redundancy-elimination --eliminate-dead-branches --merge-blocks --simplify-instructions)
if(VKISECT_OPTIMIZE_SPIRV)
  find_program(VKISECT_SPIRV_OPT spirv-opt REQUIRED)
endif()

function(vkisect_embed_shader target)
  cmake_parse_arguments(ARG "NO_OPTIMIZE" "SOURCE;NAME" "DEFINES" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/shaders)
  set(out ${out_dir}/${ARG_NAME}.h)
  set(defines)
  foreach(d IN LISTS ARG_DEFINES)
    list(APPEND defines -D${d})
  endforeach()
  if(VKISECT_OPTIMIZE_SPIRV AND NOT ARG_NO_OPTIMIZE)
    set(spv ${out_dir}/${ARG_NAME}.spv)
    add_custom_command(
      OUTPUT ${out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
      COMMAND Vulkan::glslangValidator --quiet --target-env vulkan1.1 ${defines} -o ${spv} ${ARG_SOURCE}
      COMMAND ${VKISECT_SPIRV_OPT} ${VKISECT_SPIRV_OPT_PASSES} --target-env=vulkan1.1 ${spv} -o ${spv}
      COMMAND ${CMAKE_COMMAND} -DSPIRV=${spv} -DHEADER=${out} -DNAME=${ARG_NAME}
              -P ${VKISECT_SHADER_DIR}/../cmake/EmbedSpirv.cmake
      DEPENDS ${ARG_SOURCE} ${VKISECT_SHADER_COMMON} ${VKISECT_SHADER_DIR}/../cmake/EmbedSpirv.cmake
      COMMENT "Compiling and optimizing ${ARG_NAME} (${ARG_SOURCE})"
      VERBATIM)
  else()
    add_custom_command(
      OUTPUT ${out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
      COMMAND Vulkan::glslangValidator --quiet --target-env vulkan1.1 ${defines}
              --vn ${ARG_NAME} -o ${out} ${ARG_SOURCE}
      DEPENDS ${ARG_SOURCE} ${VKISECT_SHADER_COMMON}
      COMMENT "Compiling ${ARG_NAME} (${ARG_SOURCE})"
      VERBATIM)
  endif()
  target_sources(${target} PRIVATE ${out})
  target_include_directories(${target} PRIVATE ${out_dir})
endfunction()
