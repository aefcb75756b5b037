// frame_player: the iterates of a fairing run (`subdiv optimize --frames DIR`), played in the
// viewer: every frame_*.obj of the folder in name order, one control mesh each (same
// topology), with play/pause at a chosen rate. No GL: the viewer draws the current mesh.
#pragma once

#include "mesh/mesh.h"

#include <string>
#include <vector>

namespace subdiv::viewer {

class FramePlayer {
 public:
  //! Load DIR/frame_*.obj. Throws MeshError for an unreadable frame, std::runtime_error for
  //! a folder without frames or frames whose vertex counts differ.
  void load(const std::string& dir);
  bool empty() const { return meshes_.empty(); }
  int size() const { return static_cast<int>(meshes_.size()); }
  int current() const { return current_; }
  const Mesh& mesh() const { return meshes_[current_]; }
  const std::string& name() const { return names_[current_]; }
  //! Frame i's mesh (0 <= i < size()).
  const Mesh& mesh_at(int i) const { return meshes_[size_t(i)]; }
  //! The folder given to load().
  const std::string& dir() const { return dir_; }
  //! "frame_00005.obj (6 / 21)": what the title, the panel and the status line say.
  std::string label() const;
  //! Go to frame i (clamped); true if the frame changed.
  bool seek(int i);
  //! While playing, advance by the elapsed time at `fps` frames a second (looping); true if
  //! the frame changed.
  bool advance(double seconds);

  bool playing = false;
  float fps = 10.0f;

 private:
  std::vector<Mesh> meshes_;
  std::vector<std::string> names_;
  std::string dir_;
  int current_ = 0;
  double clock_ = 0;
};

}  // namespace subdiv::viewer
