add_executable(bench_eval bench_eval.cpp)
target_link_libraries(bench_eval PRIVATE tessera_eval tessera_datasets benchmark::benchmark)
target_compile_definitions(bench_eval PRIVATE TESSERA_SHARED_DATA_DIR="${TESSERA_SHARED_DATA_DIR}")
tessera_target_warnings(bench_eval)

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE tessera_render benchmark::benchmark)
tessera_target_warnings(bench_render)

add_executable(bench_synth bench_synth.cpp)
target_link_libraries(bench_synth PRIVATE tessera_synth benchmark::benchmark)
tessera_target_warnings(bench_synth)
