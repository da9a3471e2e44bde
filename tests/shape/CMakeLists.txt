# test_shape: added with the first shape sources.
