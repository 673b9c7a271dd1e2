# vkisect_embed_shader(<target> SOURCE <file.comp> NAME <c identifier> [DEFINES <d>...] [NO_OPTIMIZE])
#
# Compiles a shader with glslangValidator at build time, optimizes its
# SPIR-V with spirv-opt (VKISECT_OPTIMIZE_SPIRV, below; NO_OPTIMIZE keeps
# glslang's), validates the result with spirv-val, and adds a generated
# header <NAME>.h (build tree only) holding the SPIR-V as
# `const uint32_t NAME[]` to <target> (cmake/EmbedSpirv.cmake). Rebuilt when
# the source, any shared include in shaders/common, or the optimizer's
# settings change.
set(VKISECT_SHADER_DIR ${CMAKE_CURRENT_LIST_DIR}/../shaders)
file(GLOB VKISECT_SHADER_COMMON CONFIGURE_DEPENDS ${VKISECT_SHADER_DIR}/common/*.glsl)

# Why optimize: glslang emits every local variable as memory and every
# function as a call, and Mesa 22.3's lavapipe inlines, promotes and
# simplifies all of it in vkCreateComputePipelines, in every process (its
# disk cache keeps only llvmpipe's compiled code). The 3D kernels' pipelines
# took 180 to 650 ms each in a fresh process; done once here by spirv-opt,
# that work leaves lavapipe 3.7 to 29 times less (BENCHMARKS.md, "Pipeline
# creation"). The passes are spirv-opt's -O (SPIRV-Tools 2023.1) without
# --loop-unroll: unrolling the [[unroll]] loops here multiplied the 2D count
# kernel's code by 20 and made its pipeline slower; the drivers unroll them
# as before. spirv-opt may fuse an unmarked a * b + c into an Fma, as a
# driver may: whatever the C++ reference must match bit for bit is
# `precise` in the shaders.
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
get_target_property(_vkisect_glslang Vulkan::glslangValidator IMPORTED_LOCATION)
get_filename_component(_vkisect_glslang_dir "${_vkisect_glslang}" DIRECTORY)
set(_vkisect_spirv_hints "${_vkisect_glslang_dir}" "$ENV{VULKAN_SDK}/bin")
find_program(VKISECT_SPIRV_VAL spirv-val HINTS ${_vkisect_spirv_hints})
if(NOT VKISECT_SPIRV_VAL)
  message(FATAL_ERROR "spirv-val not found: install SPIRV-Tools (Debian: spirv-tools) or set VKISECT_SPIRV_VAL")
endif()
if(VKISECT_OPTIMIZE_SPIRV)
  find_program(VKISECT_SPIRV_OPT spirv-opt HINTS ${_vkisect_spirv_hints})
  if(NOT VKISECT_SPIRV_OPT)
    message(FATAL_ERROR "spirv-opt not found: install SPIRV-Tools (Debian: spirv-tools), set VKISECT_SPIRV_OPT, "
                        "or configure with -DVKISECT_OPTIMIZE_SPIRV=OFF (slower pipeline creation on lavapipe)")
  endif()
endif()
# The optimizer's settings, in a file every shader depends on: changing them
# rebuilds the kernels (the Makefile generator does not rerun a custom
# command whose command line alone changed).
set(VKISECT_SPIRV_SETTINGS ${CMAKE_BINARY_DIR}/vkisect_spirv_settings.txt)
file(CONFIGURE OUTPUT ${VKISECT_SPIRV_SETTINGS}
     CONTENT "optimize=${VKISECT_OPTIMIZE_SPIRV}\nspirv-opt=${VKISECT_SPIRV_OPT}\npasses=${VKISECT_SPIRV_OPT_PASSES}\n")

function(vkisect_embed_shader target)
  cmake_parse_arguments(ARG "NO_OPTIMIZE" "SOURCE;NAME" "DEFINES" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/shaders)
  set(out ${out_dir}/${ARG_NAME}.h)
  set(spv ${out_dir}/${ARG_NAME}.spv)
  set(defines)
  foreach(d IN LISTS ARG_DEFINES)
    list(APPEND defines -D${d})
  endforeach()
  set(optimize)
  if(VKISECT_OPTIMIZE_SPIRV AND NOT ARG_NO_OPTIMIZE)
    set(optimize COMMAND ${VKISECT_SPIRV_OPT} ${VKISECT_SPIRV_OPT_PASSES} --target-env=vulkan1.1 ${spv} -o ${spv})
  endif()
  add_custom_command(
    OUTPUT ${out}
    BYPRODUCTS ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND Vulkan::glslangValidator --quiet --target-env vulkan1.1 ${defines} -o ${spv} ${ARG_SOURCE}
    ${optimize}
    COMMAND ${VKISECT_SPIRV_VAL} --target-env vulkan1.1 ${spv}
    COMMAND ${CMAKE_COMMAND} -DSPIRV=${spv} -DHEADER=${out} -DNAME=${ARG_NAME}
            -P ${VKISECT_SHADER_DIR}/../cmake/EmbedSpirv.cmake
    DEPENDS ${ARG_SOURCE} ${VKISECT_SHADER_COMMON} ${VKISECT_SHADER_DIR}/../cmake/EmbedSpirv.cmake
            ${VKISECT_SPIRV_SETTINGS}
    COMMENT "Compiling ${ARG_NAME} (${ARG_SOURCE})"
    VERBATIM)
  target_sources(${target} PRIVATE ${out})
  target_include_directories(${target} PRIVATE ${out_dir})
endfunction()
