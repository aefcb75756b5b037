// image: 8-bit RGBA images (top row first) and PNG files through stb_image(_write).
// write_png writes a temporary file next to the target and renames it, so a failed write
// never leaves a partial file.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace subdiv::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 = top

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(size_t(w) * h * 4, 0) {}
  std::uint8_t* at(int x, int y) { return &rgba[(size_t(y) * width + x) * 4]; }
  const std::uint8_t* at(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
  // Copy `src` into this image with its top-left corner at (x, y) (clipped).
  void paste(const Image& src, int x, int y);
};

// Linear float RGB image (row 0 = top), e.g. the HDR frame before tone mapping.
struct FloatImage {
  int width = 0, height = 0;
  std::vector<float> rgb;  // width * height * 3
  const float* at(int x, int y) const { return &rgb[(size_t(y) * width + x) * 3]; }
};

class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void write_png(const Image& img, const std::string& path);  // throws ImageError
Image read_png(const std::string& path);                    // throws ImageError

}  // namespace subdiv::render
