// atomic_file: write a file so that readers (and a failed run) never see a partial one.
//
// The data goes to a temporary file in the target's directory; commit() flushes it and
// renames it over the target (rename is atomic within one file system). A file that is
// never committed is removed when the object goes away, e.g. when a writer throws.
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

 private:
  std::string path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace subdiv
