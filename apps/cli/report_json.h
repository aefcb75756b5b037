// report_json: the JSON documents of `subdiv info --json` and `subdiv integrate --json`, built in
// one place for the CLI (cmd_info.cpp, cmd_integrate.cpp) and the Python module (python/:
// Mesh.info(), subdiv.integrate()), so that both give the same keys and values. Its own small
// library, subdiv_report_json (apps/CMakeLists.txt).
#pragma once

#include "mesh/topology_stats.h"
#include "subdiv/integrals/integrate.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace subdiv::cli {

//! `info --json` of a mesh read from `file` (its statistics `s`, the repair messages of
//! --split-nonmanifold and whether it was given).
nlohmann::json info_json(const std::string& file, const TopologyStats& s, const std::vector<std::string>& repairs,
                         bool split);

//! Why the integrals `r` cannot be trusted at tolerance `tol` ("" when they can); `sharp`: the
//! mesh has infinitely sharp features (has_infinitely_sharp_features).
std::string unconverged_reason(const LimitIntegrals& r, double tol, bool sharp);

//! The `gauss_bonnet` object of `integrate --json`.
nlohmann::json gauss_bonnet_json(const LimitIntegrals& r);

//! `integrate --json` of the mesh read from `file`, integrated at `tol` in `seconds`; `why` from
//! unconverged_reason().
nlohmann::json integrate_json(const std::string& file, double tol, const LimitIntegrals& r, const std::string& why,
                              double seconds);

}  // namespace subdiv::cli
