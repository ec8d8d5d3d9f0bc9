# The gen subcommand is tested in-process: its source is compiled into the test.
target_sources(test_datasets_gen PRIVATE ${CMAKE_SOURCE_DIR}/cli/gen.cpp)
set(TEST_DEPS CLI11::CLI11 fmt::fmt)
