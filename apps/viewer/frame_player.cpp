#include "apps/viewer/frame_player.h"

#include "mesh/mesh_io.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace subdiv::viewer {

void FramePlayer::load(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw std::runtime_error("--frames " + dir + ": not a folder");
  std::vector<std::string> paths;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("frame_", 0) == 0 && e.path().extension() == ".obj") paths.push_back(e.path().string());
  }
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) throw std::runtime_error("--frames " + dir + ": no frame_*.obj in the folder");
  meshes_.clear();
  names_.clear();
  for (const std::string& p : paths) {
    meshes_.push_back(read_mesh(p));
    names_.push_back(fs::path(p).filename().string());
    if (meshes_.back().n_vertices() != meshes_.front().n_vertices())
      throw std::runtime_error(p + ": " + std::to_string(meshes_.back().n_vertices()) +
                               " vertices, the first frame has " + std::to_string(meshes_.front().n_vertices()));
  }
  current_ = 0;
  dir_ = dir;
  clock_ = 0;
}

bool FramePlayer::seek(int i) {
  if (empty()) return false;
  i = std::clamp(i, 0, size() - 1);
  const bool changed = i != current_;
  current_ = i;
  return changed;
}

bool FramePlayer::advance(double seconds) {
  if (!playing || empty() || fps <= 0) return false;
  clock_ += seconds * fps;
  if (clock_ < 1) return false;
  const int steps = static_cast<int>(clock_);
  clock_ -= steps;
  const int next = (current_ + steps) % size();
  const bool changed = next != current_;
  current_ = next;
  return changed;
}

std::string FramePlayer::label() const {
  if (empty()) return "";
  return name() + " (" + std::to_string(current_ + 1) + " / " + std::to_string(size()) + ")";
}

}  // namespace subdiv::viewer
