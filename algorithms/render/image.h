// RGBA images and their PNG form (libpng's simplified API), for the picture nodes and their tests.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace isoring {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // row-major from the top row, 4 bytes per pixel

  std::uint32_t pixel(int x, int y) const;  // 0xRRGGBBAA
};

// Throws std::runtime_error with libpng's message on failure.
std::string encode_png(const Image& image);
Image decode_png(std::string_view bytes);

// Each output pixel the mean of a factor x factor block (antialiasing of a supersampled render).
Image downsample(const Image& image, int factor);

}  // namespace isoring
