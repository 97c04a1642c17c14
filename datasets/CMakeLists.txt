tessera_add_library(tessera_datasets DEPS tessera_core ${OpenCV_LIBS})
target_include_directories(tessera_datasets SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
