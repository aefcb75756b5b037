#include "render/core/env_map.h"

#include <stb/stb_image.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace subdiv::render {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

namespace {

// stb_image's run-length decoder loops forever on a zero count or on data that ends inside a
// scanline (it reads zeros past the end), and its flat decoder spends seconds on a short file
// whose header declares millions of texels; both found by fuzz/fuzz_hdr.cpp. The data is walked
// here first, as stb_image will read it, and such files refused. Returns "" or what is wrong.
std::string check_hdr_data(const unsigned char* bytes, size_t size, int width, int height) {
  size_t at = 0;
  auto line = [&]() {  // one header line's length (0 when it starts with NUL, as for stb); npos at the end
    const size_t start = at;
    while (at < size && bytes[at] != '\n') ++at;
    const bool ok = at < size;
    ++at;
    return !ok ? std::string::npos : bytes[start] == 0 ? 0 : at - start - 1;
  };
  line();                             // #?RADIANCE
  for (size_t n; (n = line()) != 0;)  // header lines up to the empty one
    if (n == std::string::npos) return "the header does not end";
  if (line() == std::string::npos) return "no resolution line";
  const long long texels = static_cast<long long>(width) * height;
  auto flat_from = [&](long long texel) -> std::string {  // stored flat from this texel on: 4 bytes each
    if (static_cast<long long>(size - std::min(at, size)) < 4 * (texels - texel))
      return "the data ends before texel " + std::to_string(texels - 1);
    return "";
  };
  if (width < 8 || width >= 32768) return flat_from(0);
  for (int j = 0; j < height; ++j) {
    if (at + 4 > size) return "the data ends in scanline " + std::to_string(j);
    if (bytes[at] != 2 || bytes[at + 1] != 2 || (bytes[at + 2] & 0x80)) return flat_from(0);  // stb restarts flat
    at += 4;
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < width;) {
        if (at >= size) return "the data ends in scanline " + std::to_string(j);
        const int count = bytes[at++];
        if (count == 0) return "a zero-length run in scanline " + std::to_string(j);
        const int n = count > 128 ? count - 128 : count;
        if (n > width - i) return "";  // stb reports "bad RLE data" itself
        at += count > 128 ? 1 : static_cast<size_t>(n);
        i += n;
      }
  }
  return "";
}

}  // namespace

EnvMap load_env_map_from_memory(const unsigned char* bytes, size_t size, const std::string& name) {
  if (size == 0 || size > static_cast<size_t>(INT32_MAX))
    throw std::runtime_error("load_env_map: '" + name + "' is empty or larger than 2 GiB");
  const int n = static_cast<int>(size);
  if (!stbi_is_hdr_from_memory(bytes, n))
    throw std::runtime_error("load_env_map: '" + name + "' is missing or not a Radiance .hdr image");
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes, n, &w, &h, &channels) || w < 1 || h < 1)
    throw std::runtime_error("load_env_map: cannot read '" + name + "': bad header");
  // Checked before decoding: the header alone could ask for terabytes.
  if (static_cast<long long>(w) * h > kMaxEnvTexels)
    throw std::runtime_error("load_env_map: '" + name + "' is " + std::to_string(w) + " x " + std::to_string(h) +
                             " texels, more than the " + std::to_string(kMaxEnvTexels) +
                             " an environment map may have");
  if (const std::string why = check_hdr_data(bytes, size, w, h); !why.empty())
    throw std::runtime_error("load_env_map: cannot read '" + name + "': truncated or corrupt data (" + why + ")");
  float* data = stbi_loadf_from_memory(bytes, n, &w, &h, &channels, 3);
  if (!data) {
    const char* why = stbi_failure_reason();
    throw std::runtime_error("load_env_map: cannot read '" + name + "': " + (why ? why : "unknown error"));
  }
  EnvMap map;
  map.width = w;
  map.height = h;
  map.rgb.assign(data, data + static_cast<size_t>(w) * h * 3);
  stbi_image_free(data);
  if (w < 2 || h < 1) throw std::runtime_error("load_env_map: '" + name + "' is too small to be an environment map");
  for (float x : map.rgb)
    if (!std::isfinite(x) || x < 0)
      throw std::runtime_error("load_env_map: '" + name + "' has a texel that is negative or not finite");
  return map;
}

