#include "render/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace subdiv::render {

void Image::paste(const Image& src, int x0, int y0) {
  for (int y = 0; y < src.height; ++y) {
    int ty = y0 + y;
    if (ty < 0 || ty >= height) continue;
    for (int x = 0; x < src.width; ++x) {
      int tx = x0 + x;
      if (tx < 0 || tx >= width) continue;
      std::copy_n(src.at(x, y), 4, at(tx, ty));
    }
  }
}

void write_png(const Image& img, const std::string& path) {
  if (img.width <= 0 || img.height <= 0) throw ImageError(path + ": empty image");
  namespace fs = std::filesystem;
  fs::path target(path);
  fs::path tmp = target;
  tmp += ".tmp" + std::to_string(::getpid());
  if (!stbi_write_png(tmp.c_str(), img.width, img.height, 4, img.rgba.data(), img.width * 4)) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw ImageError(path + ": cannot write PNG");
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw ImageError(path + ": cannot rename temporary file: " + ec.message());
  }
}

Image read_png(const std::string& path) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
  if (!data) throw ImageError(path + ": cannot read image: " + (stbi_failure_reason() ? stbi_failure_reason() : "?"));
  Image img(w, h);
  std::copy_n(data, img.rgba.size(), img.rgba.begin());
  stbi_image_free(data);
  return img;
}

}  // namespace subdiv::render
