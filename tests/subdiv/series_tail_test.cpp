// series_tail.h against brute-force sums: the Euler-Maclaurin power tail, Shanks' e_2 on two
// geometric sequences, the power-law tail of ring series like those of a two-face corner sector
// (catmark_inf_crease1: c_m = -1.379 / m^3 + 9.27 / m^4 - 38.9 / m^5), and the cases each must
// refuse (geometric decay, mixed signs, a non-integer or too small power, diverging rings).
#include "subdiv/integrals/internal/series_tail.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace subdiv::internal;

namespace {

// sum_{m >= N} m^-s by brute force to 2 10^5 in long double (integer powers by products), plus
// the midpoint integral of the rest with its first correction f'(M + 1/2) / 24 (what is left is
// about M^(-s-3) / 100 < 1e-27).
double brute_power_tail(int s, long N) {
  long double sum = 0;
  const long M = 200000;
  for (long m = M; m >= N; --m) {
    long double p = 1;
    for (int k = 0; k < s; ++k) p *= static_cast<long double>(m);
    sum += 1 / p;
  }
  const long double x = static_cast<long double>(M) + 0.5L;
  sum += std::pow(x, static_cast<long double>(1 - s)) / (s - 1) - s * std::pow(x, static_cast<long double>(-s - 1)) / 24;
  return static_cast<double>(sum);
}

double corner_tail() {
  static const double t = -1.379 * brute_power_tail(3, 401) + 9.27 * brute_power_tail(4, 401) -
                          38.9 * brute_power_tail(5, 401);
  return t;
}

double ring_term(int m) { return -1.379 / std::pow(m, 3) + 9.27 / std::pow(m, 4) - 38.9 / std::pow(m, 5); }

}  // namespace

TEST(SeriesTail, PowerTailMatchesBruteForce) {
  for (int s : {2, 3, 5, 7})
    for (long N : {49L, 201L, 401L}) {
      const double brute = brute_power_tail(s, N);
      EXPECT_NEAR(power_tail(s, double(N)), brute, 1e-14 * brute) << "s " << s << " N " << N;
    }
}

TEST(SeriesTail, ShanksIsExactForTwoGeometricSequences) {
  // c_k = 3 (0.8625)^k - 2 (0.5)^k: the limit of the partial sums is 3 / (1 - 0.8625) - 2 / 0.5.
  double s[5], sum = 0;
  for (int k = 0; k < 5; ++k) s[k] = sum += 3 * std::pow(0.8625, k) - 2 * std::pow(0.5, k);
  EXPECT_NEAR(shanks2(s), 3 / (1 - 0.8625) - 4, 1e-11);
  const double flat[5] = {1, 1, 1, 1, 1};  // breaks down: NaN, never a number
  EXPECT_TRUE(std::isnan(shanks2(flat)));
}

TEST(SeriesTail, AlgebraicTailOfACornerRingSeries) {
  std::vector<double> c;
  for (int m = 1; m <= 400; ++m) c.push_back(ring_term(m));
  double tail = 0, error = 0;
  ASSERT_TRUE(algebraic_tail(c, tail, error));
  const double exact = corner_tail();
  EXPECT_NEAR(tail, exact, 1e-15);  // the tail is -4.3e-6: 1e-15 is 2e-10 of it
  EXPECT_LT(error, 1e-13);
  // Too few rings for the fit: refused, tail and error untouched.
  std::vector<double> short_series(c.begin(), c.begin() + 40);
  double t2 = 7, e2 = 7;
  EXPECT_FALSE(algebraic_tail(short_series, t2, e2));
  EXPECT_EQ(t2, 7);
  EXPECT_EQ(e2, 7);
}

TEST(SeriesTail, AlgebraicTailRefusesWhatIsNotAPowerLaw) {
  double tail = 0, error = 0;
  std::vector<double> geometric, alternating, slow, harmonic;
  for (int m = 1; m <= 160; ++m) {
    geometric.push_back(std::pow(0.95, m));  // ratio 0.95: a local power that grows with m
    alternating.push_back((m % 2 ? 1 : -1) / std::pow(m, 3));
    slow.push_back(1 / std::pow(m, 2.5));  // not an integer power
    harmonic.push_back(1.0 / m);           // power 1: diverges
  }
  EXPECT_FALSE(algebraic_tail(geometric, tail, error));
  EXPECT_FALSE(algebraic_tail(alternating, tail, error));
  EXPECT_FALSE(algebraic_tail(slow, tail, error));
  EXPECT_FALSE(algebraic_tail(harmonic, tail, error));
}

TEST(SeriesTail, RingSeriesPicksTheTailThatFits) {
  // Geometric rings at the expected ratio: the tail c_n r / (1 - r), error near rounding.
  RingSeries g;
  g.ratio = 0.5;
  for (int m = 1; m <= 20; ++m) g.add(std::ldexp(1.0, -m));
  double tail = 0, error = 0;
  g.tail(tail, error);
  EXPECT_NEAR(tail, std::ldexp(1.0, -20), 1e-20);
  EXPECT_LT(error, 1e-18);
  // Two ratios (sectors with different eigenvalues meet): Shanks finds the limit.
  RingSeries two;
  two.ratio = 0.5;
  double exact = 0;
  for (int m = 1; m <= 30; ++m) two.add(std::pow(0.8625, m) + std::pow(0.5, m));
  for (int m = 31; m < 2000; ++m) exact += std::pow(0.8625, m) + std::pow(0.5, m);
  two.tail(tail, error);
  EXPECT_NEAR(tail, exact, 1e-12);
  // The corner series: the power-law fit beats both.
  RingSeries power;
  power.ratio = 0.86;
  for (int m = 1; m <= 400; ++m) power.add(ring_term(m));
  power.tail(tail, error);
  EXPECT_NEAR(tail, corner_tail(), 1e-14);
  EXPECT_FALSE(power.diverging());
  // Rings that do not shrink (H^2 at an infinitely sharp corner): diverging.
  RingSeries flat;
  for (int m = 1; m <= 16; ++m) flat.add(0.3);
  EXPECT_TRUE(flat.diverging());
}
