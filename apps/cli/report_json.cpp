// report_json: the JSON documents of `subdiv info --json` and `subdiv integrate --json`, shared by
// the CLI and the Python module (python/, issue 23): one place builds them, so both give the
// same keys and values.
#include "apps/cli/report_json.h"

#include "apps/cli/integral_verdict.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace subdiv::cli {
namespace {

nlohmann::json histogram_json(const std::map<int, int>& h) {
  nlohmann::json j = nlohmann::json::object();
  for (auto [k, n] : h) j[std::to_string(k)] = n;
  return j;
}

// "faces 3, 7, 9 (and 4 more): <why>" for the patches that did not converge.
std::string unconverged_faces(const LimitIntegrals& r) {
  const SurfaceIntegrals& s = r.integrals;
  std::vector<int> faces;
  unsigned char issues = 0;
  for (size_t p = 0; p < s.patch_issue.size(); ++p) {
    if (!s.patch_issue[p]) continue;
    issues |= s.patch_issue[p];
    if (faces.empty() || faces.back() != r.patch_face[p]) faces.push_back(r.patch_face[p]);
  }
  if (faces.empty()) return "";
  std::string out = faces.size() == 1 ? "face" : "faces";
  for (size_t j = 0; j < std::min<size_t>(faces.size(), 8); ++j) out += (j ? ", " : " ") + std::to_string(faces[j]);
  if (faces.size() > 8) out += " (and " + std::to_string(faces.size() - 8) + " more)";
  return out + ": " + patch_issue_text(issues) + " (EV rings to depth " + std::to_string(s.deepest_ring) + ")";
}

}  // namespace

// Why the result cannot be trusted as it stands ("" when it can): an integral whose error
// estimate exceeds the tolerance (integral_verdict.h), with the patches that did not converge
// and why; a patch that reached a refinement limit with every estimate within the tolerance
// is no verdict (a 22k-face model's one such face said "not converged" before). The
// Gauss-Bonnet residual is checked too (gauss_bonnet.unconverged).
std::string unconverged_reason(const LimitIntegrals& r, double tol, bool sharp) {
  std::string why = integrals_above_tolerance(r, tol);
  auto add = [&](const std::string& w) { why += (why.empty() ? "" : "; ") + w; };
  if (!why.empty() && !r.integrals.converged) add(unconverged_faces(r));
  for (const std::string& w : r.gauss_bonnet.unconverged) add("gauss-bonnet " + w);
  if (!why.empty() && sharp)
    why += " (curvature is unbounded at infinitely sharp corners and crease ends: H^2 and k1^2+k2^2 may diverge there)";
  return why;
}

nlohmann::json gauss_bonnet_json(const LimitIntegrals& r) {
  const GaussBonnetTerms& gb = r.gauss_bonnet;
  nlohmann::json j;
  j["applicable"] = gb.applicable;
  if (!gb.applicable) {
    j["not_applicable"] = gb.not_applicable;
    return j;
  }
  j["int_K_dA"] = r.integrals[Integrand::K];
  j["int_kg_ds_creases"] = gb.kg_creases;
  j["int_kg_ds_boundary"] = gb.kg_boundary;
  j["corner_angles"] = gb.corner_angles;
  j["total"] = r.gauss_bonnet_total;
  j["two_pi_chi"] = 2 * M_PI * gb.chi_pieces;
  j["chi_surface"] = gb.chi_surface;
  j["chi_crease_graph"] = gb.chi_crease_graph;
  j["chi_pieces"] = gb.chi_pieces;
  j["residual"] = r.gauss_bonnet_residual;
  j["relative_residual"] = r.gauss_bonnet_residual / (2 * M_PI * std::max(1, std::abs(gb.chi_pieces)));
  j["error_estimates"] = {{"int_K_dA", r.integrals.error[static_cast<int>(Integrand::K)]},
                          {"int_kg_ds_creases", gb.kg_creases_error},
                          {"int_kg_ds_boundary", gb.kg_boundary_error},
                          {"corner_angles", gb.corner_error}};
  j["crease_edges"] = gb.crease_edges;
  j["boundary_edges"] = gb.boundary_edges;
  j["corner_vertices"] = gb.corner_vertices;
  j["dart_vertices"] = gb.dart_vertices;
  j["cone_vertices"] = gb.cone_vertices;
  j["sector_wedges"] = gb.sector_wedges;
  j["converged"] = gb.converged;
  j["unconverged"] = gb.unconverged;
  return j;
}

