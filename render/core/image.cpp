#include "render/core/image.h"

#include "mesh/atomic_file.h"
#include "mesh/mesh_io.h"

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
  // Encoded in memory, then written through AtomicFile: an interrupt leaves no temporary.
  std::vector<unsigned char> png;
  auto sink = [](void* ctx, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(ctx);
    out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
  };
  if (!stbi_write_png_to_func(sink, &png, img.width, img.height, 4, img.rgba.data(), img.width * 4) || png.empty())
    throw ImageError(path + ": cannot write PNG");
  try {
    AtomicFile f(path, true);
    f.stream().write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
    f.commit();
  } catch (const MeshError& e) {
    throw ImageError(e.what());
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
