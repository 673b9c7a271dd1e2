# cmake -DSPIRV=<file.spv> -DHEADER=<file.h> -DNAME=<c identifier> -P EmbedSpirv.cmake
#
# Writes the SPIR-V binary as a header holding `const uint32_t NAME[]`, as
# glslangValidator --vn does (SPIR-V words are little-endian in the file on
# every host vkisect builds for).
file(READ ${SPIRV} hex HEX)
string(LENGTH "${hex}" digits)
math(EXPR remainder "${digits} % 8")
if(digits EQUAL 0 OR NOT remainder EQUAL 0)
  message(FATAL_ERROR "${SPIRV}: not a whole number of 32-bit words (${digits} hex digits)")
endif()
string(SUBSTRING "${hex}" 0 8 magic)
if(NOT magic STREQUAL "03022307")
  message(FATAL_ERROR "${SPIRV}: not SPIR-V (first word ${magic})")
endif()
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1," words "${hex}")
# Eight words per line (CMake's regular expressions have no {n}).
string(REPEAT "0x[0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f]," 8 line)
string(REGEX REPLACE "(${line})" "\\1\n" words "${words}")
file(WRITE ${HEADER} "#pragma once\nconst uint32_t ${NAME}[] = {\n${words}\n};\n")
