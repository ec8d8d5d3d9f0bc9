find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module folder (tests/<module>/*.cpp -> test_<module>), so a
# module's tests build and run without the others.
set(BODYSKEL_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared CACHE PATH "shared/ folder with the real datasets and score.py")
file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS test_dirs)
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(module ${dir} NAME)
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT srcs)
    continue()
  endif()
  add_executable(test_${module} ${srcs})
  # tests/<module>/deps.cmake may set TEST_DEPS (other modules the tests need, e.g.
  # bodyskel_datasets_gen for synthetic bodies); by default only the module itself.
  set(TEST_DEPS "")
  if(EXISTS ${dir}/deps.cmake)
    include(${dir}/deps.cmake)
  endif()
  set(own "")
  if(TARGET bodyskel_${module})
    set(own bodyskel_${module})
  endif()
  target_link_libraries(test_${module} PRIVATE ${own} ${TEST_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE
    BODYSKEL_SHARED_DIR="${BODYSKEL_SHARED_DIR}"
    BODYSKEL_BINARY_DIR="${CMAKE_BINARY_DIR}"
    BODYSKEL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # Forking after OpenCL is touched hangs the child under PoCL: death tests must re-exec.
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 120
    EXTRA_ARGS --gtest_death_test_style=threadsafe
    PROPERTIES ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache")
endforeach()
