// series_tail: limits of the slowly converging series the integrals meet next to irregular
// vertices: the rings of tiles around an extraordinary or corner vertex (integrate.cpp) and the
// dyadic pieces of an edge integral at an irregular end (gauss_bonnet.cpp).
//
// Most such series are sums of geometric sequences (the ratios are eigenvalue ratios of the
// vertex's subdivision matrix): Shanks' e_2 transform sums two of them exactly. Where the
// leading eigenvalue of a corner sector is not simple (a Jordan block: two faces between
// creases at a corner vertex, e.g. catmark_inf_crease1 vertex 26) the ring integrals of K decay
// like m^-3 in the ring m instead, and their tail is summed from a fit in powers of 1/m.
#pragma once

#include <vector>

namespace subdiv::internal {

//! \brief Shanks' e_2 transform of five partial sums s[0..4] (Wynn's epsilon algorithm): the
//! limit of a sum of two geometric sequences. NaN where the algorithm breaks down.
double shanks2(const double s[5]);

//! \brief sum_{m >= N} m^-s for s > 1 (Euler-Maclaurin to B_8: relative error below 1e-14 for
//! N >= 48 and s <= 7, about 1e-12 at N = 16).
double power_tail(double s, double N);

//! \brief The tail sum_{m > n} c_m of a series whose terms c_1..c_n (c[m - 1]) decay like a power.
//! The terms over m in [n/2, n] are fitted by sum_{j<5} a_j m^-(p+j), p the decay power measured
//! from c_n / c_(n/2) when it is an integer >= 2 within 0.15; the fit over the window 12% earlier
//! gives the error estimate. False (tail, error untouched) where the terms do not look like that:
//! n < 48, mixed signs, ratios outside (0.9, 1), a non-integer power.
bool algebraic_tail(const std::vector<double>& c, double& tail, double& error);

//! \brief The ring integrals c_1, c_2, ... of one integrand around a vertex and the estimate of
//! their tail sum_{m>n} c_m after ring n: the best agreeing of
//! - geometric with the eigenvalue ratio r: c_n r / (1 - r), its error the difference with the
//!   tails at the ratios measured over the last three rings (or the tail itself);
//! - Shanks' e_2 of the last five partial sums (rings of two geometric sequences, where sectors
//!   with different eigenvalues meet), for one-signed rings with ratios in (0, 1) and a tail
//!   within twice the geometric one at the largest measured ratio, its error the change since
//!   a ring earlier;
//! - algebraic_tail() every 8 rings from ring 48.
struct RingSeries {
  double ratio = 0.5;                 //!< expected ratio c_(n+1) / c_n (from the eigenvalues), in [0, 1)
  std::vector<double> rings, partial;  //!< c_1..c_n and their partial sums
  double total_abs = 0;               //!< sum |c_m|
  //! \brief Appends ring n + 1.
  void add(double c);
  //! \brief True from ring 16 when none of the last 8 rings is below 0.999 of the one 8 earlier
  //! in magnitude: the rings do not shrink, the series diverges (or converges too slowly to sum).
  bool diverging() const;
  //! \brief Tail after the last ring and its error estimate. \pre add() was called at least once.
  void tail(double& tail, double& error) const;
};

}  // namespace subdiv::internal
