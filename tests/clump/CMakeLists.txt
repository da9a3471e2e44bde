# test_clump: added with the first clump sources.
