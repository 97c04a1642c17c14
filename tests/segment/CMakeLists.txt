tessera_add_test(test_segment DEPS tessera_segment tessera_datasets nlohmann_json::nlohmann_json)
# The `tessera segment` end-to-end tests run the binary.
target_compile_definitions(test_segment PRIVATE TESSERA_CLI="$<TARGET_FILE:tessera>")
add_dependencies(test_segment tessera)
