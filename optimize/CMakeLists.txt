# optimize: fairing by energy minimisation over control points on the exact limit surface
# (area, Willmore, thin plate, fidelity), solved with Ceres. Depends on subdiv only.
set(OPTIMIZE_PUBLIC_HEADERS
  energy_density.h
  fairing.h
  fairing_energy.h
  fairing_quadrature.h)
set(OPTIMIZE_PRIVATE_HEADERS
  internal/ceres_fairing.h)
add_library(optimize STATIC
  ceres_fairing.cpp
  energy_density.cpp
  fairing.cpp
  fairing_energy.cpp
  fairing_quadrature.cpp
  fairing_spec.cpp
  ${OPTIMIZE_PUBLIC_HEADERS} ${OPTIMIZE_PRIVATE_HEADERS})
add_library(subdiv::optimize ALIAS optimize)
target_include_directories(optimize PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/subdiv>)
target_link_libraries(optimize PUBLIC subdiv PRIVATE Ceres::ceres)
subdiv_library_pch(optimize)
