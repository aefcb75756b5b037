// pow2, ldexp3: exact scaling by powers of two for the evaluators (Stam patches, iterated
// evaluation, differential geometry), without std::ldexp's library call where 2^e is a normal
// double. Internal.
#pragma once

#include "mesh/mesh.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace subdiv::patch {

// 2^e for -1022 <= e <= 1023 (the normal doubles), built directly (std::ldexp is a library call).
inline double pow2(int e) {
  const std::uint64_t bits = static_cast<std::uint64_t>(e + 1023) << 52;
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// v * 2^e: one multiplication by an exact power of two when 2^e is a normal double (correctly
// rounded, so bit-identical to std::ldexp, which was a quarter of iterated evaluation's time).
inline Vec3 ldexp3(const Vec3& v, int e) {
  if (e >= -1022 && e <= 1023) {
    const double f = pow2(e);
    return Vec3(v[0] * f, v[1] * f, v[2] * f);
  }
  return Vec3(std::ldexp(v[0], e), std::ldexp(v[1], e), std::ldexp(v[2], e));
}

}  // namespace subdiv::patch
