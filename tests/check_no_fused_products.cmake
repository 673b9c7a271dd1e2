# cmake -DSPIRV_DIS=<spirv-dis> -DSHADER_DIR=<dir of the kernels' .spv> -P check_no_fused_products.cmake
#
# The kernels' results must equal the C++ reference, which compiles the same
# formulas with -ffp-contract=off; spirv-opt (and a driver) may fuse an
# unmarked a * b + c into an Fma, which rounds once where the reference
# rounds twice. Fails if any kernel holds an Fma whose factors are both
# computed values: an Fma by a named constant (the boxes' padding, by powers
# of two: exact products) rounds as the reference does.
file(GLOB spirv_files ${SHADER_DIR}/*.spv)
list(LENGTH spirv_files count)
if(count LESS 40)
  message(FATAL_ERROR "${SHADER_DIR}: ${count} .spv files, expected every kernel's (build first)")
endif()
set(failures 0)
foreach(f IN LISTS spirv_files)
  execute_process(COMMAND ${SPIRV_DIS} ${f} OUTPUT_VARIABLE text RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${SPIRV_DIS} ${f} failed (${status})")
  endif()
  string(REGEX MATCHALL "OpExtInst %[a-z0-9_]+ %[0-9]+ Fma %[A-Za-z0-9_]+ %[A-Za-z0-9_]+" fmas "${text}")
  foreach(fma IN LISTS fmas)
    string(REGEX REPLACE ".* Fma (%[A-Za-z0-9_]+) (%[A-Za-z0-9_]+)$" "\\1;\\2" factors "${fma}")
    list(GET factors 0 x)
    list(GET factors 1 y)
    if(NOT x MATCHES "^%(float|double)_" AND NOT y MATCHES "^%(float|double)_")
      get_filename_component(name ${f} NAME)
      message(SEND_ERROR "${name}: a fused product of computed values: ${fma} (mark the expression `precise`)")
      math(EXPR failures "${failures} + 1")
    endif()
  endforeach()
endforeach()
if(failures GREATER 0)
  message(FATAL_ERROR "${failures} fused products")
endif()
message(STATUS "${count} kernels, no fused product of computed values")
