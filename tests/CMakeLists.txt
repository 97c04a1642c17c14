include(GoogleTest)
# Small helpers shared by the suites (data-folder lookup, temp dirs).
add_library(tessera_testing STATIC testing/test_data.cpp)
target_include_directories(tessera_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_testing PUBLIC GTest::gtest)
target_compile_definitions(tessera_testing PRIVATE TESSERA_SHARED_DATA_DIR="${TESSERA_SHARED_DATA_DIR}")
tessera_target_warnings(tessera_testing)

add_subdirectory(core)
add_subdirectory(datasets)
add_subdirectory(eval)
add_subdirectory(experiments)
add_subdirectory(synth)
add_subdirectory(render)
