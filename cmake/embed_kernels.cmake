# Writes every kernels/*.h and kernels/*.cl into one C++ header as raw string literals,
# headers first, so the host can build the OpenCL program without reading the source tree.
file(GLOB headers ${DIR}/*.h)
file(GLOB sources ${DIR}/*.cl)
set(text "// Generated from kernels/ by cmake/embed_kernels.cmake. Do not edit.\n#pragma once\nnamespace bodyskel::kernels {\ninline constexpr const char* kProgramSource =\n")
foreach(f IN LISTS headers sources)
  file(READ ${f} body)
  get_filename_component(name ${f} NAME)
  string(APPEND text "R\"BODYSKEL_CL(\n// ---- ${name}\n${body})BODYSKEL_CL\"\n")
endforeach()
string(APPEND text ";\n}\n")
file(WRITE ${OUT}.tmp "${text}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