EnvMap load_env_map(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error("load_env_map: '" + path + "' is a directory, not a Radiance .hdr image");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("load_env_map: '" + path + "' is missing or not a Radiance .hdr image");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return load_env_map_from_memory(bytes.data(), bytes.size(), path);
}

Eigen::Vector3d equirect_direction(double u, double v) {
  const double theta = kPi * v, phi = 2.0 * kPi * (u - 0.5);
  const double st = std::sin(theta);
  return {st * std::sin(phi), std::cos(theta), -st * std::cos(phi)};
}

Eigen::Vector2d equirect_uv(const Eigen::Vector3d& w) {
  const double u = 0.5 + std::atan2(w.x(), -w.z()) / (2.0 * kPi);
  const double v = std::acos(std::clamp(w.y(), -1.0, 1.0)) / kPi;
  return {u, v};
}

Eigen::Vector3d equirect_texel_direction(int width, int height, int i, int j) {
  return equirect_direction((i + 0.5) / width, (j + 0.5) / height);
}

double equirect_texel_solid_angle(int width, int height, int j) {
  const double t0 = kPi * j / height, t1 = kPi * (j + 1) / height;
  return 2.0 * kPi / width * (std::cos(t0) - std::cos(t1));
}

Eigen::Vector3f sample_equirect(const EnvMap& map, const Eigen::Vector3d& w) {
  const Eigen::Vector2d uv = equirect_uv(w);
  const double x = uv.x() * map.width - 0.5, y = uv.y() * map.height - 0.5;
  const double xf = std::floor(x), yf = std::floor(y);
  const float fx = static_cast<float>(x - xf), fy = static_cast<float>(y - yf);
  const int W = map.width;
  const int i0 = ((static_cast<int>(xf) % W) + W) % W, i1 = (i0 + 1) % W;
  const int j0 = std::clamp(static_cast<int>(yf), 0, map.height - 1);
  const int j1 = std::clamp(static_cast<int>(yf) + 1, 0, map.height - 1);
  const Eigen::Vector3f top = (1 - fx) * map.texel(i0, j0) + fx * map.texel(i1, j0);
  const Eigen::Vector3f bottom = (1 - fx) * map.texel(i0, j1) + fx * map.texel(i1, j1);
  return (1 - fy) * top + fy * bottom;
}

EnvMap rotate_about_up(const EnvMap& map, double angle_radians) {
  EnvMap out = map;
  const double c = std::cos(angle_radians), s = std::sin(angle_radians);
  tbb::parallel_for(0, map.height, [&](int j) {
    for (int i = 0; i < map.width; ++i) {
      // out(d) = in(R_y(a)^-1 d): what now arrives from d came from R_y(-a) d before.
      const Eigen::Vector3d d = equirect_texel_direction(map.width, map.height, i, j);
      const Eigen::Vector3d src(c * d.x() - s * d.z(), d.y(), s * d.x() + c * d.z());
      out.set_texel(i, j, sample_equirect(map, src));
    }
  });
  return out;
}

EnvMap downsample(const EnvMap& map, int factor) {
  if (factor < 1 || map.width % factor || map.height % factor)
    throw std::invalid_argument("downsample: size is not divisible by the factor");
  EnvMap out;
  out.width = map.width / factor;
  out.height = map.height / factor;
  out.rgb.assign(static_cast<size_t>(out.width) * out.height * 3, 0.0f);
  tbb::parallel_for(0, out.height, [&](int J) {
    for (int I = 0; I < out.width; ++I) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double weight = 0.0;
      for (int j = J * factor; j < (J + 1) * factor; ++j) {
        const double omega = equirect_texel_solid_angle(map.width, map.height, j);
        for (int i = I * factor; i < (I + 1) * factor; ++i) {
          sum += omega * map.texel(i, j).cast<double>();
          weight += omega;
        }
      }
      out.set_texel(I, J, (sum / weight).cast<float>());
    }
  });
  return out;
}

// ---------------------------------------------------------------------------------------------

