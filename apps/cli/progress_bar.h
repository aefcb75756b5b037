// progress_bar: one self-rewriting line on stderr for long work ("prt: [#####     ] 48%
// 1200/2500 vertices, 850 vertices/s, ETA 12 s"), shown only when stderr is a terminal and the
// command was not asked to be quiet; thread-safe (the PRT precompute reports from a thread of
// its own).
#pragma once

#include "mesh/progress.h"

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace subdiv::cli {

class ProgressBar {
 public:
  //! \param label  what is running ("prt"); \param unit  what is counted ("vertices"; "" for work
  //! reported in per mille: the bar shows the percentage alone).
  //! \param enabled  false: every call is a no-op (not a terminal, or --quiet).
  ProgressBar(std::string label, std::string unit, bool enabled);
  ~ProgressBar();  // ends the line if one was drawn
  //! Redraws (at most 10 times a second); `rate_text` is appended ("3.1 Mrays/s").
  void update(size_t done, size_t total, const std::string& rate_text = "");
  void finish();
  //! The bar as a library progress callback (mesh/progress.h); empty when disabled (no cost).
  ProgressFn callback();
  //! A bar that draws only on a terminal and without --quiet.
  static ProgressBar for_terminal(std::string label, std::string unit, bool quiet) {
    return ProgressBar(std::move(label), std::move(unit), !quiet && stderr_is_terminal());
  }
  //! True when stderr is a terminal (and TERM is not "dumb").
  static bool stderr_is_terminal();

 private:
  std::string label_, unit_;
  bool enabled_, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace subdiv::cli
