# Synthetic bodies (datasets_gen) and mesh loading (io) for the export checks.
set(TEST_DEPS bodyskel_datasets_gen bodyskel_io)
