set(TEST_DEPS bodyskel_algo bodyskel_host bodyskel_io)
