set(TEST_DEPS bodyskel_algo bodyskel_io)
