# Offscreen rasteriser. OSMesa (headless Mesa, llvmpipe) is found through pkg-config because
# Debian ships no CMake config for it; libGL is deliberately not linked (see gl_api.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
tessera_add_library(tessera_render DEPS tessera_core opencv_core)
target_include_directories(tessera_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tessera_render PRIVATE PkgConfig::OSMESA)
