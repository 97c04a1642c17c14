tessera_add_test(test_core DEPS tessera_core)
