#include "apps/cli/stop_watchdog.h"

namespace subdiv::cli {

StopWatchdog::StopWatchdog(const std::atomic<bool>& stop, std::chrono::milliseconds grace,
                           std::function<void()> give_up)
    : stop_(stop), grace_(grace), give_up_(std::move(give_up)), thread_([this] { watch(); }) {}

StopWatchdog::~StopWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  done_cv_.notify_all();
  thread_.join();
}

void StopWatchdog::watch() {
  std::unique_lock<std::mutex> lock(mutex_);
  // A signal handler cannot notify a condition variable: the flag is polled every 20 ms.
  while (!done_ && !stop_.load()) done_cv_.wait_for(lock, std::chrono::milliseconds(20));
  if (done_) return;
  if (done_cv_.wait_for(lock, grace_, [this] { return done_; })) return;
  give_up_();
}

}  // namespace subdiv::cli
