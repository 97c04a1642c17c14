tessera_add_test(test_synth DEPS tessera_synth)
