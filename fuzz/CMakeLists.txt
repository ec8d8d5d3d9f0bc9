# libFuzzer targets for every mesh parser (configure with clang and -DBODYSKEL_BUILD_FUZZ=ON;
# see README.md). The io and core libraries are instrumented too, with AddressSanitizer
# and UBSan, so a bad read anywhere in a parser is reported.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BODYSKEL_BUILD_FUZZ needs clang for libFuzzer: configure with CC=clang CXX=clang++")
endif()

set(BODYSKEL_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(bodyskel_core PRIVATE -fsanitize=fuzzer-no-link ${BODYSKEL_SANITIZERS})
target_compile_options(bodyskel_io PRIVATE -fsanitize=fuzzer-no-link ${BODYSKEL_SANITIZERS})

file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src IN LISTS fuzz_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${BODYSKEL_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${BODYSKEL_SANITIZERS})
  target_link_libraries(${name} PRIVATE bodyskel_io)
endforeach()
