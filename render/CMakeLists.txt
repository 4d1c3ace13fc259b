# OpenImageIO through pkg-config: Debian's CMake config for it names
# /usr/include/opencv4, which exists only with OpenCV's headers installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(glm CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
isocloud_layer(render
  SOURCES color.cpp camera.cpp image.cpp drawing.cpp frame_buffer.cpp splatting.cpp shading.cpp renderer.cpp
    legend.cpp contours.cpp ray_roots.cpp raycast.cpp
  DEPENDS isocloud::runtime isocloud::ir glm::glm
  PRIVATE_DEPENDS PkgConfig::OIIO TBB::tbb)
