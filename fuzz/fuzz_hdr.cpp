// libFuzzer target: the Radiance .hdr environment-map loader (render/core/env_map.cpp) with
// stb_image compiled into this target, so that its decoder is instrumented too. An accepted
// map has the size its header declares, within kMaxEnvTexels, and only finite texels >= 0.
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_HDR
#include <stb/stb_image.h>

#include "fuzz/fuzz_check.h"
#include "render/core/env_map.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace subdiv::render;
  try {
    const EnvMap m = load_env_map_from_memory(data, size, "fuzz.hdr");
    subdiv::fuzz::check(m.width >= 2 && m.height >= 1, "accepted a map smaller than 2 x 1");
    subdiv::fuzz::check(static_cast<long long>(m.width) * m.height <= kMaxEnvTexels, "accepted an oversized map");
    subdiv::fuzz::check(m.rgb.size() == static_cast<size_t>(m.width) * m.height * 3, "texel count differs");
    for (float x : m.rgb) subdiv::fuzz::check(std::isfinite(x) && x >= 0, "texel negative or not finite");
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    subdiv::fuzz::check(msg.find("'fuzz.hdr'") != std::string::npos, "message does not name the file: " + msg);
    subdiv::fuzz::check(msg.find('\n') == std::string::npos, "message has more than one line: " + msg);
  }
  return 0;
}
