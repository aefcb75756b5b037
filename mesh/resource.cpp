#include "mesh/resource.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <sys/statvfs.h>

namespace subdiv {
namespace {

std::int64_t g_budget = 0;  // --max-memory (0: none)

std::int64_t read_first_number(const char* path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text.empty() || !std::isdigit(static_cast<unsigned char>(text[0]))) return -1;  // "max"
  try {
    return static_cast<std::int64_t>(std::min<double>(std::stod(text), double(kSizeCap)));
  } catch (const std::exception&) {
    return -1;
  }
}

}  // namespace

std::int64_t sat_add(std::int64_t a, std::int64_t b) { return a >= kSizeCap - b ? kSizeCap : a + b; }

std::int64_t sat_mul(std::int64_t a, std::int64_t b) {
  if (a == 0 || b == 0) return 0;
  return a > kSizeCap / b ? kSizeCap : std::min(a * b, kSizeCap);
}

std::int64_t available_memory_bytes() {
  std::int64_t avail = -1;
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  std::int64_t value = 0;
  while (in >> key >> value) {
    std::getline(in, unit);
    if (key == "MemAvailable:") {
      avail = value * 1024;
      break;
    }
  }
  for (const char* limit : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    const std::int64_t l = read_first_number(limit);
    if (l > 0 && l < kSizeCap / 2 && (avail < 0 || l < avail)) avail = l;
  }
  return avail;
}

void set_memory_budget(std::int64_t bytes) { g_budget = std::max<std::int64_t>(bytes, 0); }
std::int64_t memory_budget() { return g_budget > 0 ? g_budget : available_memory_bytes(); }
std::string memory_budget_source() { return g_budget > 0 ? "--max-memory" : "MemAvailable"; }

std::int64_t free_disk_bytes(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  // The directory may not exist yet (commands create it): ask its nearest existing ancestor.
  std::error_code ec;
  while (!std::filesystem::exists(dir, ec) && dir.has_parent_path() && dir != dir.parent_path())
    dir = dir.parent_path();
  struct statvfs s;
  if (::statvfs(dir.c_str(), &s) != 0) return -1;
  return sat_mul(static_cast<std::int64_t>(s.f_bavail), static_cast<std::int64_t>(s.f_frsize));
}

std::string format_bytes(std::int64_t b) {
  char buf[48];
  const double x = static_cast<double>(b);
  if (b >= kSizeCap) return "more than 2^60 bytes";
  if (x >= 1024.0 * 1024 * 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.2f TiB", x / (1024.0 * 1024 * 1024 * 1024));
  else if (x >= 1024.0 * 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.2f GiB", x / (1024.0 * 1024 * 1024));
  else if (x >= 1024.0 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f MiB", x / (1024.0 * 1024));
  else
    std::snprintf(buf, sizeof buf, "%lld bytes", static_cast<long long>(b));
  return buf;
}

std::string about_bytes(std::int64_t b) { return b >= kSizeCap ? format_bytes(b) : "about " + format_bytes(b); }

std::int64_t parse_byte_size(const std::string& text) {
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    return -1;
  }
  std::string unit = text.substr(used);
  std::transform(unit.begin(), unit.end(), unit.begin(), [](unsigned char c) { return std::tolower(c); });
  if (unit.size() > 1 && (unit.substr(1) == "ib" || unit.substr(1) == "b")) unit = unit.substr(0, 1);
  double scale = 0;
  if (unit.empty())
    scale = 1;
  else if (unit == "k")
    scale = 1024.0;
  else if (unit == "m")
    scale = 1024.0 * 1024;
  else if (unit == "g")
    scale = 1024.0 * 1024 * 1024;
  else if (unit == "t")
    scale = 1024.0 * 1024 * 1024 * 1024;
  const double bytes = x * scale;
  if (!(scale > 0) || !std::isfinite(bytes) || bytes < 1024.0 * 1024 || bytes > std::ldexp(1.0, 50)) return -1;
  return static_cast<std::int64_t>(bytes);
}

void check_memory(std::int64_t need, const std::string& what) {
  const std::int64_t avail = memory_budget();
  if (avail >= 0 && need > avail)
    throw std::runtime_error(what + " needs " + about_bytes(need) + " but only " + format_bytes(avail) +
                             " is available (" + memory_budget_source() + ")");
}

void check_output_size(std::int64_t need, const std::string& path) {
  const std::int64_t free = free_disk_bytes(path);
  if (free >= 0 && need > free)
    throw std::runtime_error(path + ": the output would take " + about_bytes(need) + " but only " + format_bytes(free) +
                             " is free on its file system");
}

}  // namespace subdiv
