tessera_add_library(tessera_datasets DEPS tessera_core tessera_eval ${OpenCV_LIBS})
target_include_directories(tessera_datasets SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
add_subdirectory(synth)
