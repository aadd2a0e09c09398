# tests/sweeper/: the sweeper's oracles (physics.md §4–5) and its CLI contract.
fx_test(test_sw_contact SOURCES test_contact.c LABEL physics)
