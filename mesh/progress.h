// progress: how long work tells its caller how far it is. The one progress vocabulary of the
// project: refinement, tessellation, integration, the scene build of the renderer and the PRT
// precompute take a ProgressFn; the CLI turns it into a terminal bar (apps/cli/progress_bar.h),
// the viewer into a status line. It lives beside mesh/resource.h (the memory budget) because
// every layer uses it.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>

namespace subdiv {

//! \brief Called with (done, total) in the work's units, from the calling thread or a TBB worker
//! (so it must be thread-safe), at most about 20 times a second and once with done == total.
//! Empty: no reports, no cost.
using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

//! \brief A thread-safe counter that feeds a ProgressFn: tasks `add` what they finished; reports are
//! throttled to one per 50 ms; `finish` reports done == total. With an empty function every call
//! is a no-op.
class ProgressCounter {
 public:
  ProgressCounter(ProgressFn fn, std::size_t total) : fn_(std::move(fn)), total_(total) {}
  void add(std::size_t n = 1) {
    if (!fn_) return;
    report(done_.fetch_add(n, std::memory_order_relaxed) + n);
  }
  //! Reports `done` as it is (throttled), without counting: for ProgressStage.
  void report(std::size_t done) {
    if (!fn_) return;
    const std::int64_t now = now_ms();
    std::int64_t last = last_ms_.load(std::memory_order_relaxed);
    if (now - last >= 50 && last_ms_.compare_exchange_strong(last, now)) fn_(done < total_ ? done : total_, total_);
  }
  void finish() {
    if (fn_) fn_(total_, total_);
  }
  std::size_t total() const { return total_; }

 private:
  static std::int64_t now_ms() {
    return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  const ProgressFn fn_;  // a copy: a counter may outlive the options it came from
  const std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::atomic<std::int64_t> last_ms_{0};
};

//! \brief One stage of work measured in a fixed share of a counter's total: `weight` units
//! spread over `items` items (faces, patches) finished in any order by any thread. For work
//! whose stages have different units (tessellation: build, then measure), in per mille.
class ProgressStage {
 public:
  ProgressStage(ProgressCounter& c, std::size_t base, std::size_t weight, std::size_t items)
      : c_(c), base_(base), weight_(weight), items_(items > 0 ? items : 1) {}
  void item() { c_.report(base_ + weight_ * (done_.fetch_add(1, std::memory_order_relaxed) + 1) / items_); }

 private:
  ProgressCounter& c_;
  const std::size_t base_, weight_, items_;
  std::atomic<std::size_t> done_{0};
};

}  // namespace subdiv
