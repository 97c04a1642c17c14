# The per-frame pipeline (System facade) and the method variants, incl. the OpenCV rgbd peers.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc rgbd)
tessera_add_library(tessera_slam DEPS tessera_map tessera_track tessera_motion tessera_segment tessera_core
  ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(tessera_slam SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
