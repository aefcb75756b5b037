// stop_watchdog: Ctrl-C / SIGTERM within a second in every phase of a long command. The solve
// polls its stop flag (one energy evaluation), but the phases around it (the stencil and
// quadrature build, integrate's before/after integrals) run library code that does not; a thread
// watches the flag and, when the work has not returned `grace` after the signal, calls `give_up`
// (which writes what the command documents, the best iterate or nothing, and exits the process).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace subdiv::cli {

class StopWatchdog {
 public:
  //! Starts watching `stop` (set by a signal handler); give_up runs on the watchdog's thread.
  StopWatchdog(const std::atomic<bool>& stop, std::chrono::milliseconds grace, std::function<void()> give_up);
  ~StopWatchdog();  // the work returned: stop watching
  StopWatchdog(const StopWatchdog&) = delete;
  StopWatchdog& operator=(const StopWatchdog&) = delete;

 private:
  void watch();
  const std::atomic<bool>& stop_;
  std::chrono::milliseconds grace_;
  std::function<void()> give_up_;
  std::mutex mutex_;
  std::condition_variable done_cv_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace subdiv::cli
