cmake_minimum_required(VERSION 3.16)
project(tessera VERSION 0.1.0 LANGUAGES C CXX)

# One build for the engine, the harness, tests and benchmarks. Release by default because every
# number this project prints (ms per frame, fps) is meaningless in a Debug build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Developers with several build folders (one per branch of work) share compiled objects through
# ccache when it is installed; CI machines without it build as before.
find_program(TESSERA_CCACHE ccache)
if(TESSERA_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TESSERA_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${TESSERA_CCACHE})
endif()

option(TESSERA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TESSERA_BENCHMARKS "Build the Google Benchmark binaries bin/bench_*" ON)
option(TESSERA_TESTS "Build the GoogleTest suites" ON)
option(TESSERA_WERROR "Treat warnings as errors" OFF)

# Warning flags for the project's own targets (third-party headers come in as SYSTEM includes
# through their imported targets, so they do not pollute the output).
function(tessera_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)
  # Value-preserving floating-point flags: no code reads errno or floating-point exception
  # flags, and without these GCC will not if-convert (and so not vectorise) loops with float
  # comparisons, nor inline sqrt. Unlike -ffast-math they change no result, so the outputs stay
  # bit-identical (docs/DESIGN.md, "Principles").
  target_compile_options(${target} PRIVATE -fno-trapping-math -fno-math-errno)
  if(TESSERA_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# A project library made of every .cpp in the calling folder (one concept per file, so new files
# join the library without editing CMake).
function(tessera_add_library target)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(${target} STATIC ${_srcs})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_DEPS})
  tessera_target_warnings(${target})
endfunction()

# A GoogleTest executable made of every .cpp in the calling folder.
function(tessera_add_test target)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT _srcs)
    message(STATUS "${target}: no test sources yet")
    return()
  endif()
  add_executable(${target} ${_srcs})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} tessera_testing GTest::gtest GTest::gtest_main)
  tessera_target_warnings(${target})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "TESSERA_DATA=${TESSERA_SHARED_DATA_DIR}")
endfunction()

if(TESSERA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Third-party libraries: Debian packages only (ci/install-deps.sh installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

# Path of the real data beside the checkout; tests skip with a message when it is absent.
set(TESSERA_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder with the shared real data")

add_subdirectory(slam)
add_subdirectory(datasets)
add_subdirectory(eval)
add_subdirectory(reports)
add_subdirectory(experiments)

if(TESSERA_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(TESSERA_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()
