# Stage 6: the surfel map of the static background, its rendered predictions and the
# frame-to-model refinement of the camera pose (eq. 9).
tessera_add_library(tessera_map DEPS tessera_track tessera_core ${OpenCV_LIBS})
target_include_directories(tessera_map SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
