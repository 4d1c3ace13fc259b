#include "isocloud/render/image.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

#include <png.h>

#include "image_module.h"
#include "isocloud/codegen/module_loader.h"
#include "isocloud/codegen/output_file.h"

namespace isocloud::render {

namespace fs = std::filesystem;

Image::Image(int w, int h)
    : width(w), height(h), rgba(4 * static_cast<std::size_t>(w) * h, 0.0F),
      depth(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity()) {}

namespace {

// Room for n elements in `plane`, backed by huge pages where the system
// allows it. Call it before the plane is first written (image.h says why).
template <class T>
void reserve_on_huge_pages(std::vector<T>& plane, std::size_t n) {
  plane.reserve(n);
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGE_SIZE));
  const auto begin = reinterpret_cast<std::uintptr_t>(plane.data()), end = begin + n * sizeof(T);
  const std::uintptr_t first = (begin + page - 1) / page * page;
  if (first < end) madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE);  // advice: its failure changes nothing
}

}  // namespace

Image empty_image(int width, int height) {
  Image image(0, 0);
  image.width = width;
  image.height = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  reserve_on_huge_pages(image.rgba, 4 * n);
  image.rgba.resize(4 * n, 0.0F);
  reserve_on_huge_pages(image.depth, n);
  image.depth.resize(n, std::numeric_limits<float>::infinity());
  return image;
}

namespace {

// 8-bit sRGB over the background, as OpenImageIO converted floats: clamped,
// times 255, rounded.
std::vector<unsigned char> opaque_rgb8(const Image& image) {
  std::vector<unsigned char> out(3 * image.depth.size());
  const float background[3] = {image.background.r, image.background.g, image.background.b};
  for (std::size_t i = 0; i < image.depth.size(); ++i) {
    const float* px = &image.rgba[4 * i];
    for (int c = 0; c < 3; ++c) {
      const float v = std::clamp(px[c] + (1 - px[3]) * background[c], 0.0F, 1.0F);
      out[3 * i + c] = static_cast<unsigned char>(v * 255 + 0.5F);
    }
  }
  return out;
}

// PNG, the usual output, through libpng's simplified API: linking it costs
// nothing at start-up, unlike OpenImageIO (image_module.h).
std::string png_bytes(const Image& image) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  png.flags = PNG_IMAGE_FLAG_FAST;
  const std::vector<unsigned char> pixels = opaque_rgb8(image);
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(png, size, 0, pixels.data(), 0, nullptr))
    throw std::runtime_error(png.message);
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, pixels.data(), 0, nullptr))
    throw std::runtime_error(png.message);
  bytes.resize(size);
  return bytes;
}

}  // namespace

const ImageModule& image_module() {
  using Entry = const ImageModule* (*)();
  static const ImageModule* module = std::bit_cast<Entry>(codegen::module_entry("isocloud_images", image_module_entry))();
  return *module;
}

void write_image(const Image& image, const fs::path& path) {
  // The library writes by name and reads the format from the extension: it
  // writes the output's staging file, which keeps the extension. No extension
  // ("-", /dev/stdout, a FIFO) is PNG.
  const std::string extension = path.has_extension() ? path.extension().string() : ".png";
  if (extension == ".png" || extension == ".PNG") {
    codegen::write_output(path, png_bytes(image));
    return;
  }
  codegen::OutputFile out(path, extension);
  try {
    image_module().write(image, out.staging_path(), extension);
  } catch (const std::runtime_error& e) {
    out.fail(e.what());
  }
  out.commit();
}

}  // namespace isocloud::render
