#include "mesh/line_reader.h"

#include <charconv>
#include <cmath>

namespace subdiv {

MeshError mesh_error(const std::string& name, int line, const std::string& message) {
  if (line > 0) return MeshError(name + ":" + std::to_string(line) + ": " + message);
  return MeshError(name + ": " + message);
}

bool LineReader::next(std::vector<std::string_view>& tokens) {
  tokens.clear();
  if (!std::getline(in_, buffer_)) {
    if (in_.bad()) fail("read error");
    return false;
  }
  ++line_;
  any_byte_ = true;
  if (line_ == 1 && buffer_.rfind("\xEF\xBB\xBF", 0) == 0) buffer_.erase(0, 3);  // UTF-8 byte order mark
  size_t end = buffer_.size();
  for (size_t i = 0; i < buffer_.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(buffer_[i]);
    if (c == '#') {
      end = i;
      break;
    }
    if (c < 0x20 && c != '\t' && c != '\r' && c != '\f' && c != '\v')
      fail("binary data (byte 0x" + std::string(1, "0123456789abcdef"[c >> 4]) +
           std::string(1, "0123456789abcdef"[c & 15]) + "), not a text mesh file");
    if (c == 0x7f) fail("binary data (byte 0x7f), not a text mesh file");
  }
  std::string_view s(buffer_.data(), end);
  size_t i = 0;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  while (i < s.size()) {
    while (i < s.size() && space(s[i])) ++i;
    size_t j = i;
    while (j < s.size() && !space(s[j])) ++j;
    if (j > i) tokens.push_back(s.substr(i, j - i));
    i = j;
  }
  return true;
}

double LineReader::to_double(std::string_view t, const char* what) const {
  double v = 0;
  const char* b = t.data();
  if (!t.empty() && *b == '+') ++b;  // from_chars does not take a leading '+'
  auto [p, ec] = std::from_chars(b, t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) fail(std::string(what) + " '" + std::string(t) + "' is out of range");
  if (ec != std::errc() || p != t.data() + t.size())
    fail(std::string(what) + " '" + std::string(t) + "' is not a number");
  if (!std::isfinite(v)) fail(std::string(what) + " '" + std::string(t) + "' is not finite");
  return v;
}

double LineReader::to_coordinate(std::string_view t) const {
  const double v = to_double(t, "coordinate");
  if (std::abs(v) > kMaxCoordinate)
    fail("coordinate '" + std::string(t) +
         "' is larger than 1e100 in magnitude (areas, volumes and curvature "
         "integrals would overflow)");
  return v;
}

long long LineReader::to_int(std::string_view t, const char* what) const {
  long long v = 0;
  const char* b = t.data();
  if (!t.empty() && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) fail(std::string(what) + " '" + std::string(t) + "' is out of range");
  if (ec != std::errc() || p != t.data() + t.size())
    fail(std::string(what) + " '" + std::string(t) + "' is not an integer");
  return v;
}

}  // namespace subdiv