CubeMap make_cube_map(int size) {
  CubeMap cube;
  cube.size = size;
  for (auto& face : cube.faces) face.assign(static_cast<size_t>(size) * size * 3, 0.0f);
  return cube;
}

Eigen::Vector3d cube_direction(int face, double s, double t) {
  const double sc = 2.0 * s - 1.0, tc = 2.0 * t - 1.0;
  Eigen::Vector3d d;
  switch (static_cast<CubeFace>(face)) {
    case CubeFace::PosX:
      d = {1.0, -tc, -sc};
      break;
    case CubeFace::NegX:
      d = {-1.0, -tc, sc};
      break;
    case CubeFace::PosY:
      d = {sc, 1.0, tc};
      break;
    case CubeFace::NegY:
      d = {sc, -1.0, -tc};
      break;
    case CubeFace::PosZ:
      d = {sc, -tc, 1.0};
      break;
    case CubeFace::NegZ:
      d = {-sc, -tc, -1.0};
      break;
    default:
      throw std::invalid_argument("cube_direction: face index out of range");
  }
  return d.normalized();
}

Eigen::Vector3d cube_texel_direction(int face, int size, int i, int j) {
  return cube_direction(face, (i + 0.5) / size, (j + 0.5) / size);
}

double cube_texel_solid_angle(int size, int i, int j) {
  // Solid angle of the rectangle [0,x] x [0,y] on the plane z = 1 seen from the origin is
  // atan(x y / sqrt(x^2 + y^2 + 1)); combine the four corners.
  auto corner = [](double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); };
  const double x0 = 2.0 * i / size - 1.0, x1 = 2.0 * (i + 1) / size - 1.0;
  const double y0 = 2.0 * j / size - 1.0, y1 = 2.0 * (j + 1) / size - 1.0;
  return corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0);
}

CubeMap to_cube_map(const EnvMap& map, const CubeMapOptions& options) {
  const int n = options.size, ss = std::max(1, options.supersample);
  CubeMap cube = make_cube_map(n);
  tbb::parallel_for(0, 6 * n, [&](int row) {
    const int face = row / n, j = row % n;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (int b = 0; b < ss; ++b)
        for (int a = 0; a < ss; ++a)
          sum += sample_equirect(map, cube_direction(face, (i + (a + 0.5) / ss) / n, (j + (b + 0.5) / ss) / n));
      cube.set_texel(face, i, j, sum / static_cast<float>(ss * ss));
    }
  });
  return cube;
}

CubeMap downsample(const CubeMap& cube) {
  if (cube.size < 2 || cube.size % 2) throw std::invalid_argument("downsample: cube face size must be even");
  const int n = cube.size / 2;
  CubeMap out = make_cube_map(n);
  tbb::parallel_for(0, 6 * n, [&](int row) {
    const int face = row / n, J = row % n;
    for (int I = 0; I < n; ++I) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double weight = 0.0;
      for (int j = 2 * J; j < 2 * J + 2; ++j)
        for (int i = 2 * I; i < 2 * I + 2; ++i) {
          const double omega = cube_texel_solid_angle(cube.size, i, j);
          sum += omega * cube.texel(face, i, j).cast<double>();
          weight += omega;
        }
      out.set_texel(face, I, J, (sum / weight).cast<float>());
    }
  });
  return out;
}

Eigen::Vector3f default_sky_radiance(const Eigen::Vector3d& w) {
  const double t = std::clamp((w.y() + 0.3) / 0.9, 0.0, 1.0), k = t * t * (3 - 2 * t);  // smoothstep(-0.3, 0.6)
  Eigen::Vector3f c;
  for (int i = 0; i < 3; ++i) c[i] = float(kDefaultSkyLow[i] + k * (kDefaultSkyHigh[i] - kDefaultSkyLow[i]));
  return c;
}

EnvMap default_sky_map(int width, int height) {
  EnvMap m;
  m.width = width, m.height = height;
  m.rgb.resize(size_t(width) * height * 3);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) m.set_texel(i, j, default_sky_radiance(equirect_texel_direction(width, height, i, j)));
  return m;
}

}  // namespace subdiv::render
