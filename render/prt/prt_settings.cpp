#include "render/prt/prt_settings.h"

#include <cmath>
#include <stdexcept>

namespace subdiv::render {

namespace {

int parse_count(const std::string& text, const std::string& what, int lo, int hi) {
  size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || v < lo || v > hi)
    throw std::invalid_argument("basis " + what + ":" + text + ": the count must be an integer in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

bool power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

}  // namespace

int PrtSettings::n_coefficients() const {
  switch (basis) {
    case PrtBasis::SphericalHarmonics:
      return sh_order * sh_order;
    case PrtBasis::Haar:
      return 6 * haar_size * haar_size;
    case PrtBasis::Lights:
      return light_dirs.empty() ? n_lights : static_cast<int>(light_dirs.size());
  }
  return 0;
}

void parse_prt_basis(const std::string& text, PrtSettings& s) {
  const auto colon = text.find(':');
  const std::string head = text.substr(0, colon), tail = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (head == "sh") {
    s.basis = PrtBasis::SphericalHarmonics;
    s.sh_order = tail.empty() ? 5 : parse_count(tail, head, 2, 12);
  } else if (head == "haar") {
    s.basis = PrtBasis::Haar;
    s.haar_terms = tail.empty() ? 200 : parse_count(tail, head, 1, 6 * 64 * 64);
  } else if (head == "lights") {
    s.basis = PrtBasis::Lights;
    s.n_lights = tail.empty() ? 20 : parse_count(tail, head, 1, 1024);
  } else {
    throw std::invalid_argument("basis '" + text + "': expected sh:ORDER (2..12), haar:TERMS or lights:COUNT");
  }
}

PrtTransport parse_prt_transport(const std::string& text) {
  if (text == "unshadowed") return PrtTransport::Unshadowed;
  if (text == "shadowed") return PrtTransport::Shadowed;
  if (text == "interreflected") return PrtTransport::Interreflected;
  throw std::invalid_argument("transport '" + text + "': expected unshadowed, shadowed or interreflected");
}

std::string prt_basis_name(const PrtSettings& s) {
  switch (s.basis) {
    case PrtBasis::SphericalHarmonics:
      return "sh:" + std::to_string(s.sh_order);
    case PrtBasis::Haar:
      return "haar:" + std::to_string(s.haar_terms) + " (" + std::to_string(s.haar_size) + "x" +
             std::to_string(s.haar_size) + " cube)";
    case PrtBasis::Lights:
      return "lights:" + std::to_string(s.n_coefficients());
  }
  return "?";
}

std::string prt_transport_name(PrtTransport t) {
  switch (t) {
    case PrtTransport::Unshadowed:
      return "unshadowed";
    case PrtTransport::Shadowed:
      return "shadowed";
    case PrtTransport::Interreflected:
      return "interreflected";
  }
  return "?";
}

void check_prt_settings(const PrtSettings& s) {
  auto fail = [](const std::string& m) { throw std::invalid_argument(m); };
  if (s.sh_order < 2 || s.sh_order > 12) fail("SH order " + std::to_string(s.sh_order) + ": must be in [2, 12]");
  if (!power_of_two(s.haar_size) || s.haar_size < 4 || s.haar_size > 64)
    fail("Haar cube size " + std::to_string(s.haar_size) + ": must be 4, 8, 16, 32 or 64");
  if (s.haar_terms < 1 || s.haar_terms > 6 * s.haar_size * s.haar_size)
    fail("Haar terms " + std::to_string(s.haar_terms) +
         ": must be in [1, 6 x size^2 = " + std::to_string(6 * s.haar_size * s.haar_size) + "]");
  if (s.basis == PrtBasis::Lights && (s.n_coefficients() < 1 || s.n_coefficients() > 1024))
    fail("lights: between 1 and 1024 lights");
  for (const glm::vec3& d : s.light_dirs)
    if (!(std::abs(glm::length(d) - 1.0f) < 1e-3f)) fail("light directions must be unit vectors");
  if (s.samples < 16 || s.samples > (1 << 24)) fail("samples " + std::to_string(s.samples) + ": must be in [16, 2^24]");
  if (s.bounces < 1 || s.bounces > 16) fail("bounces " + std::to_string(s.bounces) + ": must be in [1, 16]");
  if (!(s.albedo >= 0.0 && s.albedo < 1.0)) fail("albedo " + std::to_string(s.albedo) + ": must be in [0, 1)");
  if (!(s.haar_threshold >= 0.0 && s.haar_threshold < 1.0)) fail("Haar threshold: must be in [0, 1)");
  if (s.haar_bits != 8 && s.haar_bits != 16 && s.haar_bits != 32)
    fail("Haar quantisation " + std::to_string(s.haar_bits) + " bits: must be 8, 16 or 32 (float)");
}

}  // namespace subdiv::render
