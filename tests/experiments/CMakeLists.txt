tessera_add_test(test_experiments DEPS tessera_experiments)
target_compile_definitions(test_experiments PRIVATE TESSERA_CLI="$<TARGET_FILE:tessera>")
add_dependencies(test_experiments tessera)
