// Equirectangular HDR environment maps: loading, lookup, rotation, downsampling and cube maps.
//
// Conventions (shared with the GL renderer; everything below is tested):
//  * World frame right-handed, +Y up. Directions are unit vectors w = (x, y, z).
//  * Equirect image W x H, texel (i, j): column i in [0, W), row j in [0, H), row 0 at the top
//    (the .hdr file's order). Texel centre (u, v) = ((i + 0.5) / W, (j + 0.5) / H) and
//      theta = pi * v              polar angle from +Y (v = 0 is straight up, v = 1 straight down)
//      phi   = 2 pi (u - 0.5)      azimuth; u = 0.5 looks down -Z, u = 0.75 is +X, u = 0.25 is -X
//      w     = (sin theta sin phi, cos theta, -sin theta cos phi)
//    Inverse: u = 0.5 + atan2(x, -z) / (2 pi), v = acos(y) / pi. For a viewer looking down -Z the
//    image reads like a panorama (u grows turning right). GLSL:
//      vec2 uv = vec2(0.5 + atan(w.x, -w.z) / (2.0 * PI), acos(clamp(w.y, -1.0, 1.0)) / PI);
//    (upload rows top first and sample with this uv; u wraps, v clamps).
//  * Rotation about +Y by angle a (radians) is counter-clockwise seen from above: radiance that
//    came from direction d comes from R_y(a) d afterwards, R_y(a) = [c 0 s; 0 1 0; -s 0 c].
//    For a > 0 the image content moves left by a / (2 pi) of its width (u decreases).
//  * Cube maps: faces in GL order +X, -X, +Y, -Y, +Z, -Z (face f is uploaded to target
//    GL_TEXTURE_CUBE_MAP_POSITIVE_X + f). Face texel (i, j) is stored at row j, column i, rows in
//    the order glTexImage2D reads them (row 0 first, no flip). With s = (i + 0.5) / N,
//    t = (j + 0.5) / N, sc = 2 s - 1, tc = 2 t - 1 its direction is (GL 4.5 spec, table 8.19):
//      +X: ( 1, -tc, -sc)   -X: (-1, -tc,  sc)
//      +Y: (sc,   1,  tc)   -Y: (sc,  -1, -tc)
//      +Z: (sc, -tc,   1)   -Z: (-sc, -tc, -1)
//    so texture(samplerCube, w) returns the radiance arriving from w, with no flips in the shader.
//    (The face table and the GLSL uv above were also checked once on Mesa llvmpipe with a
//    compute shader sampling every texel; the test suite checks them against the spec table.)
//  * Pixel data are linear float RGB, 3 floats a texel, rows tightly packed.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace subdiv::render {

// An equirectangular radiance map (linear RGB).
struct EnvMap {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  // width * height * 3, row-major, row 0 at the top (+Y)

  Eigen::Vector3f texel(int i, int j) const {
    const float* p = &rgb[3 * (static_cast<size_t>(j) * width + i)];
    return {p[0], p[1], p[2]};
  }
  void set_texel(int i, int j, const Eigen::Vector3f& c) {
    float* p = &rgb[3 * (static_cast<size_t>(j) * width + i)];
    p[0] = c.x(), p[1] = c.y(), p[2] = c.z();
  }
};

// Loads a Radiance .hdr (RGBE) file with stb_image. Throws std::runtime_error naming the file
// when it is missing, unreadable or not a 3-channel float image.
// Maps larger than kMaxEnvTexels (8192 x 4096) are refused from the header, before decoding.
inline constexpr long long kMaxEnvTexels = 8192LL * 4096;
EnvMap load_env_map(const std::string& path);
// The same from the bytes of a file (NAME is used in messages); fuzzed by fuzz/fuzz_hdr.cpp.
EnvMap load_env_map_from_memory(const unsigned char* bytes, size_t size, const std::string& name);

// Direction of equirect coordinates (u, v) in [0,1]^2 and back (see conventions above).
Eigen::Vector3d equirect_direction(double u, double v);
Eigen::Vector2d equirect_uv(const Eigen::Vector3d& w);
// Direction through the centre of texel (i, j).
Eigen::Vector3d equirect_texel_direction(int width, int height, int i, int j);
// Exact solid angle of any texel in row j: (2 pi / W) (cos theta_top - cos theta_bottom).
double equirect_texel_solid_angle(int width, int height, int j);

// The sky drawn and lit when no map is loaded (the renderer's default, EnvLighting), and the
// lights basis's default lighting: kDefaultSkyLow below, kDefaultSkyHigh above, blended by
// smoothstep(-0.3, 0.6, w.y) (w a unit direction, +Y up).
inline constexpr float kDefaultSkyLow[3] = {0.25f, 0.23f, 0.21f}, kDefaultSkyHigh[3] = {0.55f, 0.65f, 0.85f};
Eigen::Vector3f default_sky_radiance(const Eigen::Vector3d& w);
// That sky as a width x height equirect map.
EnvMap default_sky_map(int width = 128, int height = 64);

// Bilinear lookup of the radiance arriving from direction w (u wraps, v clamps to the poles).
Eigen::Vector3f sample_equirect(const EnvMap& map, const Eigen::Vector3d& w);

// The map rotated by angle_radians about +Y (resampled bilinearly; a whole number of texels
// in u is an exact shift).
EnvMap rotate_about_up(const EnvMap& map, double angle_radians);

// Box-filtered downsample by an integer factor (width and height must be divisible by it).
// Texels are averaged with solid-angle weights so that the integral over the sphere is kept.
EnvMap downsample(const EnvMap& map, int factor);

// ---------------------------------------------------------------------------------------------
// Cube maps.

enum class CubeFace { PosX = 0, NegX, PosY, NegY, PosZ, NegZ };

struct CubeMap {
  int size = 0;                             // face width = height
  std::array<std::vector<float>, 6> faces;  // GL face order, size * size * 3 floats each

  Eigen::Vector3f texel(int face, int i, int j) const {
    const float* p = &faces[face][3 * (static_cast<size_t>(j) * size + i)];
    return {p[0], p[1], p[2]};
  }
  void set_texel(int face, int i, int j, const Eigen::Vector3f& c) {
    float* p = &faces[face][3 * (static_cast<size_t>(j) * size + i)];
    p[0] = c.x(), p[1] = c.y(), p[2] = c.z();
  }
};

// An all-zero cube map of the given face size.
CubeMap make_cube_map(int size);

// Unit direction of face coordinates (s, t) in [0,1]^2 (GL table above).
Eigen::Vector3d cube_direction(int face, double s, double t);
// Unit direction through the centre of texel (i, j) of a face of size N.
Eigen::Vector3d cube_texel_direction(int face, int size, int i, int j);
// Exact solid angle of texel (i, j) on a face of size N (sum over the cube is 4 pi).
double cube_texel_solid_angle(int size, int i, int j);

struct CubeMapOptions {
  int size = 256;       // face size in texels
  int supersample = 2;  // n x n bilinear equirect lookups averaged per texel (1 = centre only)
};

// Resamples an equirect map onto the 6 faces (TBB-parallel).
CubeMap to_cube_map(const EnvMap& map, const CubeMapOptions& options = {});

// Halves the face size (size must be even), averaging 2 x 2 texels with solid-angle weights.
CubeMap downsample(const CubeMap& cube);

}  // namespace subdiv::render
