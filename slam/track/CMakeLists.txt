# Stage 5: joint camera tracking and static/dynamic segmentation (eq. 4-8).
tessera_add_library(tessera_track DEPS tessera_segment ${OpenCV_LIBS} yaml-cpp
  nlohmann_json::nlohmann_json)
target_include_directories(tessera_track SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
