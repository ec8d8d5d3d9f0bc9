cmake_minimum_required(VERSION 3.25)
project(bodyskel VERSION 0.1.0 LANGUAGES C CXX)

# Release unless told otherwise: the engine is judged by its speed on dense scans.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BODYSKEL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BODYSKEL_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(BODYSKEL_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(OpenMesh REQUIRED)      # Debian's config: un-namespaced OpenMeshCore, no version file
find_package(OpenCL REQUIRED)
find_package(pugixml REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

add_compile_options(-Wall -Wextra)

# Each top-level folder is one static library (bodyskel_<folder>), so a stage can be
# built and tested on its own. Sources are globbed: adding a file needs no CMake edit.
function(bodyskel_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(srcs)
    add_library(bodyskel_${name} STATIC ${srcs})
    set(scope PUBLIC)
  else()  # header-only so far
    add_library(bodyskel_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(bodyskel_${name} ${scope} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(bodyskel_${name} ${scope} ${M_DEPS})
endfunction()

# OpenCL C sources are embedded in the library, so the executable needs no source tree.
file(GLOB BODYSKEL_KERNELS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernels/*.cl ${CMAKE_CURRENT_SOURCE_DIR}/kernels/*.h)
set(BODYSKEL_KERNEL_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/bodyskel_kernels.h)
add_custom_command(
  OUTPUT ${BODYSKEL_KERNEL_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUT=${BODYSKEL_KERNEL_HEADER} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/kernels
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_kernels.cmake
  DEPENDS ${BODYSKEL_KERNELS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_kernels.cmake
  COMMENT "Embedding OpenCL kernels")
add_custom_target(bodyskel_kernel_sources DEPENDS ${BODYSKEL_KERNEL_HEADER})

bodyskel_module(core DEPS Eigen3::Eigen TBB::tbb)
bodyskel_module(io DEPS bodyskel_core OpenMeshCore pugixml::pugixml TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json fmt::fmt)
bodyskel_module(host DEPS bodyskel_core OpenCL::OpenCL)
add_dependencies(bodyskel_host bodyskel_kernel_sources)
target_include_directories(bodyskel_host PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
# OpenCL 1.2 API (PoCL and most drivers); the C++ bindings throw cl::Error, which host/
# turns into BackendError. Public, so every includer of opencl.hpp sees the same setup.
target_compile_definitions(bodyskel_host PUBLIC CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_TARGET_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS)
# The TBB twin of the level-set kernels must round exactly like them: no FMA contraction.
set_source_files_properties(algo/level_sets.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
bodyskel_module(algo DEPS bodyskel_core bodyskel_host)
bodyskel_module(export DEPS bodyskel_core bodyskel_algo bodyskel_io pugixml::pugixml TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
bodyskel_module(datasets_gen DEPS bodyskel_core bodyskel_io)
bodyskel_module(pipeline DEPS bodyskel_algo bodyskel_io bodyskel_export nlohmann_json::nlohmann_json fmt::fmt)

add_executable(bodyskel cli/main.cpp)
file(GLOB BODYSKEL_CLI_EXTRA CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM BODYSKEL_CLI_EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
target_sources(bodyskel PRIVATE ${BODYSKEL_CLI_EXTRA})
target_link_libraries(bodyskel PRIVATE bodyskel_pipeline bodyskel_datasets_gen CLI11::CLI11 fmt::fmt)

if(BODYSKEL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BODYSKEL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(BODYSKEL_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
