#include "render/prt/internal/cpu_features.h"

#include <atomic>

namespace subdiv::render::internal {

namespace {

std::atomic<bool> portable_only{false};

bool cpu_has_avx2_fma() {
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}

}  // namespace

bool relight_avx2() { return !portable_only.load(std::memory_order_relaxed) && cpu_has_avx2_fma(); }

void set_portable_kernels(bool portable) { portable_only.store(portable); }

}  // namespace subdiv::render::internal
