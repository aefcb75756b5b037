// prt_options: what `subdiv prt` and `subdiv render --shading prt` share: the PRT options
// (basis, transport, sampling, the cache), the drawn mesh PRT lights (the exact limit
// tessellation at --level, or adaptive to --tolerance) and getting a transfer: read from
// --transfer (refused when it was computed for another mesh or settings), reused from
// --cache when its key matches (recomputed and rewritten when not), or computed with a
// progress bar. No GL here: `prt` builds without the renderer.
#pragma once

#include "apps/cli/commands.h"
#include "mesh/mesh.h"
#include "render/core/env_map.h"
#include "render/core/surface_mesh.h"
#include "render/prt/transfer.h"

#include <atomic>
#include <string>

namespace subdiv::cli {

struct PrtArgs {
  std::string basis = "sh:5", transport = "shadowed", lights_file, transfer, cache;
  int samples = 1024, bounces = 2, haar_size = 32, haar_bits = render::PrtSettings{}.haar_bits;
  std::uint64_t seed = 1;
  double albedo = 0.7, haar_threshold = render::PrtSettings{}.haar_threshold;
  bool quiet = false;
  const std::atomic<bool>* stop = nullptr;  // raised (by a signal handler): the precompute stops
  const CLI::Option* basis_option = nullptr;  // --basis, to tell whether it was given (add_prt_options)
  const CLI::Option* transport_option = nullptr;
  bool basis_given() const { return basis_option && basis_option->count() > 0; }
  bool transport_given() const { return transport_option && transport_option->count() > 0; }
};

// Adds --basis, --transport, --samples (`prt`; --prt-samples in `render`, whose --samples is
// MSAA), --seed, --bounces, --albedo, --haar-size, --haar-bits, --haar-threshold, --lights-file
// and, with `files` (render), --transfer and --cache.
void add_prt_options(CLI::App& sub, PrtArgs& a, bool files);

// The settings the options describe; CliError naming the option for anything out of range.
render::PrtSettings prt_settings_from(const PrtArgs& a);

// The surface PRT lights for `mesh`: the exact limit tessellation (exact normals) at
// max(8, 2^level) samples per face edge, or adaptive to `tolerance` when > 0.
render::SurfaceMesh prt_surface(const Mesh& mesh, int level, double tolerance);

// --transfer FILE: the transfer and the settings it was computed with (basis, transport,
// directions): `render --transfer` takes them from the file. A --basis or --transport given
// beside it must agree with the file (haar:T may choose fewer terms of a Haar file: a run-time
// choice); else a CliError naming the option and what the file holds.
render::PrtTransfer read_given_transfer(const PrtArgs& a);
// `t` (read_given_transfer) if it was computed for `surface`, else a CliError that says which
// (vertex counts) and which options choose the drawn surface (--level / --tolerance, --up).
render::PrtTransfer check_given_transfer(render::PrtTransfer t, const render::SurfaceMesh& surface, const PrtArgs& a);

// Refuses (CliError with the estimate) a precompute that cannot fit in memory.
void check_prt_memory(size_t n_vertices, const render::PrtSettings& s);

// The transfer for `surface`: from a.transfer, from a.cache (when it matches), or computed
// (then written to a.cache when set). `what` prefixes the progress line.
render::PrtTransfer obtain_transfer(const render::SurfaceMesh& surface, const render::PrtSettings& s, const PrtArgs& a,
                                    const std::string& what);

// Lights basis: each light's RGB intensity (irradiance at normal incidence): from
// --lights-file where a line gives one, else the lighting's radiance over the light's cell
// (render::light_intensities_from): the map (`lighting`, turned by --env-rotation) or, without
// one, the renderer's default sky, so that lights:N is lit and exposed like the other modes.
std::vector<glm::vec3> prt_light_intensities(const PrtArgs& a, const render::PrtSettings& s,
                                             const render::EnvMap& lighting);

// Lights basis: the irradiance its lights give a surface facing +y, unshadowed (what the ground
// is lit by and the automatic exposure measures, RenderSettings::prt_irradiance_up).
glm::vec3 prt_lights_irradiance_up(const render::PrtTransfer& t, const PrtArgs& a, const render::EnvMap& env,
                                   double env_rotation_deg);

// Relights `t` once (environment rotated by `env_rotation_deg` about +y, or the lights) and
// returns the per-vertex irradiance; `env` is ignored by the lights basis.
std::vector<glm::vec3> relight_once(const render::PrtTransfer& t, const PrtArgs& a, const render::EnvMap& env,
                                    double env_rotation_deg);

// The directions the precompute integrates over, as `prt` prints them: the count actually used
// (Haar: rounded up to whole texels), the set and its seed.
std::string prt_directions_text(const render::PrtSettings& s);

// Prints the transfer's summary lines (vertices, terms, rays, time, storage) to stdout.
void print_transfer_summary(const render::PrtTransfer& t);

}  // namespace subdiv::cli
