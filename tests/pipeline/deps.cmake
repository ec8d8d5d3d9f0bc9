set(TEST_DEPS bodyskel_datasets_gen)
