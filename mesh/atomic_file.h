// atomic_file: write a file so that readers (and a failed run) never see a partial one.
//
// The data goes to a temporary file in the target's directory; commit() flushes it and
// renames it over the target (rename is atomic within one file system). A file that is
// never committed is removed when the object goes away, e.g. when a writer throws.
//
// Interrupts: the first AtomicFile installs SIGINT, SIGTERM, SIGHUP and SIGQUIT handlers that
// remove every temporary still open (unlink only: async-signal-safe) and then end the process
// by the same signal, so the target keeps its earlier content and nothing is left beside it.
// Only signals at their default disposition get the handler: an ignored signal stays ignored, and
// a program with its own handler (installed before) keeps it.
#pragma once

#include <fstream>
#include <string>

namespace subdiv {

class AtomicFile {
 public:
  // Throws MeshError "path: cannot write: reason" when the temporary cannot be created.
  explicit AtomicFile(std::string path, bool binary = false);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  void commit();  // throws MeshError on a write or rename failure (the target is untouched)
  const std::string& temp_path() const { return temp_; }

 private:
  std::string path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
  int slot_ = -1;  // in the interrupt handler's table (-1: not registered)
};

// Installs the interrupt handlers described above (idempotent; AtomicFile calls it). Signals
// that arrive while no temporary is open end the process as they would have without it.
void install_interrupt_cleanup();

}  // namespace subdiv
