#include "algorithms/render/image.h"

#include <png.h>

#include <cstring>
#include <stdexcept>

namespace isoring {

std::uint32_t Image::pixel(int x, int y) const {
  const std::uint8_t* p = rgba.data() + 4 * (static_cast<size_t>(y) * width + x);
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

namespace {
void append_to_string(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}
// libpng reports errors by longjmp; the message is kept for the exception thrown after it.
void keep_png_error(png_structp png, png_const_charp message) {
  auto* error = static_cast<std::string*>(png_get_error_ptr(png));
  *error = message;
  png_longjmp(png, 1);
}
}  // namespace

std::string encode_png(const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgba.size() != 4 * static_cast<size_t>(image.width) * image.height)
    throw std::runtime_error("cannot encode an empty or inconsistent image as PNG");
  // The full API rather than the simplified one, for a fast compression level: pictures are mostly
  // flat background, which compresses well at any level, and level 6 took a quarter of a second.
  std::string out, error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, keep_png_error, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("PNG encoding failed: out of memory");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("PNG encoding failed: " + error);
  }
  {
    png_set_write_fn(png, &out, append_to_string, nullptr);
    png_set_compression_level(png, 2);
    png_set_filter(png, 0, PNG_FILTER_SUB | PNG_FILTER_UP);
    png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y)
      png_write_row(png, image.rgba.data() + 4 * static_cast<size_t>(y) * image.width);
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(&png, &info);
  return out;
}

Image decode_png(std::string_view bytes) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()))
    throw std::runtime_error(std::string("not a readable PNG: ") + png.message);
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    png_image_free(&png);
    throw std::runtime_error(std::string("PNG decoding failed: ") + png.message);
  }
  return image;
}

Image downsample(const Image& image, int factor) {
  if (factor <= 1) return image;
  Image out;
  out.width = image.width / factor;
  out.height = image.height / factor;
  out.rgba.resize(4 * static_cast<size_t>(out.width) * out.height);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 4; ++c) {
        int sum = 0;
        for (int dy = 0; dy < factor; ++dy)
          for (int dx = 0; dx < factor; ++dx)
            sum += image.rgba[4 * ((static_cast<size_t>(y) * factor + dy) * image.width + x * factor + dx) + c];
        out.rgba[4 * (static_cast<size_t>(y) * out.width + x) + c] =
            static_cast<std::uint8_t>((sum + factor * factor / 2) / (factor * factor));
      }
  return out;
}

}  // namespace isoring
