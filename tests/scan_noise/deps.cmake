set(TEST_DEPS bodyskel_algo)
