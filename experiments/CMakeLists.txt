file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER _srcs EXCLUDE REGEX ".*/main\\.cpp$")
add_library(tessera_experiments STATIC ${_srcs})
target_include_directories(tessera_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_experiments PUBLIC tessera_eval tessera_datasets tessera_synth tessera_slam tessera_segment tessera_core
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
tessera_target_warnings(tessera_experiments)

add_executable(tessera main.cpp)
target_link_libraries(tessera PRIVATE tessera_experiments)
tessera_target_warnings(tessera)
