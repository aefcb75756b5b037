// far_refiner: an OpenSubdiv Far TopologyRefiner for a Mesh: the same face-vertex lists our
// code refines, creases by vertex pair, corners, holes, and Sdc options from the mesh's tags.
// The oracle side of the tests and the rival side of the benchmarks (library
// subdiv_test_support, tests/support/, linked by both).
#pragma once

#include "mesh/mesh.h"

#include <opensubdiv/far/topologyRefinerFactory.h>

#include <memory>
#include <stdexcept>
#include <vector>

namespace subdiv::test {

//! \brief OpenSubdiv's Sdc options for the mesh's tags (boundary and triangle rules, creasing).
OpenSubdiv::Sdc::Options osd_options(const Mesh& mesh);

//! \brief The unrefined Far refiner of `mesh`: the same face-vertex lists our code refines,
//! creases by vertex pair, corners, holes. \throw std::runtime_error if OpenSubdiv rejects it.
std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> far_base_refiner(const Mesh& mesh);

//! \brief The same with Sdc `options` given and, when `fvar_values` > 0, one face-varying channel
//! (value indices `fvar_indices`, one per face corner in face order) as channel 0.
std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> far_base_refiner(const Mesh& mesh,
                                                                   const OpenSubdiv::Sdc::Options& options,
                                                                   int fvar_values = 0,
                                                                   const int* fvar_indices = nullptr);

}  // namespace subdiv::test
