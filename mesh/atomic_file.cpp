#include "mesh/atomic_file.h"

#include "mesh/mesh_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>

namespace subdiv {

AtomicFile::AtomicFile(std::string path, bool binary) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  fs::path target(path_);
  fs::path dir = target.parent_path();
  std::string pattern = (dir / ("." + target.filename().string() + ".tmpXXXXXX")).string();
  int fd = ::mkstemp(pattern.data());
  if (fd < 0) throw MeshError(path_ + ": cannot write: " + std::strerror(errno));
  ::close(fd);
  temp_ = pattern;
  out_.open(temp_, binary ? std::ios::out | std::ios::trunc | std::ios::binary : std::ios::out | std::ios::trunc);
  if (!out_) {
    std::remove(temp_.c_str());
    throw MeshError(path_ + ": cannot write: " + std::strerror(errno));
  }
  // mkstemp creates 0600; give the file the usual permissions (umask applies).
  mode_t mask = ::umask(0);
  ::umask(mask);
  std::error_code ec;
  fs::permissions(temp_, static_cast<fs::perms>(0666 & ~mask), ec);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) throw MeshError(path_ + ": write failed: " + std::strerror(errno));
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw MeshError(path_ + ": cannot write: " + std::strerror(errno));
  committed_ = true;
}

}  // namespace subdiv
