find_package(PkgConfig REQUIRED)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_package(glm CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
isocloud_layer(render
  SOURCES color.cpp camera.cpp image.cpp drawing.cpp frame_buffer.cpp splatting.cpp shading.cpp renderer.cpp
    legend.cpp contours.cpp ray_roots.cpp raycast.cpp mesh_image.cpp
  DEPENDS isocloud::runtime isocloud::ir glm::glm
  PRIVATE_DEPENDS PkgConfig::PNG TBB::tbb
  INTERNAL_HEADERS image_module.h)

# OpenImageIO (formats other than PNG, and text), a module opened on first
# use (image_module.h). Through pkg-config: Debian's CMake config for it
# names /usr/include/opencv4, which exists only with OpenCV's headers installed.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
isocloud_module(isocloud_images SOURCES images/module_entry.cpp DEPENDS isocloud_render PkgConfig::OIIO)
target_include_directories(isocloud_images PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
