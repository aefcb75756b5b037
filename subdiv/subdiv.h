// subdiv/subdiv.h: the umbrella header of the installed package (docs/API.md). Includes every
// public header of subdiv::mesh, subdiv::core and subdiv::optimize; the renderer's headers
// (subdiv::render, optional) are included one by one from render/{core,prt,gl}/.
//
//   #include <subdiv/subdiv.h>        // find_package(subdiv CONFIG REQUIRED), link subdiv::subdiv
#pragma once

// subdiv::mesh: the control mesh with its tags, OBJ/OFF/PLY I/O, topology statistics.
#include "mesh/mesh.h"
#include "mesh/mesh_format.h"
#include "mesh/mesh_io.h"
#include "mesh/polygon_manifold.h"
#include "mesh/primitives.h"
#include "mesh/progress.h"
#include "mesh/resource.h"
#include "mesh/topology_stats.h"

// subdiv::core: refinement, exact limit evaluation, tessellation, integrals.
#include "subdiv/refine/topology.h"
#include "subdiv/refine/refine_level.h"
#include "subdiv/refine/refine.h"
#include "subdiv/refine/limit_mask.h"
#include "subdiv/eval/limit_point.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_stencil.h"
#include "subdiv/tessellate/tessellate.h"
#include "subdiv/tessellate/curvature_field.h"
#include "subdiv/integrals/integrate.h"
#include "subdiv/integrals/gauss_bonnet.h"

// subdiv::optimize: fairing by energy minimisation on the exact limit surface.
#include "optimize/energy_density.h"
#include "optimize/fairing.h"
#include "optimize/fairing_energy.h"
#include "optimize/fairing_quadrature.h"
