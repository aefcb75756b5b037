# subdiv: Catmull-Clark refinement, exact (Stam) limit evaluation, tessellation, integrals.
# Four parts, one folder each; each part's internals in its internal/ folder. Public headers are
# what mesh/'s clients (optimize, render, apps) include; private headers are included by subdiv's
# own sources, its white-box tests and the benchmarks that time an internal kernel
# (docs/ARCHITECTURE.md). Like OpenSubdiv's bfr/CMakeLists.txt, both lists are spelled out.
set(SUBDIV_PUBLIC_HEADERS
  refine/topology.h        # Level: the CSR form of one subdivision level
  refine/refine_level.h refine/fvar_refine.h    # one uniform refinement step on a Level
  refine/refine.h          # uniform refinement of a Mesh (tags, levels, limit positions)
  refine/limit_mask.h      # exact limit positions of the vertices of a level
  eval/limit_point.h       # one evaluated point (position, derivatives, chart exponent)
  eval/limit_eval.h        # LimitEvaluator: exact limit surface at any (face, u, v)
  eval/differential.h      # normals, fundamental forms, curvatures of a LimitPoint
  eval/limit_stencil.h     # limit stencils: weights over control vertices
  tessellate/tessellate.h  # uniform / adaptive limit tessellation
  tessellate/curvature_field.h  # a curvature field over a tessellation, its statistics
  integrals/integrate.h    # area, volume, total curvature, Willmore energy, Gauss-Bonnet
  integrals/gauss_bonnet.h # crease, boundary and corner terms of Gauss-Bonnet (piecewise smooth)
)
set(SUBDIV_PRIVATE_HEADERS
  refine/internal/local_level.h refine/internal/fvar_common.h
  eval/internal/bspline_patch.h
  eval/internal/limit_eval_impl.h
  eval/internal/face_neighborhood.h
  eval/internal/limit_iterate.h
  eval/internal/sector_eigen.h
  eval/internal/sharp_patch.h
  eval/internal/stam_eigen.h
  eval/internal/stam_patch.h
  eval/internal/pow2.h
  tessellate/internal/tess_internal.h
  integrals/internal/series_tail.h
)
set(SUBDIV_SOURCES
  refine/topology.cpp refine/refine_level.cpp refine/refine.cpp refine/limit_mask.cpp
  refine/fvar_refine.cpp refine/fvar_base.cpp refine/vertex_data.cpp
  refine/internal/local_level.cpp
  eval/limit_eval.cpp eval/limit_eval_build.cpp eval/differential.cpp eval/limit_stencil.cpp
  eval/internal/bspline_patch.cpp eval/internal/face_neighborhood.cpp eval/internal/limit_iterate.cpp
  eval/internal/sector_eigen.cpp eval/internal/sharp_patch.cpp eval/internal/stam_eigen.cpp
  eval/internal/stam_patch.cpp
  tessellate/tessellate.cpp tessellate/tess_uniform.cpp tessellate/tess_adaptive.cpp
  tessellate/tess_strips.cpp tessellate/tess_common.cpp tessellate/curvature_field.cpp
  integrals/integrate.cpp integrals/limit_patches.cpp integrals/gauss_bonnet.cpp integrals/internal/series_tail.cpp
)
add_library(subdiv STATIC ${SUBDIV_SOURCES} ${SUBDIV_PUBLIC_HEADERS} ${SUBDIV_PRIVATE_HEADERS})
# Exported as subdiv::core (refinement, evaluation, integrals, tessellation).
add_library(subdiv::core ALIAS subdiv)
set_target_properties(subdiv PROPERTIES EXPORT_NAME core)
target_include_directories(subdiv PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/subdiv>)
# Eigen and TBB are implementation detail (not in the public headers); a static library still
# needs TBB at link time, so it stays in the link interface (LINK_ONLY when installed).
target_link_libraries(subdiv PUBLIC mesh $<BUILD_INTERFACE:Eigen3::Eigen> PRIVATE TBB::tbb Threads::Threads)
subdiv_library_pch(subdiv)
