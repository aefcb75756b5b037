// prt_mode: the viewer's precomputed-radiance-transfer shading. The precompute
// (render/prt/transfer.h) runs in a thread of its own, its progress and a cancel button in the
// panel; once the transfer is there, every change of the lighting (environment rotation, the
// Haar term count, a light's intensity or colour) relights the vertices on the CPU
// (render/prt/relight.h) and hands them to the renderer. Basis, transport and sample count are
// chosen in the panel ("recompute" starts a new precompute).
#pragma once

#include "render/core/env_map.h"
#include "render/core/surface_mesh.h"
#include "render/gl/renderer.h"
#include "render/prt/relight.h"
#include "render/prt/transfer.h"

#include <atomic>
#include <memory>
#include <optional>
#include <mutex>
#include <string>
#include <thread>

namespace subdiv::viewer {

class PrtMode {
 public:
  //! \param synchronous  precompute on the calling thread (scripted runs: the first frame
  //! already shows the relit surface).
  PrtMode(const render::PrtSettings& settings, bool synchronous);
  ~PrtMode();  // cancels and joins a running precompute
  PrtMode(const PrtMode&) = delete;
  PrtMode& operator=(const PrtMode&) = delete;

  //! The surface to light changed (a rebuild): starts its precompute.
  void set_surface(const render::SurfaceMesh& surface);
  //! The environment (nullptr: none; then only the lights basis can relight).
  void set_environment(const render::EnvMap* env);
  //! Once a frame: adopts a finished transfer, relights when the lighting changed and uploads.
  //! Returns a counter that changes whenever the uploaded irradiance changed (for the scene key).
  unsigned update(render::Renderer& renderer, const render::RenderSettings& s);
  //! Lights basis: the irradiance the lights give a surface facing +y (what the ground is lit by
  //! and the exposure measures, RenderSettings::prt_irradiance_up); unset for the other bases.
  std::optional<glm::vec3> lights_irradiance_up() const;
  //! The PRT widgets of the panel.
  void panel();
  //! One line for the panel and the log: what is running or what was computed.
  const std::string& status() const { return status_; }

 private:
  void start();
  void cancel();
  render::PrtSettings settings_;
  bool synchronous_;
  render::SurfaceMesh surface_;
  const render::EnvMap* env_ = nullptr;
  std::thread worker_;
  std::atomic<bool> stop_{false};
  std::atomic<size_t> done_{0}, total_{1};
  std::mutex mutex_;
  std::unique_ptr<render::PrtTransfer> finished_;  // handed over by the worker (under mutex_)
  std::string error_;                              // the worker's failure (under mutex_)
  std::unique_ptr<render::PrtTransfer> transfer_;
  std::unique_ptr<render::PrtRelighter> relighter_;
  std::vector<glm::vec3> light_rgb_;
  float last_rotation_ = 1e30f;
  int terms_ = 200;
  bool lighting_dirty_ = true;
  unsigned version_ = 0;
  double relight_ms_ = 0.0;
  std::string status_;
};

}  // namespace subdiv::viewer
