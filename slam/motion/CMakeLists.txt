# Stage 2-4: features per plane, plane association, per-plane motion, multimotion clustering.
find_package(Ceres REQUIRED)  # per-plane and rigid-body motion solves (eq. 2-3)
tessera_add_library(tessera_motion DEPS tessera_segment ${OpenCV_LIBS} Ceres::ceres)
target_include_directories(tessera_motion SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
