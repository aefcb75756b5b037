#include "apps/cli/prt_options.h"

#include "apps/cli/progress_bar.h"
#include "apps/cli/vocabulary.h"
#include "mesh/resource.h"
#include "render/core/scene_geometry.h"
#include "render/prt/relight.h"
#include "render/prt/transfer_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace subdiv::cli {

void add_prt_options(CLI::App& sub, PrtArgs& a, bool files) {
  a.basis_option = sub.add_option("--basis", a.basis,
                                  "PRT basis sh:ORDER (2..12) | haar:TERMS | lights:COUNT (default sh:5; with "
                                  "--transfer: the file's)");
  a.transport_option = sub.add_option("--transport", a.transport,
                                      "unshadowed | shadowed | interreflected (default shadowed; with --transfer: "
                                      "the file's)");
  sub.add_option("--prt-samples,--directions", a.samples,
                 "Directions a vertex integrates over, 16..16777216 (default 1024; Haar: at least one a cube texel)")
      ->check(CLI::Range(16, 1 << 24));
  if (!files) add_old_spelling(sub, "--samples", a.samples, "--prt-samples")->check(CLI::Range(16, 1 << 24));
  sub.add_option("--seed", a.seed, "Seed of the direction set's rotation / jitter (default 1)");
  sub.add_option("--bounces", a.bounces, "Interreflected: diffuse bounces, 1..16 (default 2)")
      ->check(CLI::Range(1, 16));
  sub.add_option("--albedo", a.albedo, "Interreflected: grey albedo of the bounces, 0..0.99 (default 0.7)")
      ->check(CLI::Range(0.0, 0.99));
  sub.add_option("--haar-size", a.haar_size, "Haar: cube face size 4 | 8 | 16 | 32 | 64 (default 32)")
      ->check(CLI::IsMember({4, 8, 16, 32, 64}));
  sub.add_option("--haar-bits", a.haar_bits, "Haar: transfer quantisation 8 | 16 | 32 (float) bits (default 8)")
      ->check(CLI::IsMember({8, 16, 32}));
  sub.add_option("--haar-threshold", a.haar_threshold,
                 "Haar: drop transfer terms below this fraction of a vertex's largest, 0..0.5 (default 1.5e-2; the file holds about 420 bytes a vertex, prt prints the truncation and quantisation errors)")
      ->check(CLI::Range(0.0, 0.5));
  sub.add_option("--lights-file", a.lights_file,
                 "Lights basis: one light a line, 'x y z [r g b]' (direction towards the light, optional RGB "
                 "intensity); default: COUNT spherical Fibonacci directions");
  if (files) {
    sub.add_option("--transfer", a.transfer,
                   "Use this precomputed transfer (from `subdiv prt`); refused when it "
                   "was computed for another mesh or other settings");
    sub.add_option("--cache", a.cache, "Transfer cache: reused when it matches, else recomputed and rewritten");
  }
}

namespace {

// Lines "x y z [r g b]"; '#' starts a comment.
void read_lights_file(const std::string& path, std::vector<glm::vec3>& dirs, std::vector<glm::vec3>& rgb) {
  std::ifstream in(path);
  if (!in) throw CliError(path + ": cannot open the lights file");
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream ss(line);
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    if (!ss.eof()) throw CliError(path + ":" + std::to_string(n) + ": expected numbers 'x y z [r g b]'");
    if (v.empty()) continue;
    if ((v.size() != 3 && v.size() != 6) || !std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }))
      throw CliError(path + ":" + std::to_string(n) + ": expected 3 or 6 finite numbers 'x y z [r g b]'");
    const glm::dvec3 d(v[0], v[1], v[2]);
    if (!(glm::length(d) > 1e-12)) throw CliError(path + ":" + std::to_string(n) + ": the direction is zero");
    dirs.push_back(glm::vec3(glm::normalize(d)));
    rgb.push_back(v.size() == 6 ? glm::vec3(v[3], v[4], v[5]) : glm::vec3(-1.0f));
  }
  if (dirs.empty()) throw CliError(path + ": no lights in the file");
  if (dirs.size() > 1024) throw CliError(path + ": more than 1024 lights");
}

}  // namespace

render::PrtSettings prt_settings_from(const PrtArgs& a) {
  render::PrtSettings s;
  try {
    render::parse_prt_basis(a.basis, s);
  } catch (const std::invalid_argument& e) {
    throw CliError(std::string("--basis: ") + e.what());
  }
  try {
    s.transport = render::parse_prt_transport(a.transport);
  } catch (const std::invalid_argument& e) {
    throw CliError(std::string("--transport: ") + e.what());
  }
  s.samples = a.samples, s.seed = a.seed, s.bounces = a.bounces, s.albedo = a.albedo;
  s.haar_size = a.haar_size, s.haar_bits = a.haar_bits, s.haar_threshold = a.haar_threshold;
  if (s.basis == render::PrtBasis::Haar && s.haar_terms > 6 * s.haar_size * s.haar_size)
    throw CliError("--basis haar:" + std::to_string(s.haar_terms) + ": a " + std::to_string(s.haar_size) + "x" +
                   std::to_string(s.haar_size) + " cube has only " + std::to_string(6 * s.haar_size * s.haar_size) +
                   " terms (raise --haar-size or lower the count)");
  if (!a.lights_file.empty()) {
    if (s.basis != render::PrtBasis::Lights) throw CliError("--lights-file: only with --basis lights");
    std::vector<glm::vec3> rgb;
    read_lights_file(a.lights_file, s.light_dirs, rgb);
  }
  try {
    render::check_prt_settings(s);
  } catch (const std::invalid_argument& e) {
    throw CliError(e.what());
  }
  return s;
}

