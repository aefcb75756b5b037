#include "apps/cli/progress_bar.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace subdiv::cli {

ProgressBar::ProgressBar(std::string label, std::string unit, bool enabled)
    : label_(std::move(label)), unit_(std::move(unit)), enabled_(enabled), start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

bool ProgressBar::stderr_is_terminal() {
  const char* term = std::getenv("TERM");
  return isatty(STDERR_FILENO) && !(term && std::strcmp(term, "dumb") == 0);
}

void ProgressBar::update(size_t done, size_t total, const std::string& rate_text) {
  if (!enabled_ || total == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const double frac = std::min(1.0, double(done) / double(total));
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  constexpr int kWidth = 24;
  char bar[kWidth + 1];
  const int full = static_cast<int>(frac * kWidth);
  for (int i = 0; i < kWidth; ++i) bar[i] = i < full ? '#' : ' ';
  bar[kWidth] = '\0';
  char eta[32] = "", rate[48] = "";
  if (frac > 0.01 && frac < 1.0) std::snprintf(eta, sizeof eta, ", ETA %.0f s", elapsed * (1.0 - frac) / frac);
  if (elapsed > 0.05) std::snprintf(rate, sizeof rate, ", %.3g %s/s", double(done) / elapsed, unit_.c_str());
  char count[64] = "";  // "1200/2500 vertices"; work measured in per mille (no unit) shows the percentage alone
  if (!unit_.empty()) std::snprintf(count, sizeof count, " %zu/%zu %s", done, total, unit_.c_str());
  else rate[0] = '\0';
  std::fprintf(stderr, "\r%s: [%s] %3.0f%%%s%s%s%s%s\033[K", label_.c_str(), bar, 100.0 * frac, count, rate,
               rate_text.empty() ? "" : ", ", rate_text.c_str(), eta);
  std::fflush(stderr);
  drawn_ = true;
}

ProgressFn ProgressBar::callback() {
  if (!enabled_) return {};
  return [this](size_t done, size_t total) { update(done, total); };
}

void ProgressBar::finish() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
  enabled_ = false;
}

}  // namespace subdiv::cli
