set(TEST_DEPS bodyskel_pipeline bodyskel_datasets_gen)
# The exit-code tests run the bodyskel executable.
add_dependencies(test_${module} bodyskel)