render::SurfaceMesh prt_surface(const Mesh& mesh, int level, double tolerance) {
  render::SceneOptions so;
  so.level = level;
  so.tolerance = tolerance;
  so.exact_limit = true;
  return render::build_scene(mesh, so).surface;
}

render::PrtTransfer read_given_transfer(const PrtArgs& a) {
  render::PrtTransfer t;
  try {
    t = render::read_transfer(a.transfer);
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
  const std::string held = render::prt_basis_name(t.settings);
  if (a.basis_given()) {
    render::PrtSettings asked;
    try {
      render::parse_prt_basis(a.basis, asked);
    } catch (const std::invalid_argument& e) {
      throw CliError(std::string("--basis: ") + e.what());
    }
    const bool haar_terms_only = asked.basis == render::PrtBasis::Haar && t.settings.basis == render::PrtBasis::Haar;
    if (haar_terms_only) {
      const int cube_terms = 6 * t.settings.haar_size * t.settings.haar_size;
      if (asked.haar_terms > cube_terms)
        throw CliError("--basis " + a.basis + ": the transfer file " + a.transfer + " holds a " +
                       std::to_string(t.settings.haar_size) + "x" + std::to_string(t.settings.haar_size) +
                       " cube, " + std::to_string(cube_terms) + " Haar terms");
      t.settings.haar_terms = asked.haar_terms;  // a run-time choice, not part of the key
    } else if (render::prt_basis_name(asked) != held) {
      throw CliError("--basis " + a.basis + ": the transfer file " + a.transfer + " holds basis " + held +
                     " (with --transfer the basis is the file's; leave --basis out)");
    }
  }
  if (a.transport_given()) {
    render::PrtTransport asked{};
    try {
      asked = render::parse_prt_transport(a.transport);
    } catch (const std::invalid_argument& e) {
      throw CliError(std::string("--transport: ") + e.what());
    }
    if (asked != t.settings.transport)
      throw CliError("--transport " + a.transport + ": the transfer file " + a.transfer + " holds " +
                     render::prt_transport_name(t.settings.transport) + " transport (leave --transport out)");
  }
  return t;
}

render::PrtTransfer check_given_transfer(render::PrtTransfer t, const render::SurfaceMesh& surface, const PrtArgs& a) {
  if (render::transfer_key(surface, t.settings) == t.key) return t;
  const std::string counts = std::to_string(t.n_vertices) + " vertices; this render draws " +
                             std::to_string(surface.positions.size());
  throw CliError(a.transfer + ": computed for another surface (" + counts +
                 "): give the --level or --tolerance and the --up that `subdiv prt` was given for this mesh");
}

void check_prt_memory(size_t n_vertices, const render::PrtSettings& s) {
  const double need = render::transfer_memory_estimate(n_vertices, s);
  try {
    check_memory(need >= double(kSizeCap) ? kSizeCap : static_cast<std::int64_t>(need),
                 "the PRT precompute (" + std::to_string(n_vertices) + " vertices, " + render::prt_basis_name(s) +
                     ", " + render::prt_transport_name(s.transport) + ")");
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
}

render::PrtTransfer obtain_transfer(const render::SurfaceMesh& surface, const render::PrtSettings& s, const PrtArgs& a,
                                    const std::string& what) {
  const std::uint64_t key = render::transfer_key(surface, s);
  if (!a.transfer.empty()) return check_given_transfer(read_given_transfer(a), surface, a);
  if (!a.cache.empty() && std::filesystem::exists(a.cache)) {
    try {
      render::PrtTransfer t = render::read_transfer(a.cache);
      const std::string why = render::transfer_mismatch(t, key, a.cache);
      if (why.empty()) {
        t.settings.haar_terms = s.haar_terms;
        if (!a.quiet) std::cerr << what << ": reusing the transfer cache " << a.cache << "\n";
        return t;
      }
      std::cerr << what << ": " << why << "; recomputing\n";
    } catch (const std::runtime_error& e) {
      std::cerr << what << ": " << e.what() << "; recomputing\n";
    }
  }
  check_prt_memory(surface.positions.size(), s);
  ProgressBar bar(what, "vertices", !a.quiet && ProgressBar::stderr_is_terminal());
  render::PrtRunOptions run;
  run.progress = [&](size_t done, size_t total) { bar.update(done, total); };
  run.stop = a.stop;
  render::PrtTransfer t = render::compute_transfer(surface, s, run);
  bar.finish();
  if (!a.cache.empty()) {
    ensure_parent_dir(a.cache);
    render::write_transfer(t, a.cache);
  }
  return t;
}

std::vector<glm::vec3> prt_light_intensities(const PrtArgs& a, const render::PrtSettings& s,
                                             const render::EnvMap& lighting) {
  std::vector<glm::vec3> rgb = render::light_intensities_from(render::prt_light_directions(s), lighting);
  rgb.resize(size_t(s.n_coefficients()), glm::vec3(0.0f));
  if (!a.lights_file.empty()) {
    std::vector<glm::vec3> dirs, given;
    read_lights_file(a.lights_file, dirs, given);
    for (size_t k = 0; k < rgb.size() && k < given.size(); ++k)
      if (given[k].x >= 0.0f) rgb[k] = given[k];
  }
  return rgb;
}

namespace {
render::EnvMap rotated(const render::EnvMap& env, double env_rotation_deg) {
  return env.width > 0 && env_rotation_deg != 0.0 ? render::rotate_about_up(env, env_rotation_deg * M_PI / 180.0) : env;
}
}  // namespace

glm::vec3 prt_lights_irradiance_up(const render::PrtTransfer& t, const PrtArgs& a, const render::EnvMap& env,
                                   double env_rotation_deg) {
  const std::vector<glm::vec3> dirs = t.light_dirs.empty() ? render::prt_light_directions(t.settings) : t.light_dirs;
  return render::lights_irradiance_up(dirs, prt_light_intensities(a, t.settings, rotated(env, env_rotation_deg)));
}

std::vector<glm::vec3> relight_once(const render::PrtTransfer& t, const PrtArgs& a, const render::EnvMap& env,
                                    double env_rotation_deg) {
  render::PrtRelighter relight(t);
  if (t.settings.basis == render::PrtBasis::Lights) {
    relight.set_light_intensities(prt_light_intensities(a, t.settings, rotated(env, env_rotation_deg)));
  } else {
    relight.set_environment(env);
    const float r = float(env_rotation_deg * M_PI / 180.0), c = std::cos(r), s = std::sin(r);
    relight.set_rotation(glm::mat3(c, 0, -s, 0, 1, 0, s, 0, c));  // R_y, columns (env_map.h)
  }
  std::vector<glm::vec3> E;
  relight.relight(E);
  return E;
}

std::string prt_directions_text(const render::PrtSettings& s) {
  char text[256];
  const unsigned long long seed = s.seed;
  if (s.basis == render::PrtBasis::Lights) {
    const size_t n = render::prt_light_directions(s).size();
    std::snprintf(text, sizeof text, "%zu lights (%s, one ray each)", n,
                  s.light_dirs.empty() ? "spherical Fibonacci" : "--lights-file");
    std::string out = text;
    if (s.transport == render::PrtTransport::Interreflected) {
      std::snprintf(text, sizeof text, ", %d sampled directions for the bounces (seed %llu)", s.samples, seed);
      out += text;
    }
    return out;
  }
  if (s.basis == render::PrtBasis::Haar)
    std::snprintf(text, sizeof text, "%lld a vertex (%d in each texel of the 6 x %d x %d cube, seed %llu; %d asked)",
                  render::prt_direction_count(s), render::prt_directions_per_texel(s), s.haar_size, s.haar_size, seed,
                  s.samples);
  else
    std::snprintf(text, sizeof text, "%lld a vertex (spherical Fibonacci, seed %llu)", render::prt_direction_count(s),
                  seed);
  return text;
}

void print_transfer_summary(const render::PrtTransfer& t) {
  std::printf("vertices: %zu\n", t.n_vertices);
  std::printf("basis: %s, %d transfer terms a vertex\n", render::prt_basis_name(t.settings).c_str(), t.n_coefficients);
  std::printf("transport: %s", render::prt_transport_name(t.settings.transport).c_str());
  if (t.settings.transport == render::PrtTransport::Interreflected) {
    std::printf(" (%d bounces, albedo %.3g; bounce norms", t.settings.bounces, t.settings.albedo);
    for (double b : t.stats.bounce_norms) std::printf(" %.3g", b);
    std::printf(")");
  }
  std::printf("\ndirections: %s\n", prt_directions_text(t.settings).c_str());
  std::printf("rays: %llu in %.3f s (%.3g rays/s)\n", static_cast<unsigned long long>(t.stats.rays), t.stats.seconds,
              t.stats.rays_per_second);
  if (t.settings.basis == render::PrtBasis::Haar)
    std::printf("storage: %zu sparse entries, %s (truncation error %.3g, quantisation error %.3g)\n",
                t.haar.stats().entries, format_bytes(static_cast<std::int64_t>(t.haar.stats().bytes)).c_str(),
                t.haar.stats().truncation_error, t.haar.stats().quantisation_error);
  else
    std::printf("storage: %s dense\n", format_bytes(static_cast<std::int64_t>(t.dense.size() * 4)).c_str());
  std::printf("key: %016llx\n", static_cast<unsigned long long>(t.key));
}

}  // namespace subdiv::cli