nlohmann::json info_json(const std::string& file, const TopologyStats& s, const std::vector<std::string>& repairs,
                         bool split) {
  nlohmann::json j;
  j["file"] = file;
  j["vertices"] = s.vertices;
  j["edges"] = s.edges;
  j["faces"] = s.faces;
  j["isolated_vertices"] = s.isolated_vertices;
  j["face_degrees"] = histogram_json(s.face_degrees);
  j["vertex_valences"] = histogram_json(s.vertex_valences);
  j["extraordinary_vertices"] = {{"interior", s.extraordinary_interior},
                                 {"boundary", s.extraordinary_boundary},
                                 {"total", s.extraordinary_interior + s.extraordinary_boundary}};
  j["boundary_edges"] = s.boundary_edges;
  j["boundary_loops"] = s.boundary_loops;
  j["euler_characteristic"] = s.euler();
  j["components"] = nlohmann::json::array();
  for (const auto& c : s.components)
    j["components"].push_back({{"vertices", c.vertices},
                               {"edges", c.edges},
                               {"faces", c.faces},
                               {"boundary_loops", c.boundary_loops},
                               {"euler_characteristic", c.euler()},
                               {"genus", c.genus()},
                               {"closed", c.closed()}});
  j["creases"] = {{"edges", s.crease_edges}, {"infinitely_sharp", s.infinitely_sharp_edges}};
  j["corners"] = s.corners;
  j["holes"] = s.holes;
  j["manifold"] = true;  // build_mesh guarantees it (or made it so, see "repairs")
  j["messages"] = repairs;
  j["split_nonmanifold"] = split;
  j["bbox"] = {{"min", s.bbox_min}, {"max", s.bbox_max}};
  return j;
}

nlohmann::json integrate_json(const std::string& file, double tol, const LimitIntegrals& r, const std::string& why,
                              double seconds) {
  const SurfaceIntegrals& s = r.integrals;
  auto value = [&](Integrand i) { return s.value[static_cast<int>(i)]; };
  auto error = [&](Integrand i) { return s.error[static_cast<int>(i)]; };
  const Integrand all[] = {Integrand::Area, Integrand::Volume, Integrand::K,
                           Integrand::H,    Integrand::H2,     Integrand::ThinPlate};
  const GaussBonnetTerms& gb = r.gauss_bonnet;
  nlohmann::json j;
  j["file"] = file;
  j["tolerance"] = tol;
  for (Integrand i : all) {
    if (i == Integrand::Volume && !r.closed) continue;
    j["integrals"][integrand_name(i)] = {{"value", value(i)}, {"error_estimate", error(i)}};
  }
  j["euler_characteristic"] = r.euler_characteristic;
  j["closed"] = r.closed;
  if (gb.applicable)
    j["gauss_bonnet_residual"] = r.gauss_bonnet_residual;
  else
    j["gauss_bonnet_residual"] = nullptr;  // not applicable: non-manifold
  j["gauss_bonnet"] = gauss_bonnet_json(r);
  if (!why.empty()) j["unconverged_reason"] = why;
  j["exact_evaluation"] = r.exact;
  j["converged"] = why.empty();             // every integral finite and within --tol
  j["quadrature_converged"] = s.converged;  // the integrator's own verdict on its patches
  j["evaluation_points"] = s.evaluations;
  j["deepest_ring"] = s.deepest_ring;
  j["budget_reached"] = s.budget_reached;
  j["seconds"] = seconds;
  return j;
}

}  // namespace subdiv::cli
