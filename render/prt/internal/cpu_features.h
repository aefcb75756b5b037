// cpu_features: which relighting kernels run (private to render_prt, its tests and benchmarks).
// The library is built for plain x86-64; the hot loops of the CPU relighting (sparse_transfer.cpp,
// relight.cpp) are compiled a second time for AVX2 + FMA and chosen at run time here.
#pragma once

namespace subdiv::render::internal {

//! \brief Whether the relighting loops take their AVX2 + FMA versions: true when the CPU has
//! both and set_portable_kernels(true) is not in force. Thread-safe; cheap (one atomic load).
bool relight_avx2();

//! \brief For tests and benchmarks: forces the portable loops (true) or returns to the CPU's
//! choice (false). Takes effect at the next relighting call.
void set_portable_kernels(bool portable);

}  // namespace subdiv::render::internal
