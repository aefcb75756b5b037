#include "mesh/atomic_file.h"

#include "mesh/mesh_io.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <mutex>
#include <fcntl.h>
#include <random>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>

namespace subdiv {
namespace {

// Temporaries the signal handler removes: fixed storage, each slot published by its flag after
// the path is written, so the handler never reads a half-written path or touches the heap.
constexpr int kSlots = 64;
constexpr size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
volatile std::sig_atomic_t g_used[kSlots];
std::atomic<bool> g_installed{false};

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i]) ::unlink(g_paths[i]);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

int register_temp(const std::string& path) {
  static std::mutex m;
  if (path.size() >= kPathMax) return -1;
  std::lock_guard<std::mutex> lock(m);
  for (int i = 0; i < kSlots; ++i)
    if (!g_used[i]) {
      std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
      std::atomic_signal_fence(std::memory_order_seq_cst);
      g_used[i] = 1;
      return i;
    }
  return -1;  // more than 64 open at once: removed by the destructor only
}

void unregister_temp(int slot) {
  if (slot >= 0) g_used[slot] = 0;
}

}  // namespace

void install_interrupt_cleanup() {
  if (g_installed.exchange(true)) return;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_reraise;
    sigemptyset(&sa.sa_mask);
    struct sigaction old {};
    ::sigaction(sig, nullptr, &old);
    // Keep what the program or its parent chose: ignored (nohup), or a handler of its own
    // (which then owns the cleanup); only the default disposition is replaced.
    if ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
    ::sigaction(sig, &sa, nullptr);
  }
}

AtomicFile::AtomicFile(std::string path, bool binary) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  fs::path target(path_);
  fs::path dir = target.parent_path();
  install_interrupt_cleanup();
  // The name is entered in the handler's table before the file exists (O_EXCL), so an interrupt
  // on any thread at any moment leaves nothing behind; 0666 & ~umask as for any new file.
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  int fd = -1, err = 0;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    char suffix[64];
    std::snprintf(suffix, sizeof suffix, ".tmp%ld_%u_%08x", static_cast<long>(::getpid()), counter++, rd());
    temp_ = (dir / ("." + target.filename().string() + suffix)).string();
    slot_ = register_temp(temp_);
    fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    err = errno;
    if (fd < 0) unregister_temp(slot_), slot_ = -1;
    if (fd < 0 && err != EEXIST) break;
  }
  if (fd < 0) throw MeshError(path_ + ": cannot write: " + std::strerror(err));
  ::close(fd);
  out_.open(temp_, binary ? std::ios::out | std::ios::trunc | std::ios::binary : std::ios::out | std::ios::trunc);
  if (!out_) {
    std::remove(temp_.c_str());
    unregister_temp(slot_);
    slot_ = -1;
    throw MeshError(path_ + ": cannot write: " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_.c_str());
  }
  unregister_temp(slot_);
}

void AtomicFile::commit() {
  out_.flush();
  bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) throw MeshError(path_ + ": write failed: " + std::strerror(errno));
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw MeshError(path_ + ": cannot write: " + std::strerror(errno));
  committed_ = true;
  unregister_temp(slot_);  // the name is the target's now: an interrupt must not remove it
  slot_ = -1;
}

}  // namespace subdiv
