#include "apps/viewer/prt_mode.h"

#include <imgui.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace subdiv::viewer {

using namespace subdiv::render;

PrtMode::PrtMode(const PrtSettings& settings, bool synchronous)
    : settings_(settings), synchronous_(synchronous), terms_(settings.haar_terms) {}

PrtMode::~PrtMode() { cancel(); }

void PrtMode::cancel() {
  stop_ = true;
  if (worker_.joinable()) worker_.join();
  stop_ = false;
}

void PrtMode::set_surface(const SurfaceMesh& surface) {
  surface_ = surface;
  start();
}

void PrtMode::set_environment(const EnvMap* env) {
  env_ = env;
  relighter_.reset();
  lighting_dirty_ = true;
}

void PrtMode::start() {
  cancel();
  transfer_.reset(), relighter_.reset();
  if (surface_.positions.empty()) return;
  done_ = 0, total_ = 1;
  char line[160];
  std::snprintf(line, sizeof line, "PRT: precomputing %s, %s, %d samples, %zu vertices",
                prt_basis_name(settings_).c_str(), prt_transport_name(settings_.transport).c_str(), settings_.samples,
                surface_.positions.size());
  status_ = line;
  auto job = [this, s = settings_, mesh = surface_]() {
    PrtRunOptions run;
    run.stop = &stop_;
    run.progress = [this](size_t d, size_t t) { done_ = d, total_ = std::max<size_t>(t, 1); };
    try {
      auto t = std::make_unique<PrtTransfer>(compute_transfer(mesh, s, run));
      std::lock_guard<std::mutex> lock(mutex_);
      if (!t->stats.cancelled) finished_ = std::move(t);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::string("PRT: ") + e.what();
    }
  };
  if (synchronous_)
    job();
  else
    worker_ = std::thread(job);
}

unsigned PrtMode::update(Renderer& renderer, const RenderSettings& s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_.empty()) status_ = error_, error_.clear();
    if (finished_) {
      transfer_ = std::move(finished_);
      relighter_.reset();
      char line[200];
      std::snprintf(line, sizeof line, "PRT: %zu vertices x %d terms, %.3g rays in %.2f s (%.3g rays/s)",
                    transfer_->n_vertices, transfer_->n_coefficients, double(transfer_->stats.rays),
                    transfer_->stats.seconds, transfer_->stats.rays_per_second);
      status_ = line;
    }
  }
  if (!transfer_) return version_;
  const bool lights = transfer_->settings.basis == PrtBasis::Lights;
  if (!relighter_) {
    if (!lights && !env_) {
      status_ = "PRT: the " + prt_basis_name(transfer_->settings) + " basis needs an environment map (--env)";
      return version_;
    }
    relighter_ = std::make_unique<PrtRelighter>(*transfer_);
    if (lights) {
      if (light_rgb_.size() != size_t(transfer_->n_coefficients))
        light_rgb_ = light_intensities_from(  // the map (or the default sky) over each light's cell, as `render`
            transfer_->light_dirs.empty() ? prt_light_directions(transfer_->settings) : transfer_->light_dirs,
            env_ ? *env_ : EnvMap{});
    } else {
      relighter_->set_environment(*env_);
    }
    lighting_dirty_ = true, last_rotation_ = 1e30f;
  }
  if (!lights && s.env_rotation_deg != last_rotation_) {
    const float r = glm::radians(s.env_rotation_deg), c = std::cos(r), sn = std::sin(r);
    relighter_->set_rotation(glm::mat3(c, 0, -sn, 0, 1, 0, sn, 0, c));  // R_y, as the renderer turns the map
    last_rotation_ = s.env_rotation_deg;
    lighting_dirty_ = true;
  }
  if (!lighting_dirty_) return version_;
  if (lights) relighter_->set_light_intensities(light_rgb_);
  if (transfer_->settings.basis == PrtBasis::Haar) relighter_->set_terms(terms_);
  std::vector<glm::vec3> E;
  const auto t0 = std::chrono::steady_clock::now();
  relighter_->relight(E);
  relight_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (E.size() == renderer.surface().positions.size()) renderer.set_vertex_rgb(E);
  lighting_dirty_ = false;
  return ++version_;
}

void PrtMode::panel() {
  if (!ImGui::CollapsingHeader("precomputed radiance transfer", ImGuiTreeNodeFlags_DefaultOpen)) return;
  static const char* kBases[] = {"sh", "haar", "lights"};
  static const char* kTransports[] = {"unshadowed", "shadowed", "interreflected"};
  int basis = int(settings_.basis), transport = int(settings_.transport);
  bool changed = ImGui::Combo("basis", &basis, kBases, 3);
  settings_.basis = PrtBasis(basis);
  if (settings_.basis == PrtBasis::SphericalHarmonics)
    changed |= ImGui::SliderInt("SH order", &settings_.sh_order, 2, 8);
  if (settings_.basis == PrtBasis::Haar) {
    const int all = 6 * settings_.haar_size * settings_.haar_size;
    if (ImGui::SliderInt("terms", &terms_, 1, all, "%d", ImGuiSliderFlags_Logarithmic)) lighting_dirty_ = true;
    ImGui::Text("lighting kept to %.3g (relative L2)", relighter_ ? relighter_->lighting_truncation_error() : 0.0);
  }
  if (settings_.basis == PrtBasis::Lights) {
    changed |= ImGui::SliderInt("lights", &settings_.n_lights, 1, 64);
    if (ImGui::TreeNode("light intensities")) {
      for (size_t k = 0; k < light_rgb_.size(); ++k) {
        ImGui::PushID(int(k));
        if (ImGui::ColorEdit3("##light", &light_rgb_[k].x, ImGuiColorEditFlags_HDR | ImGuiColorEditFlags_Float))
          lighting_dirty_ = true;
        ImGui::PopID();
      }
      ImGui::TreePop();
    }
  }
  changed |= ImGui::Combo("transport", &transport, kTransports, 3);
  settings_.transport = PrtTransport(transport);
  changed |= ImGui::SliderInt("samples", &settings_.samples, 64, 16384, "%d", ImGuiSliderFlags_Logarithmic);
  if (worker_.joinable() && !transfer_) {
    ImGui::ProgressBar(float(done_) / float(total_));
    if (ImGui::Button("cancel")) cancel(), status_ = "PRT: cancelled";
  } else if (ImGui::Button("recompute")) {
    start();
  }
  if (changed) ImGui::TextWrapped("settings changed: press recompute");
  if (transfer_) ImGui::Text("relight %.2f ms", relight_ms_);
  ImGui::TextWrapped("%s", status_.c_str());
}

std::optional<glm::vec3> PrtMode::lights_irradiance_up() const {
  if (!transfer_ || transfer_->settings.basis != PrtBasis::Lights || light_rgb_.empty()) return std::nullopt;
  return render::lights_irradiance_up(
      transfer_->light_dirs.empty() ? prt_light_directions(transfer_->settings) : transfer_->light_dirs, light_rgb_);
}

}  // namespace subdiv::viewer
