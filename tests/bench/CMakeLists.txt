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

# Stage 1 against PCL and OpenCV rgbd; both comparisons are optional so that the rest of the
# build never needs PCL.
add_executable(bench_segment bench_segment.cpp)
target_link_libraries(bench_segment PRIVATE tessera_segment tessera_motion tessera_datasets benchmark::benchmark)
target_compile_definitions(bench_segment PRIVATE TESSERA_SHARED_DATA_DIR="${TESSERA_SHARED_DATA_DIR}")
tessera_target_warnings(bench_segment)
find_package(OpenCV 4 QUIET COMPONENTS rgbd)
if(TARGET opencv_rgbd)
  target_link_libraries(bench_segment PRIVATE opencv_rgbd)
  target_compile_definitions(bench_segment PRIVATE TESSERA_HAVE_OPENCV_RGBD)
endif()
find_package(PCL 1.13 QUIET COMPONENTS common features segmentation)
if(PCL_FOUND)
  target_include_directories(bench_segment SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(bench_segment PRIVATE ${PCL_LIBRARIES})
  target_compile_definitions(bench_segment PRIVATE TESSERA_HAVE_PCL)
else()
  message(STATUS "bench_segment: PCL not found, its comparison is left out")
endif()

add_executable(bench_motion bench_motion.cpp ${PROJECT_SOURCE_DIR}/tests/motion/multibody_scene.cpp
               ${PROJECT_SOURCE_DIR}/tests/motion/synthetic_planes.cpp)
target_link_libraries(bench_motion PRIVATE tessera_motion tessera_render benchmark::benchmark)
tessera_target_warnings(bench_motion)

# The per-frame pipeline end to end, per stage (synthetic VGA preset and real frames).
add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE tessera_slam tessera_synth tessera_datasets benchmark::benchmark)
target_compile_definitions(bench_pipeline PRIVATE TESSERA_SHARED_DATA_DIR="${TESSERA_SHARED_DATA_DIR}")
tessera_target_warnings(bench_pipeline)

add_executable(bench_track bench_track.cpp ${PROJECT_SOURCE_DIR}/tests/track/track_scene.cpp
               ${PROJECT_SOURCE_DIR}/tests/motion/multibody_scene.cpp
               ${PROJECT_SOURCE_DIR}/tests/motion/rendered_pair.cpp)
target_link_libraries(bench_track PRIVATE tessera_track tessera_render tessera_datasets benchmark::benchmark)
target_compile_definitions(bench_track PRIVATE TESSERA_SHARED_DATA_DIR="${TESSERA_SHARED_DATA_DIR}")
tessera_target_warnings(bench_track)

# Stage 6: render, refine and fuse on a kitchen map.
add_executable(bench_map bench_map.cpp)
target_link_libraries(bench_map PRIVATE tessera_map tessera_datasets benchmark::benchmark)
target_compile_definitions(bench_map PRIVATE TESSERA_SHARED_DATA_DIR="${TESSERA_SHARED_DATA_DIR}")
tessera_target_warnings(bench_map)
