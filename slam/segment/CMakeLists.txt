# Stage 1: planes (PEAC-style agglomerative clustering), super-pixels, region graphs.
tessera_add_library(tessera_segment DEPS tessera_core opencv_core opencv_imgproc fmt::fmt
  nlohmann_json::nlohmann_json)
target_include_directories(tessera_segment SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
